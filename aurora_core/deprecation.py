"""The deprecation path of the plugin API: for one release, an old form keeps working
and says, in one line, which module uses it and what to use instead (CHANGELOG.md)."""

from __future__ import annotations

import sys
import warnings


class AuroraDeprecationWarning(FutureWarning):
    """An old form of aurora's plugin API, removed in a later release. A FutureWarning,
    so that it shows by default to whoever runs the plugin."""


# `from package import name` reaches a module's __getattr__ through the import
# machinery's own frames: they are never the module that uses the old form.
IMPORT_MACHINERY = ("importlib._bootstrap", "importlib._bootstrap_external")


def deprecated(old: str, new: str, since: str, removed_in: str, depth: int = 1) -> None:
    """Warn that the caller ``depth`` frames above the one calling this uses ``old``
    (above the import machinery's frames, for a name imported with ``from``)."""
    level = depth + 1
    caller = sys._getframe(level)
    while caller.f_back is not None and caller.f_globals.get("__name__") in IMPORT_MACHINERY:
        caller, level = caller.f_back, level + 1
    module = caller.f_globals.get("__name__", "an unknown module")
    warnings.warn(
        f"{module} uses {old}, deprecated since aurora {since} and removed in {removed_in}; use {new}",
        AuroraDeprecationWarning,
        stacklevel=level + 1,
    )

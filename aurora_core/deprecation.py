"""The deprecation path of the plugin API: for one release, an old form keeps working
and says, in one line, which module uses it and what to use instead (CHANGELOG.md)."""

from __future__ import annotations

import sys
import warnings
from dataclasses import dataclass


class AuroraDeprecationWarning(FutureWarning):
    """An old form of aurora's plugin API, removed in a later release. A FutureWarning,
    so that it shows by default to whoever runs the plugin."""


# `from package import name` reaches a module's __getattr__ through the import
# machinery's own frames: they are never the module that uses the old form.
IMPORT_MACHINERY = ("importlib._bootstrap", "importlib._bootstrap_external")


@dataclass(frozen=True)
class OldForm:
    """An old form of the plugin API on its deprecation path, and what replaced it."""

    old: str
    new: str
    since: str
    removed_in: str


# Every old form that still works, with the release that deprecated it and the one that
# removes it: the one place these numbers are written. ``{name}``-style fields are filled
# in by the caller. tests/core/test_deprecation.py fails once a form's release is due.
OLD_FORMS: dict[str, OldForm] = {
    "assembly's functions": OldForm(
        "aurora_core.assembly.{name}", "aurora_core.assembly.building.{name}", "0.3", "0.4"
    ),
    "trace_evaluation": OldForm("contracts.trace_evaluation", "contracts.trace_iteration", "0.3", "0.4"),
    "Result.population": OldForm("Result.population", "Result.arrays (the archive's arrays)", "0.3", "0.4"),
    "Registry.providers": OldForm("Registry.providers", "Registry.entries_of", "0.3", "0.4"),
    "metrics.Grid": OldForm(
        "aurora_core.algorithm.metrics.Grid", "aurora_core.plugin_api.Grid (or aurora_core.grids.Grid)", "0.3", "0.4"
    ),
    "ArchiveState": OldForm(
        "aurora_plugins.containers.unstructured.ArchiveState",
        "aurora_plugins.containers.unstructured.UnstructuredState",
        "0.3",
        "0.4",
    ),
    # aurora_core.moved_modules: the module paths each release moved
    "module moved in 0.2": OldForm("{old}", "{new}", "0.2", "0.4"),
    "module moved in 0.3": OldForm("{old}", "{new}", "0.3", "0.4"),
}


def deprecated(form: str, depth: int = 1, **fields: str) -> None:
    """Warn that the caller ``depth`` frames above the one calling this uses the old form
    ``OLD_FORMS[form]`` (above the import machinery's frames, for a name imported with
    ``from``); ``fields`` fill in its names."""
    entry = OLD_FORMS[form]
    old, new = entry.old.format(**fields), entry.new.format(**fields)
    level = depth + 1
    caller = sys._getframe(level)
    while caller.f_back is not None and caller.f_globals.get("__name__") in IMPORT_MACHINERY:
        caller, level = caller.f_back, level + 1
    module = caller.f_globals.get("__name__", "an unknown module")
    warnings.warn(
        f"{module} uses {old}, deprecated since aurora {entry.since} and removed in {entry.removed_in}; use {new}",
        AuroraDeprecationWarning,
        stacklevel=level + 1,
    )

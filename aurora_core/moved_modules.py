"""Module paths that moved, importable from their old place for one release.

aurora 0.2 put the core in layers and 0.3 moved the studies out of it; code written
against the old paths (``from aurora_core.registry import load_registry``, a 0.1
plugin's tests) imports again, with one AuroraDeprecationWarning naming the module
that imports and the new path. An old module is a copy of the new one's public
names, not the module itself, so the new module's ``__spec__`` stays its own.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import types
import warnings

from aurora_core.deprecation import OLD_FORMS, AuroraDeprecationWarning

STUDIES = ("sweep", "report", "figures", "show", "claims", "explore", "pictures", "statistics", "tables")
# old path -> (the release that moved it, the modules that now hold its names)
MOVED: dict[str, tuple[str, tuple[str, ...]]] = {
    "aurora_core.engine": (
        "0.2",
        ("aurora_core.algorithm.engine", "aurora_core.algorithm.replications", "aurora_core.algorithm.standardisation"),
    ),
    "aurora_core.metrics": ("0.2", ("aurora_core.algorithm.metrics",)),
    "aurora_core.schedule": ("0.2", ("aurora_core.algorithm.schedule",)),
    **{
        f"aurora_core.{name}": ("0.2", (f"aurora_core.host.{name}",))
        for name in ("hookspecs", "registry", "kinds", "options")
    },
    **{f"aurora_core.{name}": ("0.2", (f"aurora_core.assembly.{name}",)) for name in ("config", "contracts")},
    **{
        f"aurora_core.{name}": ("0.2", (f"aurora_core.runs.{name}",))
        for name in ("runner", "rundir", "checkpoint", "watchdog", "compilation_cache")
    },
    **{f"aurora_core.{name}": ("0.2", (f"aurora_studies.{name}",)) for name in ("sweep", "report", "figures", "show")},
    "aurora_core.studies": ("0.3", ("aurora_studies",)),
    **{f"aurora_core.studies.{name}": ("0.3", (f"aurora_studies.{name}",)) for name in STUDIES},
}


def _importer() -> str:
    """The module whose import statement is being run: the first frame outside the
    import machinery and this module."""
    frame = sys._getframe(1)
    while frame is not None:
        name = frame.f_globals.get("__name__", "")
        if not (name.startswith(("importlib", "_frozen_importlib")) or name == __name__):
            return name
        frame = frame.f_back
    return "an unknown module"


class MovedModules(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds the old paths of MOVED, and loads each as a copy of its new modules' names."""

    def find_spec(self, fullname, path=None, target=None):
        return importlib.util.spec_from_loader(fullname, self) if fullname in MOVED else None

    def create_module(self, spec):
        return None  # the default: a fresh module object

    def exec_module(self, module: types.ModuleType) -> None:
        since, targets = MOVED[module.__name__]
        removed_in = OLD_FORMS[f"module moved in {since}"].removed_in
        warnings.warn(
            f"{_importer()} imports {module.__name__}, moved in aurora {since} and removed from there in "
            f"{removed_in}; import {' or '.join(targets)}",
            AuroraDeprecationWarning,
            stacklevel=2,
        )
        for target in targets:
            new = importlib.import_module(target)
            module.__dict__.update({name: value for name, value in vars(new).items() if not name.startswith("__")})
        module.__dict__["__path__"] = []  # a package, so that aurora_core.studies.report resolves under it


def install() -> None:
    """Put the finder first on ``sys.meta_path`` (once): an old path is never a file."""
    if not any(isinstance(finder, MovedModules) for finder in sys.meta_path):
        sys.meta_path.insert(0, MovedModules())

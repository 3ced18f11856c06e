"""Build a run's components by name and check that they fit together, before compiling:
``building`` assembles (``assemble``), ``config`` resolves the settings, and
``contracts`` checks each component against its protocol."""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType
from typing import Any


def __getattr__(name: str) -> Any:
    # aurora 0.2 defined the assembly's functions here (aurora_core.assembly.assemble);
    # they are in aurora_core.assembly.building now, and the old path still works
    # (aurora_core.deprecation.OLD_FORMS).
    from aurora_core.deprecation import deprecated

    # `from aurora_core.assembly import contracts` asks for a submodule before it is
    # bound here: that is an import, never a deprecated alias.
    if not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f"{__name__}.{name}")
    building = importlib.import_module("aurora_core.assembly.building")
    if name.startswith("_") or not hasattr(building, name) or isinstance(getattr(building, name), ModuleType):
        raise AttributeError(f"module 'aurora_core.assembly' has no attribute {name!r}")
    deprecated("assembly's functions", name=name)
    return getattr(building, name)

"""aurora: unsupervised quality-diversity (AURORA) in JAX, with plugins.

Plugin authors import ``hookimpl`` from here (free of jax). Researchers get the rest on
first use, so ``import aurora_core`` stays light::

    import aurora_core as aurora

    components = aurora.build_components(sim="mujoco", descriptor="ae")
    result = aurora.evolve(components, iterations=100, batch_size=64)

The names, and where they live, are listed in ``__all__`` and docs/python-api.md.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# The next release, 0.3.0, in development: its plugin API has 0.3's additions and
# removals (CHANGELOG.md, Unreleased), so a run written by this tree says so.
__version__ = "0.3.0.dev0"
# The plugin API: the hooks, the protocols and the records. A change a plugin would
# notice raises the minor version while it is 0.x; a plugin can require it with
# `aurora-qd>=0.2,<0.3` (0.2's) or check PLUGIN_API_VERSION (docs/plugins.md, CHANGELOG.md).
PLUGIN_API_VERSION = (0, 3)

# name -> the module that defines it, imported when the name is first used.
_LAZY = {
    "hookimpl": "aurora_core.host.hookspecs",
    "Components": "aurora_core.algorithm.components",
    "build_components": "aurora_core.api",
    "check_components": "aurora_core.api",
    "evolve": "aurora_core.api",
    "reevaluate": "aurora_core.api",
    "iterate": "aurora_core.api",
    "Step": "aurora_core.api",
    "Result": "aurora_core.algorithm.result",
    "load_run": "aurora_core.runs.results",
    "coverage": "aurora_core.algorithm.metrics",
    "Grid": "aurora_core.grids",
    "RunConfig": "aurora_core.assembly.config",
    "resolve_config": "aurora_core.assembly.config",
    "load_registry": "aurora_core.host.registry",
}
__all__ = [
    "PLUGIN_API_VERSION",
    "__version__",
    "hookimpl",
    "Components",
    "build_components",
    "check_components",
    "evolve",
    "iterate",
    "Step",
    "reevaluate",
    "Result",
    "load_run",
    "coverage",
    "Grid",
    "RunConfig",
    "resolve_config",
    "load_registry",
]

if TYPE_CHECKING:
    from aurora_core.algorithm.components import Components
    from aurora_core.algorithm.metrics import coverage
    from aurora_core.algorithm.result import Result
    from aurora_core.api import Step, build_components, check_components, evolve, iterate, reevaluate
    from aurora_core.assembly.config import RunConfig, resolve_config
    from aurora_core.grids import Grid
    from aurora_core.host.hookspecs import hookimpl
    from aurora_core.host.registry import load_registry
    from aurora_core.runs.results import load_run


# The module paths that 0.2 and 0.3 moved still import from their old place, with a
# warning (aurora_core.moved_modules; the release that removes them: deprecation.OLD_FORMS).
importlib.import_module("aurora_core.moved_modules").install()


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module 'aurora_core' has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)

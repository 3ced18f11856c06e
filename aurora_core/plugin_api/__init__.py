"""The plugin API: every name a plugin or task package may import from aurora.

A plugin imports from here, never from aurora's other modules, which may change in any
release: ``from aurora_core.plugin_api import Rollout, ConfigError, Grid``. Registering
stays ``from aurora_core import hookimpl``, which imports no jax. The names load on
first use, so importing this module stays light too. An import contract
(pyproject.toml) holds the built-in plugins and tasks to it, and a change a plugin
would notice raises ``aurora_core.PLUGIN_API_VERSION`` (CHANGELOG.md).

- the hook marker: ``hookimpl``;
- the component protocols and the optional capabilities, each a ``typing.Protocol``
  (``Simulator``, ``Task``, ``Gridded`` ...), with ``PyTree`` and the offline pages'
  ``CONTENT_SECURITY_POLICY``;
- the records that components exchange (``Rollout``, ``Evaluation``, ``Population``,
  ``AddInfo`` and its status codes, ``DescriptorSpace``, ``EpisodeShapes``);
- the errors a component raises (``ConfigError``; ``require_positive_integers``,
  ``did_you_mean`` and ``setting``, which names a user's setting so that each front end
  spells it as its user typed it, to write them);
- a run's archive arrays by quantity (``Archive``, ``task_fitness_key``, ``task_bd_key``);
- a task's grid and the one cell rule (``Grid``, ``grid_cells``,
  ``nested_grid_position``), and the QD metrics on it (``coverage``, ...);
- the masked statistics over a container's members (``masked_mean``,
  ``masked_moments``);
- ``TENSORBOARD``, the run directory's folder for TensorBoard's event files;
- aurora's deprecation path: ``AuroraDeprecationWarning``, the warning an old form of
  aurora's gives (a plugin's CI may turn it into an error), and ``deprecated``, which
  the built-in plugins' old names call (its table, aurora_core.deprecation.OLD_FORMS,
  is aurora's own).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# name -> the module that defines it
_DEFINED_IN = {
    "hookimpl": "aurora_core.host.hookspecs",
    "Controller": "aurora_core.protocols",
    "Simulator": "aurora_core.protocols",
    "Renderable": "aurora_core.protocols",
    "Drawable": "aurora_core.protocols",
    "Positioned": "aurora_core.protocols",
    "PositionObserved": "aurora_core.protocols",
    "Perturbable": "aurora_core.protocols",
    "Task": "aurora_core.protocols",
    "Labelled": "aurora_core.protocols",
    "TargetSized": "aurora_core.protocols",
    "FitnessBounded": "aurora_core.protocols",
    "Summarised": "aurora_core.protocols",
    "SimulatorFitted": "aurora_core.protocols",
    "Encoder": "aurora_core.protocols",
    "Descriptor": "aurora_core.protocols",
    "Gridded": "aurora_core.protocols",
    "ObservationKeeping": "aurora_core.protocols",
    "Container": "aurora_core.protocols",
    "SizeControlled": "aurora_core.protocols",
    "Growable": "aurora_core.protocols",
    "Selector": "aurora_core.protocols",
    "Variation": "aurora_core.protocols",
    "RunView": "aurora_core.protocols",
    "Reporter": "aurora_core.protocols",
    "PyTree": "aurora_core.protocols",
    "CONTENT_SECURITY_POLICY": "aurora_core.protocols",
    "Rollout": "aurora_core.records",
    "Evaluation": "aurora_core.records",
    "Population": "aurora_core.records",
    "AddInfo": "aurora_core.records",
    "DescriptorSpace": "aurora_core.records",
    "EpisodeShapes": "aurora_core.records",
    "ADDED": "aurora_core.records",
    "REJECTED": "aurora_core.records",
    "REPLACED": "aurora_core.records",
    "AuroraError": "aurora_core.errors",
    "ConfigError": "aurora_core.errors",
    "ContractError": "aurora_core.errors",
    "did_you_mean": "aurora_core.errors",
    "require_positive_integers": "aurora_core.errors",
    "bare_name": "aurora_core.errors",
    "setting": "aurora_core.errors",
    "Archive": "aurora_core.archive",
    "task_bd_key": "aurora_core.archive",
    "task_fitness_key": "aurora_core.archive",
    "Grid": "aurora_core.grids",
    "grid_cells": "aurora_core.grids",
    "nested_grid_position": "aurora_core.grids",
    "coverage": "aurora_core.algorithm.metrics",
    "coverage_curve": "aurora_core.algorithm.metrics",
    "minimum_performances": "aurora_core.algorithm.metrics",
    "best_fitness_grid": "aurora_core.algorithm.metrics",
    "qd_score": "aurora_core.algorithm.metrics",
    "masked_mean": "aurora_core.algorithm.standardisation",
    "masked_moments": "aurora_core.algorithm.standardisation",
    "TENSORBOARD": "aurora_core.runs.rundir",
    "AuroraDeprecationWarning": "aurora_core.deprecation",
    "deprecated": "aurora_core.deprecation",
}
# Literal, so that type checkers see each name as exported (a test holds it to _DEFINED_IN).
__all__ = [
    "hookimpl",
    "Controller",
    "Simulator",
    "Renderable",
    "Drawable",
    "Positioned",
    "PositionObserved",
    "Perturbable",
    "Task",
    "Labelled",
    "TargetSized",
    "FitnessBounded",
    "Summarised",
    "SimulatorFitted",
    "Encoder",
    "Descriptor",
    "Gridded",
    "ObservationKeeping",
    "Container",
    "SizeControlled",
    "Growable",
    "Selector",
    "Variation",
    "RunView",
    "Reporter",
    "PyTree",
    "CONTENT_SECURITY_POLICY",
    "Rollout",
    "Evaluation",
    "Population",
    "AddInfo",
    "DescriptorSpace",
    "EpisodeShapes",
    "ADDED",
    "REJECTED",
    "REPLACED",
    "AuroraError",
    "ConfigError",
    "ContractError",
    "did_you_mean",
    "require_positive_integers",
    "bare_name",
    "setting",
    "Archive",
    "task_bd_key",
    "task_fitness_key",
    "Grid",
    "grid_cells",
    "nested_grid_position",
    "coverage",
    "coverage_curve",
    "minimum_performances",
    "best_fitness_grid",
    "qd_score",
    "masked_mean",
    "masked_moments",
    "TENSORBOARD",
    "AuroraDeprecationWarning",
    "deprecated",
]

if TYPE_CHECKING:
    from aurora_core.algorithm.metrics import (
        best_fitness_grid,
        coverage,
        coverage_curve,
        minimum_performances,
        qd_score,
    )
    from aurora_core.algorithm.standardisation import masked_mean, masked_moments
    from aurora_core.archive import Archive, task_bd_key, task_fitness_key
    from aurora_core.deprecation import AuroraDeprecationWarning, deprecated
    from aurora_core.errors import (
        AuroraError,
        ConfigError,
        ContractError,
        bare_name,
        did_you_mean,
        require_positive_integers,
        setting,
    )
    from aurora_core.grids import Grid, grid_cells, nested_grid_position
    from aurora_core.host.hookspecs import hookimpl
    from aurora_core.protocols import (
        CONTENT_SECURITY_POLICY,
        Container,
        Controller,
        Descriptor,
        Drawable,
        Encoder,
        FitnessBounded,
        Gridded,
        Growable,
        Labelled,
        ObservationKeeping,
        Perturbable,
        Positioned,
        PositionObserved,
        PyTree,
        Renderable,
        Reporter,
        RunView,
        Selector,
        Simulator,
        SimulatorFitted,
        SizeControlled,
        Summarised,
        TargetSized,
        Task,
        Variation,
    )
    from aurora_core.records import (
        ADDED,
        REJECTED,
        REPLACED,
        AddInfo,
        DescriptorSpace,
        EpisodeShapes,
        Evaluation,
        Population,
        Rollout,
    )
    from aurora_core.runs.rundir import TENSORBOARD


def __getattr__(name: str) -> Any:
    if name not in _DEFINED_IN:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}; the plugin API is {', '.join(__all__)}")
    value = getattr(importlib.import_module(_DEFINED_IN[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)

"""How both simulators' factories (``mujoco``, ``brax``) pick their robot: the pexod
hexapod, or the robot of a file. Each robot has options the other lacks (the hexapod's
own, a file's root, feet and control period); the other robot's are refused in one
line."""

from __future__ import annotations

import importlib
from typing import Any

from aurora_core.plugin_api import ConfigError

HEXAPOD_ONLY = ("substeps", "start_height", "start_upside_down", "amplitudes", "pipeline")
FILE_ONLY = ("root", "feet", "control_period")


def robot(arguments: dict[str, Any], hexapod: str, from_file: str) -> Any:
    """The simulator a factory's ``arguments`` (its ``locals()``) ask for: ``hexapod``
    (a ``module:Class`` path) when ``model`` is ``pexod``, else ``from_file`` for the
    robot of that file. An argument left None takes the robot's own default; one the
    other robot takes is refused."""
    model = arguments["model"]
    options = {name: value for name, value in arguments.items() if name != "model" and value is not None}
    refuse_other_robots(options, model)
    module, name = (hexapod if model == "pexod" else from_file).split(":")
    simulator = getattr(importlib.import_module(module), name)
    return simulator(**options) if model == "pexod" else simulator(model=model, **options)


def refuse_other_robots(options: dict[str, Any], model: str) -> None:
    """A ConfigError for the first option of ``options`` that the robot of ``model``
    (``pexod``, or a file's path) does not take."""
    names, owner = (
        (FILE_ONLY, "a robot from its own file (-o sim.model=PATH.xml)")
        if model == "pexod"
        else (HEXAPOD_ONLY, "the pexod hexapod (sim.model=pexod)")
    )
    wrong = [name for name in names if name in options]
    if wrong:
        raise ConfigError(f"option sim.{wrong[0]} applies to {owner} only; leave it out for this model")

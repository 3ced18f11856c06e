"""The options only one of the two robots of a simulator takes: the pexod hexapod's own,
and those of a robot from its file. Both simulators' factories (``mujoco``, ``brax``)
refuse the other robot's options in one line."""

from __future__ import annotations

from typing import Any

from aurora_core.plugin_api import ConfigError

HEXAPOD_ONLY = ("substeps", "start_height", "start_upside_down", "amplitudes", "pipeline")
FILE_ONLY = ("root", "feet", "control_period")


def given(**options: Any) -> dict[str, Any]:
    """The options a user set: those that are not None (None takes the robot's own default)."""
    return {name: value for name, value in options.items() if value is not None}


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

"""The ``mujoco`` simulator's factory: the pexod hexapod, or the robot of any MJCF file."""

from __future__ import annotations

from typing import Any

from aurora_plugins.mjcf_robot.options import robot


def mujoco(
    model: str = "pexod",
    episode_steps: int = 150,
    observation_every: int = 5,
    threads: int | None = None,
    substeps: int | None = None,
    start_height: float | None = None,
    start_upside_down: bool | None = None,
    amplitudes: str | None = None,
    root: str | None = None,
    feet: tuple[str, ...] | None = None,
    control_period: float | None = None,
) -> Any:
    """Rolls policies out on MuJoCo's C library, ``threads`` at once (default: every core).

    ``model`` is ``pexod``, the paper's hexapod (aurora_plugins.mujoco_hexapod: 150
    control steps of 4 physics steps of 5 ms; ``substeps``, ``start_height``,
    ``start_upside_down`` and ``amplitudes`` are its own, docs/robot.md), or the path of
    any robot's MJCF file (aurora_plugins.mjcf_robot: 150 control periods of
    ``control_period`` 0.02 s on the file's own timestep; ``root`` and ``feet`` name its
    bodies, docs/robots.md). Both robots share the episode's length and sampling; an
    option shown as None takes the robot's own default.
    """
    return robot(
        locals(),
        hexapod="aurora_plugins.mujoco_hexapod.simulator:MujocoHexapod",
        from_file="aurora_plugins.mjcf_robot.simulator:MjcfRobot",
    )

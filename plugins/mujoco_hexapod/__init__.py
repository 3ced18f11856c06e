"""MuJoCo's C library, the fast simulator on a CPU: the pexod hexapod, or any robot's MJCF file."""

from aurora_core import hookimpl


@hookimpl
def register_simulator(registry):
    registry.add(
        "mujoco",
        "aurora_plugins.mujoco_hexapod.factory:mujoco",
        summary="Pexod hexapod, or any robot of an MJCF file (sim.model=PATH), on MuJoCo's C library",
    )

"""The pexod hexapod on MuJoCo's C library: the fast simulator on a CPU."""

from aurora_core import hookimpl


@hookimpl
def register_simulator(registry):
    registry.add(
        "mujoco",
        "aurora_plugins.mujoco_hexapod.simulator:MujocoHexapod",
        summary="Pexod hexapod on MuJoCo's C library, threaded: the fast one on a CPU",
    )

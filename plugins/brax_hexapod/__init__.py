"""Brax: the pexod hexapod, or any robot's MJCF file that mjx supports."""

from aurora_core import hookimpl


@hookimpl
def register_simulator(registry):
    registry.add(
        "brax",
        "aurora_plugins.brax_hexapod.factory:brax",
        summary="Pexod hexapod, or any robot of an MJCF file (sim.model=PATH) that mjx supports, in Brax",
    )

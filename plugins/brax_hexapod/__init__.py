"""The pexod hexapod in Brax."""

from aurora_core import hookimpl


@hookimpl
def register_simulator(registry):
    registry.add(
        "brax",
        "aurora_plugins.brax_hexapod.simulator:BraxHexapod",
        summary="Pexod hexapod in Brax: 3 s at 50 Hz, full-state rollout record",
    )

"""The paper's MLP controller."""

from aurora_core import hookimpl


@hookimpl
def register_controller(registry):
    registry.add(
        "mlp",
        "aurora_plugins.mlp.controller:MLPController",
        summary="MLP 24-8-12 (tanh), 308 parameters, outputs scaled to joint ranges",
    )

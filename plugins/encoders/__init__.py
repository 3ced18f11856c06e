"""Learned encoders of full-state trajectories."""

from aurora_core import hookimpl


@hookimpl
def register_encoder(registry):
    registry.add(
        "conv-ae",
        "aurora_plugins.encoders.conv_ae:ConvAutoEncoder",
        summary="The paper's 1-D convolutional auto-encoder (flax, Adam)",
    )

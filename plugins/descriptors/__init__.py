"""The behavioural descriptors of AURORA and its baselines."""

from aurora_core import hookimpl

MODULE = "aurora_plugins.descriptors.builtin"


@hookimpl
def register_descriptor(registry):
    registry.add("hc", f"{MODULE}:HandCodedDescriptor", summary="HC-x: the run task's own descriptor")
    registry.add("mes", f"{MODULE}:MeanStreamsDescriptor", summary="MeS: mean of each observation stream")
    registry.add("ae", f"{MODULE}:LatentDescriptor", summary="AURORA: the encoder's latent code")

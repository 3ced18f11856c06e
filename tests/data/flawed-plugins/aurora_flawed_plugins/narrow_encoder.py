"""An encoder whose codes are 3 wide whatever its latent_dim."""

from dataclasses import dataclass

import jax.numpy as jnp

from aurora_core import hookimpl


@dataclass(frozen=True)
class NarrowEncoder:
    latent_dim: int = 10

    def init(self, key, observation_shape):
        return {"mean": jnp.zeros(observation_shape[1])}

    def train(self, state, observations, valid, key):
        return state, 0.0

    def encode(self, state, observations):
        return observations.mean(1)[:, :3] - state["mean"][:3]


@hookimpl
def register_encoder(registry):
    registry.add("narrow", NarrowEncoder, summary="3 columns, whatever latent_dim says")

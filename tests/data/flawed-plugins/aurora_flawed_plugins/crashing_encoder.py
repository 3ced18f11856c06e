"""An encoder that passes every check before the run and raises at its first training:
a bug that only shows mid-run."""

from dataclasses import dataclass

import jax.numpy as jnp

from aurora_core import hookimpl


@dataclass(frozen=True)
class CrashingEncoder:
    latent_dim: int = 10

    def init(self, key, observation_shape):
        return {"mean": jnp.zeros(observation_shape[1])}

    def train(self, state, observations, valid, key):
        raise KeyError("a bug in the encoder's training")

    def encode(self, state, observations):
        return jnp.tile(observations.mean(1)[:, :1], (1, self.latent_dim)) - state["mean"][0]


@hookimpl
def register_encoder(registry):
    registry.add("crashing", CrashingEncoder, summary="raises at its first training")

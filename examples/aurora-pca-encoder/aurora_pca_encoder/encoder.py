"""A PCA encoder that satisfies aurora's Encoder protocol."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import jax
import jax.numpy as jnp


class PCAState(NamedTuple):
    mean: jax.Array  # [T * S]
    scale: jax.Array  # [T * S]
    components: jax.Array  # [T * S, latent_dim]


@dataclass(frozen=True)
class PCAEncoder:
    latent_dim: int = 10

    def init(self, key: jax.Array, observation_shape: tuple[int, int]) -> PCAState:
        features = observation_shape[0] * observation_shape[1]
        eye = jnp.eye(features, self.latent_dim)
        return PCAState(jnp.zeros(features), jnp.ones(features), eye)

    def train(
        self, state: PCAState, observations: jax.Array, valid: jax.Array, key: jax.Array
    ) -> tuple[PCAState, float]:
        """Principal axes of the valid rows of [C, T, S]; returns the reconstruction MSE."""
        flat = observations.reshape(observations.shape[0], -1)
        weights = valid.astype(flat.dtype)[:, None]
        count = jnp.maximum(weights.sum(), 1.0)
        mean = (flat * weights).sum(0) / count
        scale = jnp.sqrt((((flat - mean) * weights) ** 2).sum(0) / count) + 1e-3
        standardised = (flat - mean) / scale * weights
        _, _, vt = jnp.linalg.svd(standardised, full_matrices=False)
        components = vt[: self.latent_dim].T
        residual = standardised - standardised @ components @ components.T
        loss = float(jnp.sum(residual**2) / (count * flat.shape[1]))
        return PCAState(mean, scale, components), loss

    def encode(self, state: PCAState, observations: jax.Array) -> jax.Array:
        flat = observations.reshape(observations.shape[0], -1)
        return ((flat - state.mean) / state.scale) @ state.components

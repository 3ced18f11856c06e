"""AURORA's standardised latent codes: each feature centred and divided by its
deviation over the container's members, as the original (docs/original.md)."""

from __future__ import annotations

import jax
import jax.numpy as jnp


def feature_statistics(features: jax.Array, mask: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Per-dimension mean and standard deviation of ``features[mask]``.

    No epsilon, as the original; a dimension with no spread at all (one member, or
    identical codes) gets a deviation of 1, so it is centred and left unscaled.
    """
    weights = mask.astype(features.dtype)[:, None]
    count = jnp.maximum(weights.sum(), 1.0)
    mean = (features * weights).sum(0) / count
    std = jnp.sqrt((((features - mean) * weights) ** 2).sum(0) / count)
    return mean, jnp.where(std > 0, std, 1.0)


def standardised(features: jax.Array, mean: jax.Array, std: jax.Array) -> jax.Array:
    return (features - mean) / std

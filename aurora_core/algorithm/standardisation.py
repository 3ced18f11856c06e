"""AURORA's standardised latent codes: each feature centred and divided by its
deviation over the container's members, as the original (docs/original.md)."""

from __future__ import annotations

import jax
import jax.numpy as jnp


def _row_weights(values: jax.Array, mask: jax.Array) -> tuple[jax.Array, jax.Array]:
    weights = mask.astype(values.dtype).reshape(mask.shape[0], *(1,) * (values.ndim - 1))
    return weights, jnp.maximum(weights.sum(), 1.0)


def masked_mean(values: jax.Array, mask: jax.Array) -> jax.Array:
    """The mean of ``values[mask]`` over the rows (the first axis), in jit: a fixed-size
    container's occupied slots, a batch's valid rows. No row: 0."""
    weights, count = _row_weights(values, mask)
    return (values * weights).sum(0) / count


def masked_moments(values: jax.Array, mask: jax.Array) -> tuple[jax.Array, jax.Array]:
    """The mean and the (population) standard deviation of ``values[mask]`` over the rows."""
    weights, count = _row_weights(values, mask)
    mean = (values * weights).sum(0) / count
    return mean, jnp.sqrt((((values - mean) * weights) ** 2).sum(0) / count)


def feature_statistics(features: jax.Array, mask: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Per-dimension mean and standard deviation of ``features[mask]``.

    No epsilon, as the original; a dimension with no spread at all (one member, or
    identical codes) gets a deviation of 1, so it is centred and left unscaled.
    """
    mean, std = masked_moments(features, mask)
    return mean, jnp.where(std > 0, std, 1.0)


def standardised(features: jax.Array, mean: jax.Array, std: jax.Array) -> jax.Array:
    return (features - mean) / std

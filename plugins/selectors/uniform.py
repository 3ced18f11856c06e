"""Uniform parent selection."""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp


@dataclass(frozen=True)
class UniformSelector:
    """Every stored individual is equally likely to be a parent (with replacement)."""

    def select(self, key: jax.Array, container_state, count: int) -> jax.Array:
        size = jnp.maximum(container_state.size, 1)
        indices = jax.random.randint(key, (count,), 0, size)
        return container_state.genotypes[indices]

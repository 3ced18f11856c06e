"""Uniform parent selection."""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.plugin_api import Population


@dataclass(frozen=True)
class UniformSelector:
    """Every stored individual is equally likely to be a parent (with replacement)."""

    def select(self, key: jax.Array, population: Population, count: int) -> jax.Array:
        # The occupied slots in slot order, so that a container that keeps its members
        # in the first slots draws exactly as with randint(0, size).
        members = jnp.argsort(~population.occupied, stable=True)
        draws = jax.random.randint(key, (count,), 0, jnp.maximum(population.size, 1))
        return population.genotypes[members[draws]]

"""Polynomial mutation (Deb), as in the original sferes2 implementation."""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.plugin_api import ConfigError


@dataclass(frozen=True)
class PolynomialMutation:
    """Each gene mutates with probability ``rate``; results are clipped to [0, 1]."""

    eta: float = 10.0
    rate: float = 0.3

    def __post_init__(self) -> None:
        if not 0.0 <= self.rate <= 1.0:
            raise ConfigError(f"mutation rate must be in [0, 1], got {self.rate}")
        if self.eta <= 0:
            raise ConfigError(f"eta must be positive, got {self.eta}")

    def vary(self, key: jax.Array, parents: jax.Array) -> jax.Array:
        mutate_key, u_key = jax.random.split(key)
        mutate = jax.random.uniform(mutate_key, parents.shape) < self.rate
        u = jax.random.uniform(u_key, parents.shape)
        exponent = 1.0 / (self.eta + 1.0)
        delta = jnp.where(u < 0.5, (2 * u) ** exponent - 1, 1 - (2 * (1 - u)) ** exponent)
        return jnp.clip(jnp.where(mutate, parents + delta, parents), 0.0, 1.0)

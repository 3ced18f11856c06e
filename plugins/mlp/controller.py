"""The paper's controller: an MLP with one hidden layer of 8 tanh units."""

from __future__ import annotations

import math
from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.errors import ConfigError


@dataclass(frozen=True)
class MLPController:
    """Maps a genotype in [0, 1]^308 linearly onto weights in [weight_min, weight_max].

    Outputs go through tanh and are scaled by ``output_scale`` (the joint range, pi/2
    rad, by default) into target joint angles.
    """

    input_size: int = 24
    hidden_size: int = 8
    output_size: int = 12
    weight_min: float = -5.0
    weight_max: float = 5.0
    output_scale: float = 1.5708

    def __post_init__(self) -> None:
        if not self.weight_min < self.weight_max:
            raise ConfigError(
                f"weight_min ({self.weight_min}) must be below weight_max ({self.weight_max})"
            )

    @property
    def genotype_size(self) -> int:
        return (self.input_size + 1) * self.hidden_size + (self.hidden_size + 1) * self.output_size

    def decode(self, genotypes: jax.Array) -> dict[str, jax.Array]:
        """[..., G] genotypes to weights w1 [..., 24, 8], b1, w2 [..., 8, 12], b2."""
        weights = self.weight_min + genotypes * (self.weight_max - self.weight_min)
        i, h, o = self.input_size, self.hidden_size, self.output_size
        sizes = {"w1": (i, h), "b1": (h,), "w2": (h, o), "b2": (o,)}
        params, start = {}, 0
        for name, shape in sizes.items():
            count = math.prod(shape)
            params[name] = weights[..., start : start + count].reshape(*weights.shape[:-1], *shape)
            start += count
        return params

    def act(self, params: dict[str, jax.Array], inputs: jax.Array, time: jax.Array) -> jax.Array:
        """Target angles [12] from joint angles and velocities [24]; closed loop, so no time."""
        hidden = jnp.tanh(inputs @ params["w1"] + params["b1"])
        return self.output_scale * jnp.tanh(hidden @ params["w2"] + params["b2"])

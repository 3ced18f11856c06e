"""The paper's controller: an MLP with one hidden layer of 8 tanh units."""

from __future__ import annotations

import math
from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.plugin_api import ConfigError


@dataclass(frozen=True)
class MLPController:
    """Maps a genotype in [0, 1]^G linearly onto weights in [weight_min, weight_max].

    Its input, output and output scale are the simulator's (the run supplies them):
    for the hexapod 24 inputs and 12 target joint angles, so G = 308, each within the
    simulator's amplitude for its joint (pi/2 rad by default). Outputs go through tanh
    and are scaled by ``output_scale``: one number for every output, or one per output.
    """

    input_size: int
    output_size: int
    output_scale: float | tuple[float, ...]
    hidden_size: int = 8
    weight_min: float = -5.0
    weight_max: float = 5.0

    @classmethod
    def sized_for(cls, simulator, **options) -> MLPController:
        """The MLP that fits ``simulator``, as a run builds it."""
        return cls(
            input_size=simulator.controller_input_size,
            output_size=simulator.action_size,
            output_scale=simulator.action_scale,
            **options,
        )

    def __post_init__(self) -> None:
        scales = self.output_scale if isinstance(self.output_scale, tuple) else (self.output_scale,)
        if not all(isinstance(scale, int | float) for scale in scales):
            raise ConfigError(
                f"output_scale must be a number or a tuple of numbers, got {self.output_scale!r}; "
                "size the MLP for a simulator instance: MLPController.sized_for(Simulator(...))"
            )
        if isinstance(self.output_scale, tuple) and len(self.output_scale) != self.output_size:
            raise ConfigError(
                f"output_scale has {len(self.output_scale)} entries for {self.output_size} outputs; "
                "give one number, or one per output"
            )
        if not self.weight_min < self.weight_max:
            raise ConfigError(f"weight_min ({self.weight_min}) must be below weight_max ({self.weight_max})")

    @property
    def genotype_size(self) -> int:
        return (self.input_size + 1) * self.hidden_size + (self.hidden_size + 1) * self.output_size

    def decode(self, genotypes: jax.Array) -> dict[str, jax.Array]:
        """[..., G] genotypes to weights w1 [..., inputs, hidden], b1, w2 [..., hidden, outputs], b2."""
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
        """Actions [outputs] from the simulator's inputs [inputs]; closed loop, so no time."""
        hidden = jnp.tanh(inputs @ params["w1"] + params["b1"])
        scale = jnp.asarray(self.output_scale, dtype=hidden.dtype)
        return scale * jnp.tanh(hidden @ params["w2"] + params["b2"])

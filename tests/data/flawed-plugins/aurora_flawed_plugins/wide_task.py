"""A task whose descriptor is 3 wide while its bounds and grid are 2-D."""

from dataclasses import dataclass
from typing import ClassVar

import jax.numpy as jnp

from aurora_core import hookimpl


@dataclass(frozen=True)
class WideTask:
    name: str = "wide"
    needs: ClassVar[tuple] = ("torso_position",)
    descriptor_low: tuple = (-1.0, -1.0)
    descriptor_high: tuple = (1.0, 1.0)
    grid_shape: tuple = (10, 10)

    def evaluate(self, rollout):
        return jnp.zeros(rollout.valid.shape), rollout.extras["torso_position"][:, -1, :3]


@hookimpl
def register_task(registry):
    registry.add("wide", WideTask, summary="final (x, y, z) under 2-D bounds")

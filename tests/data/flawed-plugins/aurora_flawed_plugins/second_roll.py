"""A sound task that takes a name the built-ins already use."""

from dataclasses import dataclass
from typing import ClassVar

import jax.numpy as jnp

from aurora_core import hookimpl


@dataclass(frozen=True)
class FinalHeightTask:
    name: str = "roll"
    needs: ClassVar[tuple] = ("torso_position",)
    descriptor_low: tuple = (0.0,)
    descriptor_high: tuple = (0.5,)
    grid_shape: tuple = (10,)

    def evaluate(self, rollout):
        height = rollout.extras["torso_position"][:, -1, 2:3]
        return jnp.zeros(rollout.valid.shape), height


@hookimpl
def register_task(registry):
    registry.add("roll", FinalHeightTask, summary="final height, under a name already taken")

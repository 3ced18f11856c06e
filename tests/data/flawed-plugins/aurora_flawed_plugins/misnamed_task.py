"""A task registered under one name whose Task.name is another."""

from dataclasses import dataclass
from typing import ClassVar

import jax.numpy as jnp

from aurora_core import hookimpl


@dataclass(frozen=True)
class MisnamedTask:
    name: str = "other"
    needs: ClassVar[tuple] = ("torso_position",)
    descriptor_low: tuple = (-1.0,)
    descriptor_high: tuple = (1.0,)
    grid_shape: tuple = (10,)

    def evaluate(self, rollout):
        return jnp.zeros(rollout.valid.shape), rollout.extras["torso_position"][:, -1, :1]


@hookimpl
def register_task(registry):
    registry.add("misnamed", MisnamedTask, summary="registered as misnamed, named other")

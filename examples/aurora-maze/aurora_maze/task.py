"""The maze task: where the robot ends up, and how little power it took."""

from __future__ import annotations

from dataclasses import dataclass

import jax

from aurora_core.plugin_api import Rollout
from aurora_maze.geometry import SIZE


@dataclass(frozen=True)
class MazeTask:
    """b_T = final (x, y); f = minus the power used: the sum over steps of the squares of
    both controller outputs (the wheel speeds over their range of 5, so each in [-1, 1])."""

    name: str = "maze"
    needs = ("position", "wheel_speeds")
    cells_per_axis: int = 50  # 4 x 4 map units per cell
    default_target_size: int = 1000

    @property
    def descriptor_low(self) -> tuple[float, ...]:
        return (0.0, 0.0)

    @property
    def descriptor_high(self) -> tuple[float, ...]:
        return (SIZE, SIZE)

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return (self.cells_per_axis, self.cells_per_axis)

    def evaluate(self, rollout: Rollout) -> tuple[jax.Array, jax.Array]:
        outputs = rollout.extras["wheel_speeds"] / 5.0
        power = (outputs**2).sum((1, 2))
        return -power, rollout.extras["position"][:, -1]

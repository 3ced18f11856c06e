"""Navigation: reach diverse final positions along circular arcs."""

from __future__ import annotations

import math
from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.plugin_api import Rollout
from aurora_plugins.hexapod.rotations import wrap_angle


def final_position_in_initial_frame(rollout: Rollout) -> jax.Array:
    """[B, 2] final (x, y), in the frame of the first recorded torso pose."""
    position = rollout.extras["torso_position"]
    offset = position[:, -1, :2] - position[:, 0, :2]
    yaw0 = rollout.extras["torso_euler"][:, 0, 0]
    cos, sin = jnp.cos(yaw0), jnp.sin(yaw0)
    return jnp.stack([cos * offset[:, 0] + sin * offset[:, 1], -sin * offset[:, 0] + cos * offset[:, 1]], -1)


def desired_heading(position: jax.Array) -> jax.Array:
    """Heading at the end of the circular arc tangent to +x at the origin through (x, y)."""
    return wrap_angle(2 * jnp.arctan2(position[..., 1], position[..., 0]))


def orientation_error(position: jax.Array, yaw: jax.Array) -> jax.Array:
    """Minus the absolute angle between the final heading and the arc's heading."""
    return -jnp.abs(wrap_angle(yaw - desired_heading(position)))


@dataclass(frozen=True)
class NavigationTask:
    """b_T = final (x, y) in the initial body frame; f = orientation error (<= 0)."""

    name: str = "nav"
    needs = ("torso_position", "torso_euler")
    # Measured (docs/benchmarks.md): 2,048 random policies end within 0.64 m, the
    # policies of ten quick-preset archives within 1.02 m, as does the hand-written
    # tripod gait; 1.25 m leaves room for longer runs. Cells are 5 cm.
    extent: float = 1.25
    cells_per_axis: int = 50
    default_target_size: int = 1500
    # The orientation error is an angle: never below -pi. The QD-score's offset.
    fitness_low: float = -math.pi
    descriptor_labels = ("final x (m)", "final y (m)")

    @property
    def descriptor_low(self) -> tuple[float, ...]:
        return (-self.extent, -self.extent)

    @property
    def descriptor_high(self) -> tuple[float, ...]:
        return (self.extent, self.extent)

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return (self.cells_per_axis, self.cells_per_axis)

    def evaluate(self, rollout: Rollout) -> tuple[jax.Array, jax.Array]:
        position = final_position_in_initial_frame(rollout)
        euler = rollout.extras["torso_euler"]
        yaw = euler[:, -1, 0] - euler[:, 0, 0]
        return orientation_error(position, yaw), position

"""Half-roll: end on the back, in diverse final orientations."""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.records import Rollout
from aurora_core.rotations import matrix_to_euler_zyx, quaternion_to_matrix

# The original's convention (docs/robot.md): Euler z-y'-x'' angles of the body frame
# re-based on (-z, x, -y), so pitch is the elevation of the body's up axis: +pi/2
# upright, -pi/2 on the back.
REBASE = jnp.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])


def half_roll_angles(quaternion: jax.Array) -> jax.Array:
    """[..., 4] torso quaternions to the half-roll (yaw, pitch, roll)."""
    return matrix_to_euler_zyx(quaternion_to_matrix(quaternion) @ REBASE)


@dataclass(frozen=True)
class HalfRollTask:
    """b_T = final (yaw, roll); f = -|pitch_T + pi/2|: -pi upright, 0 on the back."""

    name: str = "roll"
    cells_per_axis: int = 50
    default_target_size: int = 5000

    @property
    def descriptor_low(self) -> tuple[float, ...]:
        return (-jnp.pi, -jnp.pi)

    @property
    def descriptor_high(self) -> tuple[float, ...]:
        return (jnp.pi, jnp.pi)

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return (self.cells_per_axis, self.cells_per_axis)

    def evaluate(self, rollout: Rollout) -> tuple[jax.Array, jax.Array]:
        yaw, pitch, roll = jnp.moveaxis(half_roll_angles(rollout.torso_quaternion[:, -1]), -1, 0)
        return -jnp.abs(pitch + jnp.pi / 2), jnp.stack([yaw, roll], -1)

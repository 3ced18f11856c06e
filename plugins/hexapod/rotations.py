"""Rotation helpers shared by simulators and tasks. Quaternions are (w, x, y, z)."""

from __future__ import annotations

import jax
import jax.numpy as jnp


def quaternion_to_matrix(q: jax.Array) -> jax.Array:
    """[..., 4] unit quaternions to [..., 3, 3] rotation matrices (body to world)."""
    w, x, y, z = jnp.moveaxis(q, -1, 0)
    return jnp.stack(
        [
            jnp.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            jnp.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            jnp.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def matrix_to_euler_zyx(r: jax.Array) -> jax.Array:
    """[..., 3, 3] to (yaw, pitch, roll) with R = Rz(yaw) Ry(pitch) Rx(roll)."""
    yaw = jnp.arctan2(r[..., 1, 0], r[..., 0, 0])
    pitch = jnp.arcsin(jnp.clip(-r[..., 2, 0], -1.0, 1.0))
    roll = jnp.arctan2(r[..., 2, 1], r[..., 2, 2])
    return jnp.stack([yaw, pitch, roll], -1)


def quaternion_to_euler_zyx(q: jax.Array) -> jax.Array:
    """[..., 4] quaternions to (yaw, pitch, roll), upright and facing +x is (0, 0, 0)."""
    return matrix_to_euler_zyx(quaternion_to_matrix(q))


def wrap_angle(angle: jax.Array) -> jax.Array:
    """Wrap to [-pi, pi)."""
    return (angle + jnp.pi) % (2 * jnp.pi) - jnp.pi

"""Synthetic rollout records with a chosen final pose, for exact task checks."""

import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.records import Rollout
from aurora_plugins.hexapod.rotations import quaternion_to_euler_zyx


# numpy, not jax: the tests build thousands of poses, and jax would dispatch each
# operation on its own.
def quaternion_about(axis, angle):
    axis = np.asarray(axis, dtype=np.float32)
    axis = axis / np.linalg.norm(axis)
    half = np.float32(angle) / 2
    return np.concatenate([[np.cos(half)], np.sin(half) * axis]).astype(np.float32)


def compose(*quaternions):
    """The Hamilton product q1 q2 ...: rotate by the last first, in the body frame of the ones before."""
    result = np.array([1.0, 0.0, 0.0, 0.0], np.float32)
    for q in quaternions:
        w1, x1, y1, z1 = result
        w2, x2, y2, z2 = np.asarray(q, np.float32)
        result = np.array(
            [
                w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
            ],
            np.float32,
        )
    return result


@pytest.fixture
def make_rollout():
    def make(final_xy=(0.0, 0.0), final_quaternion=(1.0, 0.0, 0.0, 0.0), contacts=None, steps=4):
        position = jnp.zeros((1, steps, 3)).at[0, -1, :2].set(jnp.asarray(final_xy))
        quaternion = jnp.tile(jnp.array([1.0, 0.0, 0.0, 0.0]), (1, steps, 1))
        quaternion = quaternion.at[0, -1].set(jnp.asarray(final_quaternion, dtype=jnp.float32))
        contacts = jnp.zeros((1, steps, 6), bool) if contacts is None else contacts
        extras = {
            "joint_angles": jnp.zeros((1, steps, 18)),
            "joint_velocities": jnp.zeros((1, steps, 18)),
            "torso_position": position,
            "torso_quaternion": quaternion,
            "torso_euler": quaternion_to_euler_zyx(quaternion),
            "foot_contact": contacts,
        }
        return Rollout(observation=jnp.zeros((1, 2, 18)), valid=jnp.ones(1, bool), extras=extras)

    return make


def reference_half_roll_angles(quaternions):
    """The original's half-roll (yaw, pitch, roll) [N, 3] (docs/original.md), written independently in numpy
    with atan2: yaw = atan2(f_y, f_x); pitch = sign(u_z) atan2(|f_xy|, f_z); and, since
    u_theta lies in the plane of l and u, roll = atan2(-(u_theta . u), u_theta . l).

    Also returns where the result is clear of the definitions' sign switches (a level up
    axis, roll at +-pi, a near-vertical forward axis), where float32 rounding may pick
    either side."""
    w, x, y, z = np.asarray(quaternions, np.float64).T
    forward = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], 1)
    left = np.stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)], 1)
    up = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], 1)
    yaw = np.arctan2(forward[:, 1], forward[:, 0])
    horizontal = np.hypot(forward[:, 0], forward[:, 1])
    pitch = np.where(up[:, 2] > 0, 1.0, -1.0) * np.arctan2(horizontal, forward[:, 2])
    u_theta = np.stack([-np.sin(yaw), np.cos(yaw), np.zeros_like(yaw)], 1)
    along_up, along_left = (u_theta * up).sum(1), (u_theta * left).sum(1)
    roll = np.arctan2(-along_up, along_left)
    clear = (np.abs(up[:, 2]) > 1e-3) & (horizontal > 1e-2) & (np.abs(along_up) > 1e-3)
    return np.stack([yaw, pitch, roll], 1), clear

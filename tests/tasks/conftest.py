"""Synthetic rollout records with a chosen final pose, for exact task checks."""

import jax.numpy as jnp
import pytest

from aurora_core.records import Rollout
from aurora_core.rotations import quaternion_to_euler_zyx


def quaternion_about(axis, angle):
    axis = jnp.asarray(axis, dtype=jnp.float32)
    return jnp.concatenate([jnp.array([jnp.cos(angle / 2)]), jnp.sin(angle / 2) * axis])


@pytest.fixture
def make_rollout():
    def make(final_xy=(0.0, 0.0), final_quaternion=(1.0, 0.0, 0.0, 0.0), contacts=None, steps=4):
        position = jnp.zeros((1, steps, 3)).at[0, -1, :2].set(jnp.asarray(final_xy))
        quaternion = jnp.tile(jnp.array([1.0, 0.0, 0.0, 0.0]), (1, steps, 1))
        quaternion = quaternion.at[0, -1].set(jnp.asarray(final_quaternion, dtype=jnp.float32))
        contacts = jnp.zeros((1, steps, 6), bool) if contacts is None else contacts
        return Rollout(
            joint_angles=jnp.zeros((1, steps, 18)), joint_velocities=jnp.zeros((1, steps, 18)),
            torso_position=position, torso_quaternion=quaternion,
            torso_euler=quaternion_to_euler_zyx(quaternion), foot_contact=contacts,
            observation=jnp.zeros((1, 2, 18)), valid=jnp.ones(1, bool),
        )

    return make

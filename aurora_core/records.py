"""The batched records that flow between components (pytrees, leading axis B)."""

from __future__ import annotations

import jax
from flax import struct


class Rollout(struct.PyTreeNode):
    """What a Simulator saw during a batch of episodes of T control steps.

    Angles are radians. ``torso_euler`` is (yaw, pitch, roll), intrinsic z-y'-x'',
    so an upright robot has pitch = roll = 0 (see docs/robot.md).
    """

    joint_angles: jax.Array  # [B, T, J] every joint, in model order
    joint_velocities: jax.Array  # [B, T, J]
    torso_position: jax.Array  # [B, T, 3] world frame, metres
    torso_quaternion: jax.Array  # [B, T, 4] (w, x, y, z), body to world
    torso_euler: jax.Array  # [B, T, 3] (yaw, pitch, roll)
    foot_contact: jax.Array  # [B, T * substeps, feet] bool, every physics step
    observation: jax.Array  # [B, samples, streams] the encoder's input
    valid: jax.Array  # [B] bool: finite and not exploded


class Evaluation(struct.PyTreeNode):
    """What the container stores per individual so it can be re-described later.

    ``features`` caches the descriptor's raw output (AURORA's latent codes) while the
    encoder is fixed, so that the container-wide statistics that standardise them are
    cheap; the engine fills it, and refreshes it after every encoder update.
    """

    observation: jax.Array  # [B, samples, streams]
    task_fitness: dict[str, jax.Array]  # task name -> [B]
    task_descriptor: dict[str, jax.Array]  # task name -> [B, k_t]
    valid: jax.Array  # [B] bool
    features: jax.Array | None = None  # [B, d] Descriptor.describe before standardisation

"""Half-roll: end on the back, in diverse final orientations."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import jax
import jax.numpy as jnp
import numpy as np

from aurora_core.plugin_api import Rollout, coverage
from aurora_plugins.hexapod.rotations import quaternion_to_matrix

# Below this horizontal length the forward axis counts as vertical and has no heading.
VERTICAL_FORWARD = 1e-6


def _signed_acos(cosine: jax.Array, positive: jax.Array) -> jax.Array:
    angle = jnp.arccos(jnp.clip(cosine, -1.0, 1.0))
    return jnp.where(positive, angle, -angle)


def half_roll_angles(quaternion: jax.Array) -> jax.Array:
    """[..., 4] torso quaternions to the original's half-roll (yaw, pitch, roll).

    The original implementation's formulas (docs/original.md), from the body's forward
    (f), left (l) and up (u) axes in the world frame:
    pitch = +-acos(f . z), positive while u . z > 0: +pi/2 upright, -pi/2 on the back;
    yaw = the heading of f; roll = +-acos(u_theta . l), u_theta = z x heading, positive
    while u_theta . u < 0: 0 upright, +-pi after a sideways roll onto the back.

    When f is vertical it has no heading; the heading is then taken from the body's
    up axis, pointing where f pointed just before it rose (or sank) from level, so the
    angles are continuous from the upright side (docs/robot.md).
    """
    rotation = quaternion_to_matrix(quaternion)
    forward, left, up = rotation[..., :, 0], rotation[..., :, 1], rotation[..., :, 2]
    horizontal = jnp.linalg.norm(forward[..., :2], axis=-1, keepdims=True)
    fallback = -jnp.sign(forward[..., 2:3]) * up[..., :2]
    heading = jnp.where(horizontal > VERTICAL_FORWARD, forward[..., :2], fallback)
    heading = heading / jnp.maximum(jnp.linalg.norm(heading, axis=-1, keepdims=True), 1e-12)
    heading_x, heading_y = heading[..., 0], heading[..., 1]
    # u_theta = z x (heading_x, heading_y, 0)
    u_theta = jnp.stack([-heading_y, heading_x, jnp.zeros_like(heading_x)], -1)

    pitch = _signed_acos(forward[..., 2], up[..., 2] > 0)
    roll = _signed_acos((u_theta * left).sum(-1), (u_theta * up).sum(-1) < 0)
    yaw = _signed_acos(heading_x, heading_y > 0)
    return jnp.stack([yaw, pitch, roll], -1)


@dataclass(frozen=True)
class HalfRollTask:
    """b_T = final (yaw, roll); f = -|pitch_T + pi/2|: -pi upright, 0 on the back."""

    name: str = "roll"
    descriptor_labels = ("final yaw (rad)", "final roll (rad)")
    needs = ("torso_quaternion",)
    cells_per_axis: int = 50
    default_target_size: int = 5000
    # A policy counts as a half-roll when its fitness is above this: its final pitch is
    # within 0.5 rad of -pi/2, on its back (the paper's half-roll claim).
    half_roll_fitness: float = -0.5
    # The paper says HC-nav and HC-forw find no solution "making the hexapod fall on its
    # back" and names no tolerance: the summaries also count at these pitch margins
    # (rad), keyed ``half_rolls@0.1rad``, so the claim can be read at each side by side.
    reading_margins: ClassVar[tuple[float, ...]] = (0.1, 0.25)
    # -|pitch + pi/2| with pitch in [-pi, pi]: never below -3 pi / 2. The QD-score's offset.
    fitness_low: float = -1.5 * math.pi

    @property
    def descriptor_low(self) -> tuple[float, ...]:
        return (-jnp.pi, -jnp.pi)

    @property
    def descriptor_high(self) -> tuple[float, ...]:
        return (jnp.pi, jnp.pi)

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return (self.cells_per_axis, self.cells_per_axis)

    def summaries(self, descriptors: np.ndarray, fitness: np.ndarray) -> dict[str, int]:
        """A container's half-rolls (roll fitness above ``half_roll_fitness``) and the
        cells of this task's grid they fill; then the same within each of
        ``reading_margins`` of -pi/2 (``half_rolls@0.1rad``, ``half_roll_cells@0.1rad``)."""
        fitness = np.asarray(fitness, float)
        found = {}
        for threshold, suffix in [(self.half_roll_fitness, ""), *((-m, f"@{m:g}rad") for m in self.reading_margins)]:
            found[f"half_rolls{suffix}"] = int((fitness > threshold).sum())
            found[f"half_roll_cells{suffix}"] = coverage(
                descriptors, fitness, self.descriptor_low, self.descriptor_high, self.grid_shape, threshold
            )
        return found

    def evaluate(self, rollout: Rollout) -> tuple[jax.Array, jax.Array]:
        final = rollout.extras["torso_quaternion"][:, -1]
        yaw, pitch, roll = jnp.moveaxis(half_roll_angles(final), -1, 0)
        return -jnp.abs(pitch + jnp.pi / 2), jnp.stack([yaw, roll], -1)

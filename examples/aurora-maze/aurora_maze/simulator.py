"""A circular differential-drive robot in the maze of geometry.py, after the maze
setting of the AURORA TEVC code (libfastsim): 2,000 steps, three lasers and two
bumpers in, two wheel speeds out."""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.plugin_api import ConfigError, Rollout
from aurora_maze.geometry import START, WALLS, nearest_points, ray_distances

LASER_ANGLES = (-jnp.pi / 4, 0.0, jnp.pi / 4)  # rad, relative to the heading


@dataclass(frozen=True)
class MazeSimulator:
    """Each step: read the lasers and bumpers, act, turn and move unless a wall is hit.

    The controller sees the three laser distances divided by their range (so in
    [0, 1]; a reading beyond the range counts as the range) and the two bumpers (0 or
    1). Its two outputs, within +-5, are the left and right wheel speeds in map units
    per step. The heading turns by (right - left) / (2 radius); the robot then moves
    by their mean along its heading, and stays put, bumpers pressed, if that would
    bring it within ``radius`` of a wall.
    """

    steps: int = 2000
    sample_every: int = 100  # the AE's observation: (x, y, heading) every 100 steps
    radius: float = 6.0
    laser_range: float = 100.0

    # The extra holding where the robot is, so pages and pictures draw its path.
    position_extra = "position"
    controller_input_size = len(LASER_ANGLES) + 2
    action_size = 2
    action_scale = 5.0

    def __post_init__(self) -> None:
        if self.steps < 1 or self.sample_every < 1 or self.steps % self.sample_every:
            raise ConfigError(f"steps ({self.steps}) must be a positive multiple of sample_every ({self.sample_every})")

    @property
    def observation_shape(self) -> tuple[int, int]:
        return (self.steps // self.sample_every, 3)

    @property
    def extras(self) -> dict[str, tuple[int, ...]]:
        return {
            "position": (self.steps, 2),  # map units, after each step
            "heading": (self.steps,),  # rad, in (-pi, pi]
            "wheel_speeds": (self.steps, 2),  # left, right, as commanded
        }

    def rollout(self, controller, params) -> Rollout:
        walls = jnp.asarray(WALLS)
        angles = jnp.asarray(LASER_ANGLES)

        def sense(position, heading, bumpers):
            lasers = jax.vmap(lambda p, h: _lasers(p, h, angles, walls, self.laser_range))(position, heading)
            return jnp.concatenate([lasers / self.laser_range, bumpers], -1)

        def step(carry, index):
            position, heading, bumpers = carry
            inputs = sense(position, heading, bumpers)
            speeds = jax.vmap(controller.act, in_axes=(0, 0, None))(params, inputs, index.astype(jnp.float32))
            speeds = jnp.clip(speeds, -self.action_scale, self.action_scale)
            heading = _wrap(heading + (speeds[:, 1] - speeds[:, 0]) / (2 * self.radius))
            moved = position + speeds.mean(-1, keepdims=True) * jnp.stack([jnp.cos(heading), jnp.sin(heading)], -1)
            bumped = jax.vmap(lambda p, h: _bumpers(p, h, walls, self.radius))(moved, heading)
            blocked = bumped.any(-1, keepdims=True)
            position = jnp.where(blocked, position, moved)
            bumpers = bumped.astype(jnp.float32)
            return (position, heading, bumpers), (position, heading, speeds)

        batch = jax.tree.leaves(params)[0].shape[0]
        start = (
            jnp.tile(jnp.asarray(START[:2]), (batch, 1)),
            jnp.full((batch,), START[2]),
            jnp.zeros((batch, 2)),
        )
        _, (position, heading, speeds) = jax.lax.scan(step, start, jnp.arange(self.steps))
        position, heading, speeds = (jnp.moveaxis(x, 0, 1) for x in (position, heading, speeds))
        sampled = slice(self.sample_every - 1, None, self.sample_every)
        observation = jnp.concatenate([position[:, sampled], heading[:, sampled, None]], -1)
        valid = jnp.isfinite(position).all((1, 2)) & jnp.isfinite(heading).all(1)
        return Rollout(
            observation=jnp.nan_to_num(observation),
            valid=valid,
            extras={"position": position, "heading": heading, "wheel_speeds": speeds},
        )


def _wrap(angle):
    return jnp.arctan2(jnp.sin(angle), jnp.cos(angle))


def _lasers(position, heading, angles, walls, reach):
    return ray_distances(position, heading + angles, walls, reach)


def _bumpers(position, heading, walls, radius):
    """(left, right): a wall within ``radius`` on that side of the heading."""
    nearest = nearest_points(position, walls)
    offset = nearest - position
    touching = jnp.linalg.norm(offset, axis=-1) < radius
    side = jnp.cos(heading) * offset[:, 1] - jnp.sin(heading) * offset[:, 0]  # > 0: on the left
    return jnp.stack([(touching & (side >= 0)).any(), (touching & (side < 0)).any()])

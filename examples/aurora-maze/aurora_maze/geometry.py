"""The maze's walls and the two geometric queries the robot needs, vectorised over walls.

The map is drawn after the "hard maze" of Lehman & Stanley (2011), whose image is not
available here: a 200 x 200 arena cut by four walls into a serpentine corridor, so
that from the start (bottom left) the far end (top left) is a long way round, with
two stubs making dead ends on the way. Coordinates are in map units, y up.
"""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np

SIZE = 200.0
# (x0, y0, x1, y1) per wall.
WALLS = np.array(
    [
        (0, 0, SIZE, 0),
        (SIZE, 0, SIZE, SIZE),
        (SIZE, SIZE, 0, SIZE),
        (0, SIZE, 0, 0),  # the arena
        (0, 40, 150, 40),  # corridor 1 -> 2 through the gap on the right
        (50, 80, SIZE, 80),  # corridor 2 -> 3 through the gap on the left
        (0, 120, 150, 120),  # corridor 3 -> 4 on the right
        (50, 160, SIZE, 160),  # corridor 4 -> 5 on the left
        (100, 40, 100, 62),  # a stub: a dead end in corridor 2
        (110, 120, 110, 142),  # a stub: a dead end in corridor 4
    ],
    dtype=np.float32,
)
START = (20.0, 20.0, 0.0)  # x, y, heading (rad): bottom left, facing +x


def ray_distances(position: jnp.ndarray, angles: jnp.ndarray, walls: jnp.ndarray, reach: float) -> jnp.ndarray:
    """Distance along each ray from ``position`` [2] at ``angles`` [R] to the nearest wall,
    ``reach`` where none is closer."""
    direction = jnp.stack([jnp.cos(angles), jnp.sin(angles)], -1)[:, None, :]  # [R, 1, 2]
    start, end = walls[None, :, :2], walls[None, :, 2:]  # [1, W, 2]
    edge = end - start
    offset = start - position
    denominator = direction[..., 0] * edge[..., 1] - direction[..., 1] * edge[..., 0]  # [R, W]
    parallel = jnp.abs(denominator) < 1e-9
    safe = jnp.where(parallel, 1.0, denominator)
    along_ray = (offset[..., 0] * edge[..., 1] - offset[..., 1] * edge[..., 0]) / safe
    along_wall = (offset[..., 0] * direction[..., 1] - offset[..., 1] * direction[..., 0]) / safe
    hit = ~parallel & (along_ray >= 0) & (along_wall >= 0) & (along_wall <= 1)
    return jnp.minimum(jnp.where(hit, along_ray, reach).min(-1), reach)


def nearest_points(position: jnp.ndarray, walls: jnp.ndarray) -> jnp.ndarray:
    """The point of each wall [W, 2] nearest to ``position`` [2]."""
    start, edge = walls[:, :2], walls[:, 2:] - walls[:, :2]
    t = jnp.clip(((position - start) * edge).sum(-1) / (edge * edge).sum(-1), 0.0, 1.0)
    return start + t[:, None] * edge

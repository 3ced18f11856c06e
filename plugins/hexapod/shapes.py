"""A robot's solid shapes posed along episodes, for pictures and pages: what the
simulators' ``Drawable.episode_shapes`` return, from one model's geoms (a brax System
and a MuJoCo MjModel name them alike).

Spheres, capsules and boxes are drawn as they are. A cylinder, an ellipsoid or a mesh
is drawn as its bounding box, since pictures and pages draw no other solids: the
hexapod has none, robots from their own files may (docs/robots.md)."""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np

from aurora_core.plugin_api import EpisodeShapes, Rollout
from aurora_plugins.hexapod.rotations import quaternion_to_matrix

GEOM_PLANE, GEOM_SPHERE, GEOM_CAPSULE, GEOM_ELLIPSOID, GEOM_CYLINDER, GEOM_BOX, GEOM_MESH = 0, 2, 3, 4, 5, 6, 7


def posed_shapes(
    system, positions: np.ndarray, rotations: np.ndarray, frame_dt: float, rollout: Rollout
) -> EpisodeShapes:
    """The system's geoms posed by its links' world transforms, positions [B, T, L, 3]
    and quaternions (w, x, y, z) [B, T, L, 4], with the rollout of the same episodes.
    The floor plane is left out: every drawing has its own ground. The path is the
    torso position the tasks read (its free joint's), within a millimetre of the torso
    link's frame."""
    link_rotation = np.asarray(quaternion_to_matrix(jnp.asarray(rotations)))  # [B, T, L, 3, 3]
    kinds, bodies = np.asarray(system.geom_type), np.asarray(system.geom_bodyid) - 1
    sizes, offsets = np.asarray(system.geom_size, float), np.asarray(system.geom_pos, float)
    local_rotation = np.asarray(quaternion_to_matrix(jnp.asarray(system.geom_quat)))  # [G, 3, 3]

    def posed(*kind):
        chosen = np.flatnonzero(np.isin(kinds, kind) & (bodies >= 0))
        links = bodies[chosen]
        rotation = link_rotation[:, :, links] @ local_rotation[chosen]  # [B, T, n, 3, 3]
        centre = positions[:, :, links] + np.einsum("btnij,nj->btni", link_rotation[:, :, links], offsets[chosen])
        return centre, rotation, _box_half_sizes(system, chosen, kinds[chosen], sizes[chosen])

    centre, rotation, size = posed(GEOM_CAPSULE)
    half_axis = rotation[..., :, 2] * size[:, 1, None]  # a capsule lies along its local z
    capsules = np.stack([centre - half_axis, centre + half_axis], axis=-2)
    capsule_radius = size[:, 0]
    spheres, _, sphere_size = posed(GEOM_SPHERE)
    centre, rotation, size = posed(GEOM_BOX, GEOM_CYLINDER, GEOM_ELLIPSOID, GEOM_MESH)
    boxes = np.concatenate([centre[..., None, :], np.swapaxes(rotation, -1, -2) * size[:, :, None]], axis=-2)
    return EpisodeShapes(
        frame_dt,
        capsules,
        capsule_radius,
        spheres,
        sphere_size[:, 0],
        boxes,
        np.asarray(rollout.extras["torso_position"], float)[..., :2],
        rollout,
    )


def _box_half_sizes(system, chosen: np.ndarray, kinds: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Each chosen geom's size, and for those drawn as boxes their half-edges in the
    geom's own frame: a box's own size; a
    cylinder's (radius, radius, half-height); an ellipsoid's semi-axes; a mesh's
    bounding box (MuJoCo's geom_aabb: centred on the geom's frame, as compiled)."""
    half = sizes.copy()
    cylinder = kinds == GEOM_CYLINDER
    half[cylinder] = np.stack([sizes[cylinder, 0], sizes[cylinder, 0], sizes[cylinder, 1]], -1)
    mesh = kinds == GEOM_MESH
    if mesh.any():
        half[mesh] = np.asarray(system.geom_aabb, float)[chosen[mesh], 3:]
    return half

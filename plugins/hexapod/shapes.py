"""A robot's solid shapes posed along episodes, for pictures and pages: what the
simulators' ``Drawable.episode_shapes`` return, from one model's geoms (a brax System
and a MuJoCo MjModel name them alike).

Spheres, capsules, boxes, cylinders and ellipsoids are drawn as they are; a mesh as its
bounding box, flagged as one (``EpisodeShapes.mesh_boxes``). The hexapod has only
capsules, spheres and boxes; robots from their own files may have any (docs/robots.md)."""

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
        return centre, rotation, _half_sizes(system, chosen, kinds[chosen], sizes[chosen])

    def along_z(kind):
        """A capsule's or cylinder's end points [B, T, n, 2, 3] (it lies along its local z) and radii."""
        centre, rotation, size = posed(kind)
        half_axis = rotation[..., :, 2] * size[:, 1, None]
        return np.stack([centre - half_axis, centre + half_axis], axis=-2), size[:, 0]

    def semi_axes(*kind):
        """A box's or ellipsoid's centre and its three half-axis vectors [B, T, n, 4, 3]."""
        centre, rotation, size = posed(*kind)
        return np.concatenate([centre[..., None, :], np.swapaxes(rotation, -1, -2) * size[:, :, None]], axis=-2)

    capsules, capsule_radius = along_z(GEOM_CAPSULE)
    cylinders, cylinder_radius = along_z(GEOM_CYLINDER)
    spheres, _, sphere_size = posed(GEOM_SPHERE)
    drawn_as_boxes = kinds[np.isin(kinds, (GEOM_BOX, GEOM_MESH)) & (bodies >= 0)]
    return EpisodeShapes(
        frame_dt,
        capsules,
        capsule_radius,
        spheres,
        sphere_size[:, 0],
        semi_axes(GEOM_BOX, GEOM_MESH),
        np.asarray(rollout.extras["torso_position"], float)[..., :2],
        rollout,
        cylinders=cylinders,
        cylinder_radius=cylinder_radius,
        ellipsoids=semi_axes(GEOM_ELLIPSOID),
        mesh_boxes=drawn_as_boxes == GEOM_MESH,
    )


def _half_sizes(system, chosen: np.ndarray, kinds: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    """Each chosen geom's size (a box's half-edges, an ellipsoid's semi-axes, a capsule's
    or cylinder's radius and half-length), and for a mesh the half-edges of its bounding
    box (MuJoCo's geom_aabb: centred on the geom's frame, as compiled)."""
    half = sizes.copy()
    mesh = kinds == GEOM_MESH
    if mesh.any():
        half[mesh] = np.asarray(system.geom_aabb, float)[chosen[mesh], 3:]
    return half

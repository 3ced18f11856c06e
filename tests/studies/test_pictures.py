"""Filmstrips and torso paths, drawn from posed shapes with no simulator and no display."""

import numpy as np
import pytest
from matplotlib.image import imread

from aurora_core.grids import Grid
from aurora_core.records import EpisodeShapes
from aurora_studies import pictures


def walking_shapes(episodes=2, frames=12):
    """A box body with two legs and two feet; episode e walks along x at speed e + 1 and
    episode 1 also turns upside down, so that the two episodes look different."""
    t = np.linspace(0, 1, frames)
    boxes = np.zeros((episodes, frames, 1, 4, 3))
    capsules = np.zeros((episodes, frames, 2, 2, 3))
    spheres = np.zeros((episodes, frames, 2, 3))
    for e in range(episodes):
        x = (e + 1) * 0.3 * t
        angle = np.pi * t * e
        boxes[e, :, 0, 0] = np.stack([x, 0 * t, 0.15 + 0 * t], -1)
        boxes[e, :, 0, 1] = [0.11, 0, 0]
        boxes[e, :, 0, 2] = np.stack([0 * t, 0.09 * np.cos(angle), 0.09 * np.sin(angle)], -1)
        boxes[e, :, 0, 3] = np.stack([0 * t, -0.02 * np.sin(angle), 0.02 * np.cos(angle)], -1)
        for leg, side in enumerate((1, -1)):
            hip = boxes[e, :, 0, 0] + side * boxes[e, :, 0, 2]
            foot = hip + np.array([0.05, side * 0.05, -0.14])
            capsules[e, :, leg] = np.stack([hip, foot], 1)
            spheres[e, :, leg] = foot
    path = boxes[:, :, 0, 0, :2]
    return EpisodeShapes(0.1, capsules, np.full(2, 0.01), spheres, np.full(2, 0.02), boxes, path)


def test_shapes_of_the_wrong_size_are_refused():
    shapes = walking_shapes()
    with pytest.raises(ValueError, match="capsules"):
        EpisodeShapes(
            0.1,
            shapes.capsules[:, :3],
            shapes.capsule_radius,
            shapes.spheres,
            shapes.sphere_radius,
            shapes.boxes,
            shapes.path,
        )


def test_every_keeps_every_nth_frame_and_its_interval():
    shapes = walking_shapes(frames=12).every(4)
    assert shapes.frames == 3 and shapes.frame_dt == pytest.approx(0.4)
    assert shapes.frame_values().shape == (2, 3, 2 * 6 + 2 * 3 + 12)


def coloured_pixels(path):
    pixels = imread(path)[..., :3]
    return pixels, (pixels.max(axis=2) - pixels.min(axis=2)) > 0.1


def test_a_filmstrip_draws_the_body_and_differs_between_episodes(tmp_path):
    shapes = walking_shapes()
    first, second = tmp_path / "first.png", tmp_path / "second.png"
    pictures.filmstrip(shapes, first, episode=0, frames=6, title="walker")
    pictures.filmstrip(shapes, second, episode=1, frames=6, title="walker")
    pixels, coloured = coloured_pixels(first)
    # The ground and the shadows are grey; the body is the one coloured thing, in 6 frames.
    assert coloured.mean() > 0.01, "the body is not drawn"
    other, _ = coloured_pixels(second)
    # The camera frames each episode whole, so a longer walk makes a differently shaped strip.
    assert pixels.shape != other.shape or np.abs(pixels - other).mean() > 0.005
    height = min(len(pixels), len(other))
    assert np.abs(pixels[:height] - other[:height]).mean() > 0.005


def test_a_filmstrip_asks_for_a_possible_number_of_frames(tmp_path):
    with pytest.raises(ValueError, match="between 1 and 12"):
        pictures.filmstrip(walking_shapes(), tmp_path / "film.png", frames=20)


def test_ground_paths_draw_each_path_over_the_grid(tmp_path):
    shapes = walking_shapes()
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (10, 10), ("final x (m)", "final y (m)"))
    both, one = tmp_path / "both.png", tmp_path / "one.png"
    pictures.ground_paths(shapes.path, ["a", "b"], grid, both)
    pictures.ground_paths(shapes.path[:1], ["a"], grid, one)
    pixels, coloured = coloured_pixels(both)
    assert coloured.sum() > 200
    assert np.abs(pixels - coloured_pixels(one)[0]).mean() > 0.001


def solids_only(frames=4):
    """One cylinder lying along x and one ellipsoid, at rest, and nothing else."""
    cylinders = np.tile(np.array([[[-0.1, 0.0, 0.1], [0.1, 0.0, 0.1]]]), (1, frames, 1, 1, 1))
    ellipsoids = np.tile(np.array([[[0.3, 0.0, 0.1], [0.08, 0, 0], [0, 0.05, 0], [0, 0, 0.03]]]), (1, frames, 1, 1, 1))
    nothing = np.zeros((1, frames, 0, 3))
    return EpisodeShapes(
        0.1,
        np.zeros((1, frames, 0, 2, 3)),
        np.zeros(0),
        nothing,
        np.zeros(0),
        np.zeros((1, frames, 0, 4, 3)),
        np.zeros((1, frames, 2)),
        cylinders=cylinders,
        cylinder_radius=np.array([0.04]),
        ellipsoids=ellipsoids,
    )


def test_shapes_left_out_are_none_of_their_kind_and_every_field_is_checked():
    shapes = walking_shapes()
    assert shapes.cylinders.shape == (2, 12, 0, 2, 3) and shapes.ellipsoids.shape == (2, 12, 0, 4, 3)
    assert shapes.mesh_boxes.tolist() == [False]
    with pytest.raises(ValueError, match="cylinders"):
        EpisodeShapes(
            *(0.1, shapes.capsules, shapes.capsule_radius, shapes.spheres, shapes.sphere_radius, shapes.boxes),
            shapes.path,
            cylinders=np.zeros((2, 12, 1, 2, 3)),
        )
    with pytest.raises(ValueError, match="mesh_boxes"):
        EpisodeShapes(
            *(0.1, shapes.capsules, shapes.capsule_radius, shapes.spheres, shapes.sphere_radius, shapes.boxes),
            shapes.path,
            mesh_boxes=np.zeros(3, bool),
        )


def test_take_and_every_keep_cylinders_and_ellipsoids():
    shapes = solids_only(frames=4)
    kept = shapes.every(2).take(np.array([0]))
    assert kept.cylinders.shape == (1, 2, 1, 2, 3) and kept.ellipsoids.shape == (1, 2, 1, 4, 3)
    np.testing.assert_array_equal(kept.cylinders[0, 1], shapes.cylinders[0, 2])
    assert kept.frame_values().shape == (1, 2, 6 + 12)


def test_an_ellipsoid_s_outline_is_the_image_of_its_surface():
    camera = pictures.Camera()
    semi_axes = np.array([[0.08, 0, 0], [0.02, 0.05, 0], [0, 0.01, 0.03]]).T  # one per column
    projection = np.stack([camera.right, camera.up])
    outline = pictures._ellipse(np.zeros(2), projection @ semi_axes)
    # Every point of the surface projects inside the outline, and the outline touches it:
    # the support of the projected surface in each direction equals the outline's.
    directions = np.random.default_rng(0).normal(size=(4000, 3))
    surface = (directions / np.linalg.norm(directions, axis=1, keepdims=True)) @ semi_axes.T
    screen = surface @ projection.T
    for angle in np.linspace(0, np.pi, 7):
        towards = np.array([np.cos(angle), np.sin(angle)])
        assert (outline @ towards).max() == pytest.approx((screen @ towards).max(), rel=2e-2)


def test_the_convex_hull_holds_every_point_and_only_extreme_ones():
    points = np.random.default_rng(1).uniform(-1, 1, (200, 2))
    hull = pictures.convex_hull(points)
    edges = np.roll(hull, -1, axis=0) - hull
    # Counter-clockwise: every point lies left of (or on) every edge.
    to_points = points[None] - hull[:, None]
    assert (edges[:, None, 0] * to_points[..., 1] - edges[:, None, 1] * to_points[..., 0] >= -1e-12).all()
    assert set(map(tuple, hull)) <= set(map(tuple, points)) and len(hull) >= 3


def test_a_filmstrip_draws_cylinders_and_ellipsoids_in_their_own_colours(tmp_path):
    film = tmp_path / "solids.png"
    pictures.filmstrip(solids_only(), film, frames=2)
    pixels = imread(film)[..., :3]
    for colour in (pictures.CYLINDER, pictures.ELLIPSOID):
        assert (np.abs(pixels - np.array(colour)).max(axis=2) < 0.02).sum() > 20, colour

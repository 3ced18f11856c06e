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

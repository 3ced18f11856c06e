"""The pictures TensorBoard gets: the coverage curve at every record, and the archive."""

import numpy as np

from aurora_plugins.reporters.tensorboard import curve_picture, grid_image


def test_the_curve_is_drawn_and_two_curves_draw_two_pictures():
    thresholds = np.linspace(-3.0, 0.0, 41)
    falling = curve_picture(thresholds, list(range(41, 0, -1)), "nav")
    flat = curve_picture(thresholds, [20] * 41, "nav")
    assert falling.shape == flat.shape and falling.shape[2] == 3 and falling.dtype == np.uint8
    assert falling.std() > 10  # not a blank image
    assert (falling != flat).any()


def test_the_archive_picture_nests_six_dimensions_into_a_square():
    points = np.random.default_rng(0).uniform(size=(50, 6))
    image = grid_image(points, np.arange(50.0), (0,) * 6, (1,) * 6, (5,) * 6, pixels_per_cell=1)
    assert image.shape == (125, 125, 3) and image.dtype == np.uint8
    assert (image != 255).any(axis=2).sum() == len({tuple(r) for r in np.floor(points * 5).astype(int)})

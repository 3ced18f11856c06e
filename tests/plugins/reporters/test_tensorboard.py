"""The coverage-curve picture TensorBoard gets at every record."""

import numpy as np

from aurora_plugins.reporters.tensorboard import curve_picture


def test_the_curve_is_drawn_and_two_curves_draw_two_pictures():
    thresholds = np.linspace(-3.0, 0.0, 41)
    falling = curve_picture(thresholds, list(range(41, 0, -1)), "nav")
    flat = curve_picture(thresholds, [20] * 41, "nav")
    assert falling.shape == flat.shape and falling.shape[2] == 3 and falling.dtype == np.uint8
    assert falling.std() > 10  # not a blank image
    assert (falling != flat).any()

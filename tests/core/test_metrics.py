import numpy as np

from aurora_core.metrics import coverage, coverage_curve, grid_image


def test_coverage_counts_cells_above_the_minimum_performance():
    points = np.array([[0.01, 0.01], [0.02, 0.02], [0.99, 0.99], [0.5, 0.5]])
    fitness = np.array([1.0, 2.0, -1.0, 0.5])
    assert coverage(points, fitness, (0, 0), (1, 1), (10, 10)) == 3
    assert coverage(points, fitness, (0, 0), (1, 1), (10, 10), min_fitness=0.0) == 2
    assert coverage_curve(points, fitness, (0, 0), (1, 1), (10, 10), [-2, 0.9, 5]) == [3, 1, 0]


def test_points_outside_the_bounds_fall_into_the_edge_cells():
    assert coverage(np.array([[-5.0, 9.0]]), np.zeros(1), (0, 0), (1, 1), (10, 10)) == 1


def test_grid_image_nests_six_dimensions_into_a_square():
    points = np.random.default_rng(0).uniform(size=(50, 6))
    image = grid_image(points, np.arange(50.0), (0,) * 6, (1,) * 6, (5,) * 6, pixels_per_cell=1)
    assert image.shape == (125, 125, 3) and image.dtype == np.uint8
    assert (image != 255).any(axis=2).sum() == len({tuple(r) for r in np.floor(points * 5).astype(int)})

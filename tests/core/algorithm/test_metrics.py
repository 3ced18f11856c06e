import numpy as np
import pytest

from aurora_core.algorithm.metrics import coverage, coverage_curve
from aurora_core.grids import grid_cells


def test_coverage_counts_cells_above_the_minimum_performance():
    points = np.array([[0.01, 0.01], [0.02, 0.02], [0.99, 0.99], [0.5, 0.5]])
    fitness = np.array([1.0, 2.0, -1.0, 0.5])
    assert coverage(points, fitness, (0, 0), (1, 1), (10, 10)) == 3
    assert coverage(points, fitness, (0, 0), (1, 1), (10, 10), min_fitness=0.0) == 2
    assert coverage_curve(points, fitness, (0, 0), (1, 1), (10, 10), [-2, 0.9, 5]) == [3, 1, 0]


def test_a_synthetic_archive_covers_the_cells_it_was_built_to_fill():
    rng = np.random.default_rng(1)
    chosen = rng.choice(50 * 50, size=300, replace=False)
    cells = np.stack(np.unravel_index(chosen, (50, 50)), 1)
    # Three policies per chosen cell, anywhere inside it; the best has fitness = its cell number.
    points = np.repeat(cells, 3, 0) + rng.uniform(0.01, 0.99, size=(900, 2))
    fitness = np.repeat(chosen.astype(float), 3) - np.tile([0.0, 1.0, 2.0], 300)
    low, high = (-1.0, 3.0), (1.0, 7.0)  # the grid spans [-1, 1] x [3, 7]
    points = low + points / 50 * (np.array(high) - low)
    assert coverage(points, fitness, low, high, (50, 50)) == 300
    for f_min in (-5.0, 100.0, 1234.5, 2499.0):
        assert coverage(points, fitness, low, high, (50, 50), f_min) == (chosen > f_min).sum()


def test_a_point_on_a_cell_edge_belongs_to_the_cell_above_it_and_the_top_edge_to_the_last():
    edges = np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.0], [1.0, 1.0]])
    cells = grid_cells(edges, (0, 0), (1, 1), (10, 10))
    assert cells.tolist() == [[0, 0], [1, 0], [2, 0], [9, 9]]
    assert coverage(edges, np.zeros(4), (0, 0), (1, 1), (10, 10)) == 4


def test_points_outside_the_bounds_are_clipped_into_the_nearest_edge_cell():
    outside = np.array([[-5.0, 0.55], [1.5, 0.55], [0.55, -0.01], [0.55, 99.0], [-1.0, -1.0]])
    assert grid_cells(outside, (0, 0), (1, 1), (10, 10)).tolist() == [[0, 5], [9, 5], [5, 0], [5, 9], [0, 0]]


def test_an_empty_archive_and_an_impossible_threshold_cover_nothing():
    assert coverage(np.zeros((0, 2)), np.zeros(0), (0, 0), (1, 1), (10, 10)) == 0
    assert coverage(np.zeros((0, 6)), np.zeros(0), (0,) * 6, (1,) * 6, (5,) * 6) == 0
    assert coverage(np.full((3, 2), 0.5), np.zeros(3), (0, 0), (1, 1), (10, 10), min_fitness=0.0) == 0
    assert coverage_curve(np.zeros((0, 2)), np.zeros(0), (0, 0), (1, 1), (10, 10), [-1, 0]) == [0, 0]


def test_a_policy_with_a_non_finite_descriptor_or_fitness_covers_nothing():
    points = np.array([[0.05, 0.05], [np.nan, 0.5], [0.5, 0.5], [0.95, 0.95]])
    assert coverage(points, np.array([0.0, 0.0, np.nan, 0.0]), (0, 0), (1, 1), (10, 10)) == 2


def test_a_six_dimensional_grid_counts_each_of_its_cells_once():
    rng = np.random.default_rng(2)
    points = rng.uniform(size=(400, 6))
    distinct = {tuple(row) for row in np.floor(points * 5).astype(int)}
    assert coverage(points, np.zeros(400), (0,) * 6, (1,) * 6, (5,) * 6) == len(distinct)


def test_the_recorded_qd_metrics_are_those_of_a_loop_over_the_archive(tiny_ae_run):
    """QD-score, coverage as a fraction, best and mean fitness in the last record,
    recomputed from archive.npz cell by cell with plain Python."""
    import math

    from aurora_core.runs import rundir

    archive, record = rundir.read_archive(tiny_ae_run.run_dir), tiny_ae_run.records[-1]
    for task in tiny_ae_run.components.tasks:
        fitness = [float(f) for f in archive[f"task_fitness/{task.name}"]]
        best: dict[tuple[int, ...], float] = {}
        for point, value in zip(archive[f"task_bd/{task.name}"], fitness, strict=True):
            cell = tuple(
                min(max(math.floor((float(x) - lo) / (hi - lo) * n), 0), n - 1)
                for x, lo, hi, n in zip(point, task.descriptor_low, task.descriptor_high, task.grid_shape, strict=True)
            )
            best[cell] = max(best.get(cell, -math.inf), value)
        cells = math.prod(task.grid_shape)
        assert record[f"coverage/{task.name}"] == len(best)
        assert record[f"coverage_fraction/{task.name}"] == pytest.approx(len(best) / cells)
        assert record[f"qd_score/{task.name}"] == pytest.approx(
            sum(max(value - task.fitness_low, 0.0) for value in best.values())
        )
        assert record[f"best_fitness/{task.name}"] == pytest.approx(max(fitness))
        assert record[f"mean_fitness/{task.name}"] == pytest.approx(sum(fitness) / len(fitness))

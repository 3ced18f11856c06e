"""QD metrics on the host: coverage given minimum performance, the QD-score, and the
best fitness of each cell of a task's grid."""

from __future__ import annotations

from typing import Any

import numpy as np

from aurora_core.grids import grid_cells, nested_grid_position


def coverage(descriptors: np.ndarray, fitness: np.ndarray, low, high, grid_shape, min_fitness: float = -np.inf) -> int:
    """Number of grid cells holding at least one policy with fitness > ``min_fitness``
    (strictly greater, as the paper defines it). A policy whose descriptor or fitness
    is not finite covers nothing."""
    descriptors, fitness = np.asarray(descriptors, float), np.asarray(fitness, float)
    keep = (fitness > min_fitness) & np.isfinite(fitness)
    if descriptors.ndim == 2:
        keep &= np.isfinite(descriptors).all(axis=1)
    if not keep.any():
        return 0
    cells = grid_cells(descriptors[keep], low, high, grid_shape)
    return int(np.unique(np.ravel_multi_index(cells.T, tuple(grid_shape))).size)


def filled_cells_best(descriptors: np.ndarray, fitness: np.ndarray, low, high, grid_shape) -> np.ndarray:
    """The best fitness of each filled cell (a 1-D array, one entry per filled cell),
    counting only policies whose descriptor and fitness are finite."""
    descriptors, fitness = np.asarray(descriptors, float), np.asarray(fitness, float)
    keep = np.isfinite(fitness)
    if descriptors.ndim == 2:
        keep &= np.isfinite(descriptors).all(axis=1)
    if not keep.any():
        return np.zeros(0)
    flat = np.ravel_multi_index(grid_cells(descriptors[keep], low, high, grid_shape).T, tuple(grid_shape))
    best = np.full(int(np.prod(grid_shape)), -np.inf)
    np.maximum.at(best, flat, fitness[keep])
    return best[np.isfinite(best)]


def qd_score(descriptors: np.ndarray, fitness: np.ndarray, low, high, grid_shape, offset: float) -> float:
    """The QD-score of a container in a task's grid: the sum over filled cells of the
    cell's best fitness minus ``offset`` (the task's declared lowest fitness), so that
    every filled cell adds a positive amount, as QDax and pyribs offset theirs. A cell
    whose best is at or below the offset adds nothing."""
    best = filled_cells_best(descriptors, fitness, low, high, grid_shape)
    return float(np.maximum(best - offset, 0.0).sum())


def cell_count(grid_shape) -> int:
    """How many cells a grid has: the most a coverage can reach."""
    return int(np.prod(tuple(grid_shape)))


# Minimum performances per coverage curve (a report's figure 2, TensorBoard's picture).
CURVE_POINTS = 41


def minimum_performances(fitness: np.ndarray, points: int = CURVE_POINTS) -> np.ndarray:
    """The f_min at which a coverage curve is read: from just below the lowest finite
    fitness (where the curve reads the total coverage) to the highest (where it reaches
    0); none when no fitness is finite."""
    values = np.asarray(fitness, float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return np.zeros(0)
    low, high = float(values.min()), float(values.max())
    return np.linspace(low - max(1e-6, 1e-3 * (high - low)), high, points)


def coverage_curve(descriptors, fitness, low, high, grid_shape, thresholds) -> list[int]:
    """Coverage for each minimum performance in ``thresholds`` (the paper's figure 2)."""
    return [coverage(descriptors, fitness, low, high, grid_shape, t) for t in thresholds]


def best_fitness_grid(descriptors: np.ndarray, fitness: np.ndarray, low, high, grid_shape) -> np.ndarray:
    """[height, width] best fitness per cell of the flattened grid (-inf where empty),
    row 0 at the lowest value of the second axis."""
    column, row, width, height = nested_grid_position(descriptors, low, high, grid_shape)
    best = np.full((height, width), -np.inf)
    np.maximum.at(best, (row, column), np.asarray(fitness, float))
    return best


def __getattr__(name: str) -> Any:
    # Grid was defined here until 0.3; it is a plugin-API type of the bottom layer now.
    if name == "Grid":
        from aurora_core import grids
        from aurora_core.deprecation import deprecated

        deprecated("metrics.Grid")
        return grids.Grid
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

"""QD metrics on the host: coverage given minimum performance, and archive pictures."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from aurora_core.protocols import Labelled, Task


@dataclass(frozen=True)
class Grid:
    """A task's descriptor grid: its bounds and cells per axis."""

    low: tuple[float, ...]
    high: tuple[float, ...]
    shape: tuple[int, ...]
    # Each axis's name with its unit, as figures label it; not part of the grid itself.
    labels: tuple[str, ...] = field(default=(), compare=False)

    @property
    def cells(self) -> int:
        """How many cells the grid has."""
        return int(np.prod(self.shape))

    @classmethod
    def of(cls, task: Task) -> Grid:
        """The grid a Task declares, with the axis labels it declares (the optional
        ``descriptor_labels``, one per axis)."""
        labels = tuple(map(str, task.descriptor_labels)) if isinstance(task, Labelled) else ()
        return cls(
            tuple(map(float, task.descriptor_low)),
            tuple(map(float, task.descriptor_high)),
            tuple(map(int, task.grid_shape)),
            labels if len(labels) == len(task.grid_shape) else (),
        )


def grid_cells(
    descriptors: Any, low: Sequence[float], high: Sequence[float], grid_shape: Sequence[int], xp: Any = np
) -> Any:
    """[N, k] descriptors to [N, k] integer cell indices: the one cell rule of the
    metrics (numpy, float64) and of the grid container (``xp`` jax.numpy, float32, in jit).

    Axis i of the grid splits [low_i, high_i] into grid_shape[i] equal cells, each
    closed below and open above, except the last, which also holds high_i. A point
    outside the bounds is clipped into the nearest edge cell: a task's bounds are where
    its grid is drawn, not a filter, so a policy that walked past them still covers
    the border cell it is nearest to.
    """
    real, integer = (np.float64, np.int64) if xp is np else (xp.float32, xp.int32)
    lower, upper, shape = xp.asarray(low, real), xp.asarray(high, real), xp.asarray(grid_shape, integer)
    scaled = (xp.asarray(descriptors, real) - lower) / (upper - lower) * shape
    return xp.clip(xp.floor(scaled), 0, shape - 1).astype(integer)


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


def nested_grid_position(descriptors: np.ndarray, low, high, grid_shape) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Each descriptor's (column, row) in the grid flattened to two dimensions, and the
    flat grid's width and height. Axes of even index nest across, odd ones down, as in
    Cully et al. (2014): the 6-D duty-factor grid of 5 bins becomes 125 x 125 cells,
    the first axis's bin the coarsest step. A 2-D grid is itself."""
    shape = tuple(grid_shape)
    cells = grid_cells(descriptors, low, high, shape).reshape(-1, len(shape))
    across, down = list(range(0, len(shape), 2)), list(range(1, len(shape), 2))
    width = int(np.prod([shape[a] for a in across]))
    height = int(np.prod([shape[a] for a in down])) if down else 1
    column = np.asarray(np.ravel_multi_index(tuple(cells[:, across].T), [shape[a] for a in across]))
    row = (
        np.asarray(np.ravel_multi_index(tuple(cells[:, down].T), [shape[a] for a in down]))
        if down
        else np.zeros(len(cells), int)
    )
    return column, row, width, height


def best_fitness_grid(descriptors: np.ndarray, fitness: np.ndarray, low, high, grid_shape) -> np.ndarray:
    """[height, width] best fitness per cell of the flattened grid (-inf where empty),
    row 0 at the lowest value of the second axis."""
    column, row, width, height = nested_grid_position(descriptors, low, high, grid_shape)
    best = np.full((height, width), -np.inf)
    np.maximum.at(best, (row, column), np.asarray(fitness, float))
    return best


def grid_image(
    descriptors: np.ndarray, fitness: np.ndarray, low, high, grid_shape, pixels_per_cell: int = 4
) -> np.ndarray:
    """An HWC uint8 picture of the archive in a task's grid, each cell coloured by best fitness.

    Grids of more than two axes are nested (``nested_grid_position``).
    """
    best = best_fitness_grid(descriptors, fitness, low, high, grid_shape)
    image = np.full((*best.shape, 3), 255, np.uint8)
    filled = np.isfinite(best)
    if filled.any():
        values = best[filled]
        span = values.max() - values.min()
        image[filled] = _viridis((values - values.min()) / span if span > 0 else np.ones_like(values))
    image = np.flipud(image)  # the second descriptor axis grows upwards
    return image.repeat(pixels_per_cell, 0).repeat(pixels_per_cell, 1)


_VIRIDIS_STOPS = np.array([[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], float)


def _viridis(t: np.ndarray) -> np.ndarray:
    position = np.clip(t, 0, 1) * (len(_VIRIDIS_STOPS) - 1)
    lower = np.minimum(position.astype(int), len(_VIRIDIS_STOPS) - 2)
    fraction = (position - lower)[:, None]
    colours = _VIRIDIS_STOPS[lower] * (1 - fraction) + _VIRIDIS_STOPS[lower + 1] * fraction
    return colours.astype(np.uint8)

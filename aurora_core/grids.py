"""A task's descriptor grid and the one rule that puts a descriptor in a cell: a type of
the plugin API (``Gridded.grid``, ``DescriptorSpace.grid``), below the algorithm, so that
the protocols and records can name it without importing upwards."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np


class DeclaresGrid(Protocol):
    """What ``Grid.of`` reads of a Task (aurora_core.protocols.Task): its bounds and
    cells per axis. Named here so that this bottom module imports no protocol."""

    @property
    def descriptor_low(self) -> Sequence[float]:
        """The lower bound of each descriptor axis."""
        ...

    @property
    def descriptor_high(self) -> Sequence[float]:
        """The upper bound of each descriptor axis."""
        ...

    @property
    def grid_shape(self) -> Sequence[int]:
        """Cells per descriptor axis."""
        ...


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
    def of(cls, task: DeclaresGrid) -> Grid:
        """The grid a Task declares, with the axis labels it declares (the optional
        ``descriptor_labels`` of ``protocols.Labelled``, one per axis)."""
        labels = tuple(map(str, getattr(task, "descriptor_labels", ())))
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

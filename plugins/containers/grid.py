"""MAP-Elites' grid: one elite per cell of a regular grid over the descriptor space.

A candidate's cell follows the coverage metric's rule (aurora_core.grids.grid_cells):
cells closed below and open above, the last also holding the upper bound, and a
descriptor outside the bounds clipped into the nearest edge cell. So a grid over a
task's own bounds and cells holds exactly one member per covered cell.

The grid is sized from the run: with a hand-coded BD (HC-x) it is task x's grid, which
the descriptor declares. Options override any part of it. AURORA's latent codes are
standardised by the engine and declare no grid, so a grid over them needs bounds in
standard deviations and a number of cells that fits ``MAX_CELLS``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from aurora_core.plugin_api import (
    ADDED,
    REJECTED,
    REPLACED,
    AddInfo,
    ConfigError,
    DescriptorSpace,
    Evaluation,
    Grid,
    Population,
    grid_cells,
    setting,
)

# Every cell is a slot of every stored array, observations included for AURORA: at the
# hexapod's 18 streams of 50 samples, 100,000 cells hold 360 MB of observations.
MAX_CELLS = 100_000


class GridState(struct.PyTreeNode):
    genotypes: jax.Array  # [cells, G]
    descriptors: jax.Array  # [cells, d]
    fitness: jax.Array  # [cells]; -inf where the cell is empty
    evaluation: Evaluation  # leaves [cells, ...]

    @property
    def occupied(self) -> jax.Array:
        return jnp.isfinite(self.fitness)


Bound = float | tuple[float, ...]
Cells = int | tuple[int, ...]


def _per_axis(value, dimension: int, name: str) -> tuple:
    if isinstance(value, tuple):
        if len(value) != dimension:
            raise ConfigError(
                f"container option {name} has {len(value)} values for {dimension}-D descriptors; "
                f"give {dimension} values or one for every axis"
            )
        return value
    return (value,) * dimension


def resolved_grid(
    dimension: int, low: Bound | None, high: Bound | None, cells: Cells | None, space: DescriptorSpace | None
) -> Grid:
    """The grid of ``dimension``-D descriptors: the options given, the rest from the grid
    the descriptor declares; ConfigError saying what to set when neither gives it."""
    declared = space.grid if space is not None else None
    if declared is not None and len(declared.shape) != dimension:
        declared = None  # declared for another space than the one described
    if space is not None and space.standardised and (low is None or high is None):
        raise ConfigError(
            "the grid container cannot place standardised BDs (AURORA's latent codes, which move "
            "with the container) without bounds in standard deviations: set "
            "-o container.low=-2 -o container.high=2 and -o container.cells=N with N^latent_dim "
            f"at most {MAX_CELLS:,} cells (at {setting('latent_dim')} 2, N <= {math.isqrt(MAX_CELLS)})"
        )
    missing = [
        name for name, value in (("low", low), ("high", high), ("cells", cells)) if value is None and declared is None
    ]
    if missing:
        raise ConfigError(
            f"the grid container needs its {', '.join(missing)}: the descriptor declares no grid "
            "(only a hand-coded BD declares its task's); set them with "
            + " ".join(f"-o container.{name}=..." for name in missing)
        )

    def pick(value, name: str, kind: type, declared_value: tuple | None) -> tuple:
        if value is not None:
            return tuple(map(kind, _per_axis(value, dimension, name)))
        assert declared_value is not None  # refused above when neither gives it
        return declared_value

    grid = Grid(
        pick(low, "low", float, declared and declared.low),
        pick(high, "high", float, declared and declared.high),
        pick(cells, "cells", int, declared and declared.shape),
    )
    if any(h <= lo for lo, h in zip(grid.low, grid.high, strict=True)):
        raise ConfigError(f"the grid's high bounds {grid.high} must be above its low bounds {grid.low} on every axis")
    if any(n < 1 for n in grid.shape):
        raise ConfigError(f"the grid's cells per axis must be at least 1, got {grid.shape}")
    total = math.prod(grid.shape)
    if total > MAX_CELLS:
        raise ConfigError(
            f"a grid of {' x '.join(map(str, grid.shape))} = {total:,} cells is over the cap of "
            f"{MAX_CELLS:,}; lower the cells per axis (-o container.cells=N) or the descriptor's dimension"
        )
    return grid


@dataclass(frozen=True)
class GridContainer:
    """MAP-Elites: one elite per grid cell; the fittest candidate of a cell wins it.

    ``low``, ``high`` (one value for every axis, or one per axis) and ``cells`` (per
    axis) default to the grid the run's descriptor declares: task x's grid for HC-x.
    """

    low: Bound | None = None
    high: Bound | None = None
    cells: Cells | None = None
    descriptor_space: DescriptorSpace | None = None
    _grid: Grid | None = field(init=False, default=None, repr=False)

    def __post_init__(self) -> None:
        if self.descriptor_space is not None:
            object.__setattr__(self, "_grid", self.grid(self.descriptor_space.dimension))

    def grid(self, dimension: int) -> Grid:
        """The grid this container lays over ``dimension``-D descriptors."""
        if self._grid is not None and len(self._grid.shape) == dimension:
            return self._grid
        return resolved_grid(dimension, self.low, self.high, self.cells, self.descriptor_space)

    def cell_of(self, descriptors: jax.Array) -> jax.Array:
        """The flat cell index [B] of descriptors [B, d] (row-major over the grid's axes)."""
        grid = self.grid(descriptors.shape[1])
        # A non-finite descriptor belongs to an invalid candidate, which never enters;
        # it is sent to the lowest cell only to keep the index in range.
        finite = jnp.where(jnp.isfinite(descriptors), descriptors, jnp.asarray(grid.low, descriptors.dtype))
        per_axis = grid_cells(finite, grid.low, grid.high, grid.shape, xp=jnp)
        strides = np.cumprod((1, *grid.shape[:0:-1]))[::-1].astype(np.int32)
        return per_axis @ jnp.asarray(strides)

    def init(self, genotype_size: int, descriptor_size: int, evaluation: Evaluation, capacity: int) -> GridState:
        """An empty grid: one slot per cell, whatever ``capacity`` the engine suggests."""
        cells = math.prod(self.grid(descriptor_size).shape)
        return GridState(
            genotypes=jnp.zeros((cells, genotype_size)),
            descriptors=jnp.zeros((cells, descriptor_size)),
            fitness=jnp.full((cells,), -jnp.inf),
            evaluation=jax.tree.map(lambda x: jnp.zeros((cells, *x.shape[1:]), x.dtype), evaluation),
        )

    def add(
        self, state: GridState, genotypes: jax.Array, descriptors: jax.Array, fitness: jax.Array, evaluation: Evaluation
    ) -> tuple[GridState, AddInfo]:
        """Each cell's best valid candidate of the batch (the lowest batch index among
        equals) takes the cell if the cell is empty or its elite is strictly less fit."""
        cells = state.fitness.shape[0]
        cell = self.cell_of(descriptors)
        valid = evaluation.valid & jnp.all(jnp.isfinite(descriptors), axis=1) & jnp.isfinite(fitness)
        score = jnp.where(valid, fitness, -jnp.inf)
        best_of_cell = jax.ops.segment_max(score, cell, num_segments=cells)
        index = jnp.arange(score.shape[0])
        is_best = valid & (score == best_of_cell[cell])
        first_best = jax.ops.segment_min(jnp.where(is_best, index, score.shape[0]), cell, num_segments=cells)
        incumbent = state.fitness[cell]
        enters = is_best & (first_best[cell] == index) & (score > incumbent)
        # Winners hold distinct cells, so the scatter has no two writes to one slot; the
        # others are sent past the end and dropped.
        slot = jnp.where(enters, cell, cells)

        def put(stored, value):
            return stored.at[slot].set(value.astype(stored.dtype), mode="drop")

        state = state.replace(
            genotypes=put(state.genotypes, genotypes),
            descriptors=put(state.descriptors, descriptors),
            fitness=put(state.fitness, fitness),
            evaluation=jax.tree.map(put, state.evaluation, evaluation),
        )
        status = jnp.where(enters, jnp.where(jnp.isfinite(incumbent), REPLACED, ADDED), REJECTED)
        return state, AddInfo(status.astype(jnp.int32))

    def rebuild(self, state: GridState, descriptors: jax.Array, evaluation: Evaluation) -> GridState:
        """Every member re-binned under its new BD: each cell keeps the fittest member
        that now falls in it, so members that come to share a cell are lost and the grid
        never grows at a rebuild. With unchanged BDs (HC, MeS) it is the same grid."""
        empty = state.replace(fitness=jnp.full_like(state.fitness, -jnp.inf))
        members = evaluation.replace(valid=evaluation.valid & state.occupied)
        return self.add(empty, state.genotypes, descriptors, state.fitness, members)[0]

    def population(self, state: GridState) -> Population:
        return Population(state.genotypes, state.descriptors, state.fitness, state.evaluation, state.occupied)

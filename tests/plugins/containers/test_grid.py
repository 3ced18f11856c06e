"""MAP-Elites' grid: the add rule on a hand-computed batch, rebuilds, its sizing from the run."""

import math

import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.algorithm import metrics
from aurora_core.assembly.building import assemble
from aurora_core.assembly.config import resolve_config
from aurora_core.errors import ConfigError
from aurora_core.grids import Grid
from aurora_core.records import ADDED, REJECTED, REPLACED, DescriptorSpace
from aurora_core.runs import rundir
from aurora_core.testing import check_container
from aurora_plugins.containers.grid import MAX_CELLS, GridContainer
from tests.helpers import TINY, evaluations

# A 2 x 2 grid over [0, 1]^2: cell = 2 * (x >= 0.5) + (y >= 0.5).
SQUARE = GridContainer(low=0.0, high=1.0, cells=2)


def add(state, points, fitness, valid: bool | list[bool] = True, first_genotype=0):
    count = len(points)
    genotypes = jnp.arange(first_genotype, first_genotype + count, dtype=jnp.float32)[:, None]
    return SQUARE.add(
        state, genotypes, jnp.asarray(points, jnp.float32), jnp.asarray(fitness, jnp.float32), evaluations(count, valid)
    )


def members(state):
    """{cell: (genotype, fitness)} of the occupied cells."""
    occupied = np.asarray(state.occupied)
    return {
        int(cell): (float(state.genotypes[cell, 0]), float(state.fitness[cell])) for cell in np.flatnonzero(occupied)
    }


def test_the_kit_passes_in_two_and_three_dimensions():
    check_container(GridContainer(low=0.0, high=1.0, cells=4))
    check_container(GridContainer(low=(0.0, 0.0, 0.0), high=(1.0, 1.0, 1.0), cells=(3, 4, 5)), descriptor_size=3)


def test_a_hand_computed_batch_best_per_cell_ties_to_the_lowest_index_invalid_rows_never():
    empty = SQUARE.init(1, 2, evaluations(1), capacity=1)
    points = [
        [0.1, 0.1],
        [0.2, 0.3],
        [0.4, 0.4],  # cell 0: fitness 1, 3, 3 -> index 1 (tie with 2)
        [0.1, 0.9],  # cell 1: alone
        [0.9, 0.1],
        [0.8, 0.2],  # cell 2: the fitter one is invalid -> index 4
        [np.nan, 0.9],  # not finite: rejected
        [1.0, 1.0],
        [2.0, 5.0],  # cell 3: the upper bound and beyond it; the second is fitter
    ]
    fitness = [1, 3, 3, 0, 2, 9, 5, 1, 4]
    valid = [True, True, True, True, True, False, True, True, True]
    state, info = add(empty, points, fitness, valid)
    assert members(state) == {0: (1.0, 3.0), 1: (3.0, 0.0), 2: (4.0, 2.0), 3: (8.0, 4.0)}
    assert np.asarray(info.status).tolist() == [
        REJECTED,
        ADDED,
        REJECTED,
        ADDED,
        ADDED,
        REJECTED,
        REJECTED,
        REJECTED,
        ADDED,
    ]
    # Against stored elites: strictly fitter replaces, equal keeps the elite, less is refused.
    state, info = add(state, [[0.3, 0.3], [0.3, 0.7], [0.7, 0.3]], [3, 0.5, 1], first_genotype=20)
    assert members(state) == {0: (1.0, 3.0), 1: (21.0, 0.5), 2: (4.0, 2.0), 3: (8.0, 4.0)}
    assert np.asarray(info.status).tolist() == [REJECTED, REPLACED, REJECTED]


def test_an_infinite_fitness_never_enters():
    empty = SQUARE.init(1, 2, evaluations(1), capacity=1)
    state, info = add(empty, [[0.1, 0.1], [0.9, 0.9]], [np.inf, -np.inf])
    assert members(state) == {} and int(info.added) == 0


def test_the_cells_are_the_coverage_metric_s_so_coverage_equals_the_size():
    grid = Grid((-1.0, 0.0), (1.0, 2.0), (7, 5))
    container = GridContainer(low=grid.low, high=grid.high, cells=grid.shape)
    points = np.random.default_rng(0).uniform(-1.5, 2.5, (400, 2)).astype(np.float32)
    state, _ = container.add(
        container.init(1, 2, evaluations(1), 1),
        jnp.zeros((400, 1)),
        jnp.asarray(points),
        jnp.zeros(400),
        evaluations(400),
    )
    occupied = np.asarray(state.occupied)
    expected = np.ravel_multi_index(metrics.grid_cells(points, grid.low, grid.high, grid.shape).T, grid.shape)
    assert np.flatnonzero(occupied).tolist() == sorted(set(expected.tolist()))
    stored = np.asarray(state.descriptors)[occupied]
    assert metrics.coverage(stored, np.zeros(len(stored)), grid.low, grid.high, grid.shape) == occupied.sum()


def test_a_rebuild_with_the_same_bds_is_the_same_grid_and_one_under_a_moved_frame_keeps_each_cell_s_best():
    empty = SQUARE.init(1, 2, evaluations(1), capacity=1)
    state, _ = add(empty, [[0.1, 0.1], [0.1, 0.9], [0.9, 0.1], [0.9, 0.9]], [1, 2, 3, 4])
    population = SQUARE.population(state)
    same = SQUARE.rebuild(state, population.descriptors, population.evaluation)
    assert members(same) == members(state)
    # The frame moves: every x halves, so the two right-hand cells fall into the left-hand ones.
    moved = SQUARE.rebuild(state, population.descriptors * jnp.array([0.5, 1.0]), population.evaluation)
    assert members(moved) == {0: (2.0, 3.0), 1: (3.0, 4.0)}


def test_its_grid_comes_from_the_descriptor_and_options_override_it():
    nav = Grid((-1.25, -1.25), (1.25, 1.25), (50, 50))
    assert GridContainer(descriptor_space=DescriptorSpace(2, grid=nav)).grid(2) == nav
    assert GridContainer(cells=10, descriptor_space=DescriptorSpace(2, grid=nav)).grid(2) == Grid(
        nav.low, nav.high, (10, 10)
    )
    assert (
        GridContainer(low=-2, high=2, cells=3, descriptor_space=DescriptorSpace(10, standardised=True)).grid(10).shape
        == (3,) * 10
    )


@pytest.mark.parametrize(
    ("options", "space", "message"),
    [
        ({}, DescriptorSpace(10, standardised=True), "bounds in standard deviations"),
        ({"cells": 5}, DescriptorSpace(2, standardised=True), "bounds in standard deviations"),
        ({"low": -2.0, "high": 2.0, "cells": 4}, DescriptorSpace(10, standardised=True), "1,048,576 cells"),
        ({}, DescriptorSpace(18), "needs its low, high, cells"),
        ({"low": 0.0, "high": 1.0}, DescriptorSpace(18), "needs its cells"),
        ({"low": (0.0, 1.0, 2.0), "high": 3.0, "cells": 2}, DescriptorSpace(2), "has 3 values for 2-D"),
        ({"low": 1.0, "high": 1.0, "cells": 2}, DescriptorSpace(2), "must be above its low bounds"),
        ({"low": 0.0, "high": 1.0, "cells": 0}, DescriptorSpace(2), "at least 1"),
    ],
)
def test_a_grid_it_cannot_lay_is_refused_with_what_to_set(options, space, message):
    with pytest.raises(ConfigError, match=message):
        GridContainer(**options, descriptor_space=space)


def test_the_cap_is_the_documented_number():
    side = math.isqrt(MAX_CELLS)
    GridContainer(low=-2.0, high=2.0, cells=side, descriptor_space=DescriptorSpace(2, standardised=True))
    with pytest.raises(ConfigError, match=f"over the cap of {MAX_CELLS:,}"):
        GridContainer(low=-2.0, high=2.0, cells=side + 1, descriptor_space=DescriptorSpace(2, standardised=True))


def grid_config(**flags):
    values = {key: value for key, value in TINY.items() if key != "target_size"}
    return resolve_config(None, values, {"components": {"container": "grid", **flags.pop("components", {})}, **flags})


def test_an_hc_run_gets_its_task_s_grid_with_no_options(registry):
    for task in ("nav", "forw"):
        assembly = assemble(grid_config(components={"descriptor": "hc", "task": task}), registry)
        run_task, container = assembly.components.task, assembly.components.container
        assert isinstance(container, GridContainer)
        assert container.grid(len(run_task.descriptor_low)) == Grid.of(run_task)


def test_target_size_is_refused_by_a_container_without_size_control_unless_the_preset_gave_it(registry):
    for flags in ({"target_size": 50}, {"options": {"container": {"target_size": 50}}}):
        with pytest.raises(ConfigError, match="target_size 50 .* has no container-size control"):
            assemble(grid_config(components={"descriptor": "hc", "task": "nav"}, **flags), registry)
    quick = resolve_config(
        None,
        {**{k: v for k, v in TINY.items() if k != "target_size"}, "preset": "quick"},
        {"components": {"container": "grid", "descriptor": "hc", "task": "nav"}},
    )
    assert quick.target_size == 1000 and "target_size" in quick.preset_settings
    assert not hasattr(assemble(quick, registry).components.container, "target_size")


@pytest.mark.slow
def test_a_grid_run_with_hc_covers_its_own_task_once_per_member(registry, tmp_path):
    from aurora_core.assembly.building import build_reporters
    from aurora_core.runs.runner import run

    config = grid_config(components={"descriptor": "hc", "task": "nav"})
    run(
        config,
        assemble(config, registry),
        rundir.prepare_run_directory(tmp_path / "run"),
        build_reporters(config, registry),
    )
    last = rundir.read_metrics(tmp_path / "run")[-1]
    archive = rundir.read_archive(tmp_path / "run")
    assert last["archive_size"] == len(archive["fitness"]) == last["coverage/nav"] > 1
    # HC never reads its members' observations, so none are kept.
    assert archive["observation"].shape[1] == 0

"""The explorer page's choices, checked against a second, direct computation."""

import dataclasses
from pathlib import Path

import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.grids import Grid, grid_cells
from aurora_studies import explore
from aurora_studies.model import RunResult

GRIDS = {"a": Grid((0.0, 0.0), (1.0, 1.0), (4, 4)), "b": Grid((0.0,) * 3, (1.0,) * 3, (2, 2, 2))}


def container(size=200, seed=0):
    rng = np.random.default_rng(seed)
    archive = {"genotype": rng.uniform(size=(size, 5)), "descriptor": rng.normal(size=(size, 3))}
    for task, grid in GRIDS.items():
        archive[f"task_bd/{task}"] = rng.uniform(-0.2, 1.2, size=(size, len(grid.shape)))
        archive[f"task_fitness/{task}"] = rng.normal(size=size)
    archive["task_bd/a"][0] = np.nan  # covers nothing, as in metrics.coverage
    return RunResult(archive, [], GRIDS, "a", run_dir=Path("run"), variant="aurora", seed=seed)


def test_grid_positions_fill_as_many_cells_as_the_coverage_metric_counts():
    run = container()
    for task, grid in GRIDS.items():
        cells = explore.grid_positions(run, task, grid)
        filled = len(set(cells[cells >= 0].tolist()))
        assert filled == metrics.coverage(
            run.arrays[f"task_bd/{task}"], run.arrays[f"task_fitness/{task}"], grid.low, grid.high, grid.shape
        )
    assert explore.grid_positions(run, "a", GRIDS["a"])[0] == -1


def test_a_small_container_keeps_every_policy():
    kept = explore.kept_policies(container(size=50), GRIDS, limit=50)
    assert kept.indices.tolist() == list(range(50)) and kept.rule == "all 50 policies"


def test_a_large_container_keeps_the_best_of_each_cell_of_every_grid():
    run = container()
    kept = explore.kept_policies(run, GRIDS, limit=100)
    expected = set()
    for task, grid in GRIDS.items():  # a second implementation: a loop over the cells
        bd = run.arrays[f"task_bd/{task}"]
        finite = np.asarray(np.isfinite(bd).all(axis=1))
        cells = grid_cells(np.where(finite[:, None], bd, 0.0), grid.low, grid.high, grid.shape)
        fitness = run.arrays[f"task_fitness/{task}"]
        for cell in {tuple(c) for c, ok in zip(cells, finite, strict=True) if ok}:
            members = [i for i in range(len(fitness)) if finite[i] and tuple(cells[i]) == cell]
            expected.add(max(members, key=lambda i: (fitness[i], -i)))
    assert set(kept.indices.tolist()) == expected
    assert kept.rule.startswith(f"{len(expected)} of 200 policies: the best of each filled cell")


def test_a_limit_below_the_cells_keeps_the_fittest_of_the_best():
    run = container()
    everything = explore.kept_policies(run, GRIDS, limit=199)
    kept = explore.kept_policies(run, GRIDS, limit=5)
    fitness = run.arrays["task_fitness/a"]
    fittest = sorted(everything.indices.tolist(), key=lambda i: -fitness[i])[:5]
    assert sorted(kept.indices.tolist()) == sorted(fittest)
    assert "the fittest 5 of those" in kept.rule


def test_replays_agree_bit_for_bit_or_within_the_tolerance():
    containers = [
        {
            "task": "a",
            "episode": [0, -1, 1, 2],
            "fitness": {"a": [1.0, 2.0, 3.0, 0.1]},
            "replayed": {"a": [1.005, 2.5, 0.1]},
        }
    ]
    assert explore.replay_agreement(containers, tolerance=0.01) == (1, 2, 3)


def with_observations(run, observations):
    return dataclasses.replace(run, arrays={**run.arrays, "observation": observations})


class Recorder:
    position_observation_columns = (1, 2)


def test_recorded_paths_are_the_observation_s_position_columns_and_none_without_them():
    run = with_observations(container(size=6), np.arange(6 * 4 * 3, dtype=float).reshape(6, 4, 3))
    kept = np.array([4, 1])
    paths = explore.recorded_paths(run, Recorder(), kept)
    np.testing.assert_array_equal(paths, run.arrays["observation"][[4, 1]][:, :, 1:3])
    assert explore.recorded_paths(run, object(), kept) is None  # the simulator names no columns
    run = with_observations(run, np.zeros((6, 0, 3)))  # HC and MeS keep no observations
    assert explore.recorded_paths(run, Recorder(), kept) is None

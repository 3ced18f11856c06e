"""Compact runs: what a report reads of a run, small enough to commit.

A run directory holds its checkpoint and archive (megabytes: every genotype), and a
study's report needs neither. It needs each run's records, its re-evaluations'
summaries and, in each task's grid, the best fitness of each filled cell, with the
lowest and highest finite fitness of its members (a coverage curve's minimum
performances start and end there). ``write_compact`` keeps exactly that:

    <run>/config.json, metrics.jsonl, cpu.txt    copied as they are
    <run>/compact.npz                            per grid, its filled cells and their best
    <run>/reevaluations/<label>.json             each re-evaluation's summary

and ``read_compact`` reads it back as a run whose archive has one member per filled
cell, at the cell's centre, with the cell's best fitness (and, where they are not
already there, a member at the lowest and at the highest fitness that covers no
cell). Every coverage, coverage curve and minimum performance of that archive is the
run's own, so ``aurora report`` gives the same files for a directory of compact runs
as for the runs themselves; the containers figure draws a compact run's members at
their cells' centres.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from aurora_core.algorithm.result import Result
from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.errors import ConfigError
from aurora_core.grids import Grid, grid_cells
from aurora_core.runs import rundir

COMPACT = "compact.npz"
# Beside compact runs: the order of their report's tasks, which a sweep's spec gave it.
ORDER = "compact-runs.json"
# The files of a run directory that a compact run keeps as they are.
KEPT = (rundir.CONFIG, rundir.METRICS, "cpu.txt")
MEMBERS = "members"
# compact.npz's keys: ``<label>/<task>/<name>``, the label ``raw`` or a re-evaluation's.
SEPARATOR = "/"
RAW = "raw"


def filled_cells(descriptors: np.ndarray, fitness: np.ndarray, grid: Grid) -> dict[str, np.ndarray]:
    """``grid``'s filled cells (flat indices, ascending) and the best fitness in each,
    and the lowest and highest finite fitness of the members (empty when none is
    finite): one grid's arrays in compact.npz, with the grid and the descriptors' shape."""
    descriptors, fitness = np.asarray(descriptors), np.asarray(fitness)
    finite = np.isfinite(fitness)
    placed = finite & np.isfinite(descriptors.reshape(len(fitness), -1)).all(axis=1)
    shape = tuple(grid.shape)
    located = grid_cells(descriptors[placed].reshape(-1, len(shape)), grid.low, grid.high, shape)
    cells, slot = np.unique(np.ravel_multi_index(located.T, shape), return_inverse=True)
    best = np.full(len(cells), -np.inf, dtype=fitness.dtype)
    np.maximum.at(best, slot, fitness[placed])
    bounds = fitness[finite]
    return {
        "cells": cells.astype(np.int64),
        "best": best,
        "lowest": bounds.min(keepdims=True) if bounds.size else bounds,
        "highest": bounds.max(keepdims=True) if bounds.size else bounds,
        "descriptor_shape": np.asarray(descriptors.shape[1:], np.int64),
        "low": np.asarray(grid.low, float),
        "high": np.asarray(grid.high, float),
        "shape": np.asarray(shape, np.int64),
    }


def members_of(cells: Mapping[str, np.ndarray], grid: Grid) -> tuple[np.ndarray, np.ndarray]:
    """The descriptors and fitness of an archive with ``filled_cells``'s cells: one
    member per filled cell at its centre, with its best fitness, and a member at the
    lowest and at the highest fitness where no cell holds them. The lowest joins a
    filled cell, whose best it cannot change; a highest above every cell's best (its
    member's descriptor was not finite) joins with no descriptor, as it came. A ConfigError
    when ``grid`` is not the grid the cells were counted in."""
    if not (
        np.array_equal(cells["low"], grid.low)
        and np.array_equal(cells["high"], grid.high)
        and np.array_equal(cells["shape"], grid.shape)
    ):
        raise ConfigError(
            f"a compact run's cells were counted in the grid {cells['low'].tolist()} to {cells['high'].tolist()} "
            f"of {cells['shape'].tolist()} cells, not in {list(grid.low)} to {list(grid.high)} of {list(grid.shape)}; "
            "compact it again from its run directory"
        )
    low, high, shape = (np.asarray(v, float) for v in (grid.low, grid.high, grid.shape))
    index = np.stack(np.unravel_index(cells["cells"], tuple(grid.shape)), axis=1).reshape(-1, len(grid.shape))
    row = tuple(int(n) for n in cells["descriptor_shape"])
    descriptors = (low + (index + 0.5) * (high - low) / shape).reshape((-1, *row))
    fitness = np.asarray(cells["best"])
    nowhere = np.full((1, *row), np.nan)
    extra_descriptors, extra_fitness = [], []
    lowest, highest = cells["lowest"], cells["highest"]
    if lowest.size and (fitness.size == 0 or lowest[0] < fitness.min()):
        extra_descriptors.append(descriptors[:1] if len(descriptors) else nowhere)
        extra_fitness.append(lowest)
    if highest.size and (fitness.size == 0 or highest[0] > fitness.max()):
        extra_descriptors.append(nowhere)
        extra_fitness.append(highest)
    return (
        np.concatenate([descriptors, *extra_descriptors]),
        np.concatenate([fitness, *extra_fitness]).astype(fitness.dtype),
    )


def archive_of(cells: Mapping[str, Mapping[str, np.ndarray]], grids: Mapping[str, Grid]) -> dict[str, np.ndarray]:
    """The archive arrays (``task_bd/<task>``, ``task_fitness/<task>``) of one label's
    cells, task by task (``members_of``)."""
    arrays = {}
    for task, found in cells.items():
        arrays[task_bd_key(task)], arrays[task_fitness_key(task)] = members_of(found, grids[task])
    return arrays


def write_compact(
    run: Result,
    members: int,
    corrected: Mapping[str, Mapping[str, np.ndarray]],
    summaries: Mapping[str, Mapping],
    out: Path,
) -> None:
    """``run`` (read from its directory, of ``members`` members) compacted into ``out``
    (a new directory): its kept files, its cells in every grid, raw and under each
    re-evaluation of ``corrected`` (label -> its archive of median descriptors and
    fitness), and the re-evaluations' ``summaries`` (label -> summary)."""
    if run.run_dir is None:
        raise ValueError("only a run read from its directory can be compacted")
    arrays: dict[str, np.ndarray] = {MEMBERS: np.asarray(members, np.int64)}
    for label, archive in {RAW: run.arrays, **corrected}.items():
        for task, grid in run.grids.items():
            found = filled_cells(archive[task_bd_key(task)], archive[task_fitness_key(task)], grid)
            arrays.update({SEPARATOR.join((label, task, name)): value for name, value in found.items()})
    staging = out.with_name(f".{out.name}.partial")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    for name in KEPT:
        if (run.run_dir / name).exists():
            shutil.copy2(run.run_dir / name, staging / name)
    np.savez_compressed(staging / COMPACT, allow_pickle=False, **arrays)
    if summaries:
        from aurora_core.runs.reevaluation import FOLDER

        (staging / FOLDER).mkdir()
        for label, summary in summaries.items():
            (staging / FOLDER / f"{label}.json").write_text(json.dumps(summary, indent=1) + "\n")
    staging.replace(out)


def write_order(destination: Path, tasks: list[str]) -> None:
    """The tasks' order of the report the compact runs at ``destination`` come from."""
    (destination / ORDER).write_text(json.dumps({"tasks": tasks}) + "\n")


def read_compact(run_dir: Path) -> tuple[int, dict[str, dict[str, dict[str, np.ndarray]]]]:
    """A compact run's member count and its cells: label (``raw`` or a re-evaluation's)
    -> task -> ``filled_cells``' arrays."""
    cells: dict[str, dict[str, dict[str, np.ndarray]]] = {}
    with np.load(Path(run_dir) / COMPACT) as data:
        members = int(data[MEMBERS])
        for key in data.files:
            if key == MEMBERS:
                continue
            label, task, name = key.rsplit(SEPARATOR, 2)
            cells.setdefault(label, {}).setdefault(task, {})[name] = data[key]
    return members, cells

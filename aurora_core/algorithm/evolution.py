"""The algorithm's loop: the engine's steps on their schedule, and the record of the
container at each record point. No files: `aurora run` (aurora_core.runs.runner) and
``aurora_core.evolve`` both drive this loop.

A record is due after the initial population (iteration 0), at every ``log_every``
iteration, after every encoder update and at the last iteration. The encoder is
trained at the iterations of aurora_core.algorithm.schedule, and a growable container
grows before a chunk could fill it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import jax
import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.algorithm.engine import Engine, RunState
from aurora_core.algorithm.schedule import encoder_update_iterations
from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.protocols import FitnessBounded, SizeControlled, Summarised
from aurora_core.records import Population

COUNTS = ("added", "replaced", "invalid")
# A task's declared summaries are logged as summary/<task>/<name>.
SUMMARY_PREFIX = "summary/"
# The record's measures of wall-clock time: they differ between two runs of one seed.
WALL_CLOCK_KEYS = ("elapsed_s", "evals_per_s", "encoder_update_s")
# Who a failure inside a step is blamed on: every component, or the encoder alone.
ALL_COMPONENTS, ENCODER = "components", "encoder"

# call(what, blamed_on, function, *args): runs one step of the loop. The runner's
# watches the step and names the component a failure comes from.
Call = Callable[..., Any]


def direct_call(what: str, blamed_on: str, function: Callable[..., Any], *args: Any) -> Any:
    """Run ``function(*args)`` to completion."""
    return jax.block_until_ready(function(*args))


def population_arrays(population: Population) -> dict[str, np.ndarray]:
    """The archive.npz arrays of the run-directory contract, occupied slots only."""
    occupied = np.asarray(population.occupied)
    arrays = {
        "genotype": np.asarray(population.genotypes)[occupied],
        "fitness": np.asarray(population.fitness)[occupied],
        "descriptor": np.asarray(population.descriptors)[occupied],
        "observation": np.asarray(population.evaluation.observation)[occupied],
    }
    for name, values in population.evaluation.task_descriptor.items():
        arrays[task_bd_key(name)] = np.asarray(values)[occupied]
    for name, values in population.evaluation.task_fitness.items():
        arrays[task_fitness_key(name)] = np.asarray(values)[occupied]
    return arrays


def make_record(
    engine: Engine,
    state: RunState,
    arrays: dict[str, np.ndarray],
    counts: dict[str, int],
    extra: dict[str, Any],
    wall_s: float,
) -> dict[str, Any]:
    """One record: the iteration and evaluation count, the container's size (and
    threshold, when size-controlled), the counts since the last record, coverage in
    every task's grid, every task's declared summaries, and ``extra``."""
    components = engine.components
    record: dict[str, Any] = {
        "iteration": int(state.iteration),
        "evaluations": int(state.evaluations),
        "archive_size": len(arrays["fitness"]),
    }
    if isinstance(components.container, SizeControlled):
        record["l"] = float(components.container.threshold(state.archive))
    record["max_fitness"] = float(arrays["fitness"].max()) if len(arrays["fitness"]) else None
    record.update(counts)
    for task in components.tasks:
        descriptors, fitness = arrays[task_bd_key(task.name)], arrays[task_fitness_key(task.name)]
        record.update(grid_metrics(task, descriptors, fitness))
        if isinstance(task, Summarised):
            for name, value in task.summaries(descriptors, fitness).items():
                record[f"{SUMMARY_PREFIX}{task.name}/{name}"] = value
    record.update(extra)
    record["elapsed_s"] = round(wall_s, 3)
    record["evals_per_s"] = round(record["evaluations"] / max(wall_s, 1e-9), 2)
    return record


def grid_metrics(task: Any, descriptors: np.ndarray, fitness: np.ndarray) -> dict[str, float | int | None]:
    """The standard QD metrics of a container in ``task``'s grid: coverage (cells, and
    as a fraction of the grid), QD-score (offset by the task's ``fitness_low``, when it
    declares one), and the best and mean fitness of its finite members."""
    grid, name = (task.descriptor_low, task.descriptor_high, task.grid_shape), task.name
    covered = metrics.coverage(descriptors, fitness, *grid)
    finite = np.asarray(fitness, float)[np.isfinite(np.asarray(fitness, float))]
    values: dict[str, float | int | None] = {
        f"coverage/{task.name}": covered,
        f"coverage_fraction/{task.name}": covered / metrics.cell_count(task.grid_shape),
        f"best_fitness/{task.name}": float(finite.max()) if finite.size else None,
        f"mean_fitness/{task.name}": float(finite.mean()) if finite.size else None,
    }
    if isinstance(task, FitnessBounded):
        values[f"qd_score/{name}"] = metrics.qd_score(descriptors, fitness, *grid, float(task.fitness_low))
    return values


@dataclass(frozen=True)
class Chunk:
    """What one chunk of iterations did: the state after it (and after the encoder
    update due then), its summed counts, the encoder update's metrics, and whether a
    record is due."""

    state: RunState
    counts: dict[str, int]
    extra: dict[str, Any]
    record_due: bool


def chunks(
    engine: Engine, state: RunState, iterations: int, log_every: int, call: Call = direct_call
) -> Iterator[Chunk]:
    """The engine's chunks from ``state`` to ``iterations``, the encoder trained on
    schedule, the container grown before it could fill."""
    schedule = set(encoder_update_iterations(iterations)) if engine.uses_encoder else set()
    first_update = min(schedule, default=None)
    while int(state.iteration) < iterations:
        # Chunks end on multiples of the chunk length, so that a run continued from any
        # iteration meets its encoder updates and records where an unbroken run does.
        done = int(state.iteration)
        steps = min(engine.chunk_length - done % engine.chunk_length, iterations - done)
        state = engine.ensure_room(state, steps)
        first, last = int(state.iteration) + 1, int(state.iteration) + steps
        state, step_metrics = call(f"iterations {first}-{last}", ALL_COMPONENTS, engine.run_chunk, state, steps)
        iteration = int(state.iteration)
        extra: dict[str, Any] = {}
        if iteration in schedule:
            update_started = time.monotonic()
            state, extra = call(
                f"encoder training at iteration {iteration}",
                ENCODER,
                engine.update_encoder,
                state,
                iteration == first_update,
            )
            extra = {**extra, "encoder_update_s": round(time.monotonic() - update_started, 3)}
        counts = {name: int(np.asarray(values).sum()) for name, values in step_metrics.items()}
        due = iteration % log_every == 0 or bool(extra) or iteration == iterations
        yield Chunk(state, counts, extra, due)


def evolving(
    engine: Engine, seed: int, iterations: int, log_every: int, call: Call = direct_call, state: RunState | None = None
) -> Iterator[tuple[RunState, dict[str, Any]]]:
    """The run's records as they come, each with the state it was taken from: the
    initial population's (unless continuing from ``state``), then every due one up to
    ``iterations`` in all."""
    started = time.monotonic()

    def record(state: RunState, counts: dict[str, int], extra: dict[str, Any]) -> dict[str, Any]:
        arrays = population_arrays(engine.population(state))
        return make_record(engine, state, arrays, counts, extra, time.monotonic() - started)

    if state is None:
        first, initial = call("the initial population (compiles the rollout)", ALL_COMPONENTS, engine.init, seed)
        yield first, record(first, initial, {})
    else:
        first = state
    pending: dict[str, int] = dict.fromkeys(COUNTS, 0)
    for chunk in chunks(engine, first, iterations, log_every, call):
        for name, value in chunk.counts.items():
            pending[name] += value
        if chunk.record_due:
            yield chunk.state, record(chunk.state, pending, chunk.extra)
            pending = dict.fromkeys(COUNTS, 0)


def evolution(
    engine: Engine,
    seed: int,
    iterations: int,
    log_every: int,
    callback: Callable[[dict[str, Any]], None] | None = None,
    call: Call = direct_call,
    state: RunState | None = None,
) -> tuple[RunState, list[dict[str, Any]]]:
    """A whole run in memory (or its continuation from ``state``): the final state and
    every record, each also handed to ``callback`` as it comes."""
    records: list[dict[str, Any]] = []
    final = state
    for reached, record in evolving(engine, seed, iterations, log_every, call, state):
        final = reached
        records.append(record)
        if callback is not None:
            callback(record)
    assert final is not None
    return final, records

"""The thin runner: calls the engine's pure steps on schedule and hands each record to
the reporters. The run directory, TensorBoard and the progress bar are reporters
(``register_reporter``), and so is anything a third party adds.

A record goes to the reporters after the initial population (iteration 0), at every
``log_every`` iteration, after every encoder update and at the last iteration.

The runner itself writes one file, the checkpoint: at the first record at or after
every ``checkpoint_every`` iterations, after the reporters have written that record
(so a resumed run never misses a line), and at the end, also when stopped. A run
resumed from it continues exactly where it stopped (docs/resume.md).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jax
import numpy as np

from aurora_core import checkpoint, metrics
from aurora_core.assembly import Assembly
from aurora_core.config import RunConfig
from aurora_core.engine import Engine, RunState, chunk_length
from aurora_core.errors import ComponentFailure, blamed
from aurora_core.protocols import Reporter, SizeControlled, Summarised
from aurora_core.records import Population
from aurora_core.schedule import encoder_update_iterations
from aurora_core.watchdog import Watchdog


COUNTS = ("added", "replaced", "invalid")
# A task's declared summaries are logged as summary/<task>/<name>.
SUMMARY_PREFIX = "summary/"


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
        arrays[f"task_bd/{name}"] = np.asarray(values)[occupied]
    for name, values in population.evaluation.task_fitness.items():
        arrays[f"task_fitness/{name}"] = np.asarray(values)[occupied]
    return arrays


@dataclass
class Run:
    """What the reporters see: the run's settings, components and directory, its latest
    state, and every record so far."""

    config: RunConfig
    assembly: Assembly
    engine: Engine
    run_dir: Path
    state: RunState | None = None  # the last consistent state: after a chunk and its encoder update
    records: list[dict[str, Any]] = field(default_factory=list)
    started: float = field(default_factory=time.monotonic)
    pending: dict[str, int] = field(default_factory=lambda: dict.fromkeys(COUNTS, 0))  # since the last record
    resumed_from: int | None = None  # the checkpoint's iteration, for a resumed run
    _arrays: tuple[int, dict[str, np.ndarray]] | None = None

    @property
    def iteration(self) -> int:
        return int(self.state.iteration)

    @property
    def wall_s(self) -> float:
        return time.monotonic() - self.started

    def population(self) -> Population:
        return self.engine.population(self.state)

    def arrays(self) -> dict[str, np.ndarray]:
        """The population's archive.npz arrays at the current iteration (computed once)."""
        if self._arrays is None or self._arrays[0] != self.iteration:
            self._arrays = (self.iteration, population_arrays(self.population()))
        return self._arrays[1]

    def description(self) -> dict[str, Any]:
        """config.json: the resolved configuration and who provided each component."""
        container = self.assembly.container
        return {
            **self.config.to_dict(),
            "target_size_resolved": container.target_size if isinstance(container, SizeControlled) else None,
            "components": dict(self.assembly.provenance),
            "skipped": list(self.assembly.skipped),
            "jax": jax.__version__,
        }


def _record(run: Run, chunk_metrics: dict[str, int], extra: dict[str, Any]) -> dict[str, Any]:
    arrays = run.arrays()
    record: dict[str, Any] = {
        "iteration": run.iteration,
        "evaluations": int(run.state.evaluations),
        "archive_size": len(arrays["fitness"]),
    }
    container = run.assembly.container
    if isinstance(container, SizeControlled):
        record["l"] = float(container.threshold(run.state.archive))
    record["max_fitness"] = float(arrays["fitness"].max()) if len(arrays["fitness"]) else None
    record.update(chunk_metrics)
    for task in run.assembly.tasks:
        descriptors, fitness = arrays[f"task_bd/{task.name}"], arrays[f"task_fitness/{task.name}"]
        record[f"coverage/{task.name}"] = metrics.coverage(
            descriptors, fitness, task.descriptor_low, task.descriptor_high, task.grid_shape,
        )
        if isinstance(task, Summarised):
            for name, value in task.summaries(descriptors, fitness).items():
                record[f"{SUMMARY_PREFIX}{task.name}/{name}"] = value
    record.update(extra)
    record["elapsed_s"] = round(run.wall_s, 3)
    record["evals_per_s"] = round(record["evaluations"] / max(run.wall_s, 1e-9), 2)
    return record


def run(
    config: RunConfig,
    assembly: Assembly,
    run_dir: Path,
    reporters: Sequence[Reporter],
    watchdog: Watchdog | None = None,
    resume: dict[str, Any] | None = None,
    stop_requested: Callable[[], bool] = lambda: False,
) -> Run:
    """Run to ``config.iterations``, reporting as it goes, from the start or from a
    loaded checkpoint (``resume``). ``stop_requested`` is asked after every chunk; True
    stops the run there as an interrupt. Reporters always get ``finish``, with
    ``interrupted`` True when the run was stopped or failed."""
    engine = Engine(assembly, config.batch_size, chunk_length(config.log_every))
    current = Run(config, assembly, engine, run_dir)
    own_watchdog = watchdog is None
    watchdog = watchdog or Watchdog()
    schedule = set(encoder_update_iterations(config.iterations)) if engine.uses_encoder else set()
    checkpointed_at = None

    def wait(what, owner, function, *args):
        """``function(*args)``, watched; a failure is blamed on ``owner``."""
        with watchdog.waiting(what), blamed(f"the run failed during {what}, in {owner}", ComponentFailure):
            return jax.block_until_ready(function(*args))

    def blame(reporter, what, method, *args):
        prefix = f"reporter {type(reporter).__name__} ({type(reporter).__module__}) failed in {what}"
        with blamed(prefix, ComponentFailure):
            method(*args)

    def save_checkpoint():
        nonlocal checkpointed_at
        checkpoint.save(run_dir, current.state, current.pending, config.to_dict())
        checkpointed_at = current.iteration

    def report(extra):
        record = _record(current, current.pending, extra)
        current.pending = dict.fromkeys(COUNTS, 0)
        current.records.append(record)
        for reporter in reporters:
            blame(reporter, "report", reporter.report, record, current)
        if current.iteration - checkpointed_at >= config.checkpoint_every:
            save_checkpoint()

    every_component = f"one of the components ({', '.join(assembly.owners.values())})"
    interrupted = True
    try:
        if resume is None:
            current.state, init_metrics = wait(
                "the initial population (compiles the rollout)", every_component, engine.init, config.seed,
            )
            current.pending.update(init_metrics)
            checkpointed_at = 0
            for reporter in reporters:
                blame(reporter, "start", reporter.start, current)
            report({})
        else:
            template = engine.state_template()
            current.state = checkpoint.restore_state(template, resume["state"], checkpoint.checkpoint_path(run_dir))
            current.pending = {name: int(resume["pending"].get(name, 0)) for name in COUNTS}
            current.resumed_from = checkpointed_at = current.iteration
            for reporter in reporters:
                blame(reporter, "start", reporter.start, current)
        while current.iteration < config.iterations:
            steps = min(engine.chunk_length, config.iterations - current.iteration)
            state = engine.ensure_room(current.state, steps)
            first, last = current.iteration + 1, current.iteration + steps
            state, chunk = wait(f"iterations {first}-{last}", every_component, engine.run_chunk, state, steps)
            extra = {}
            iteration = int(state.iteration)
            if iteration in schedule:
                state, extra = wait(
                    f"encoder training at iteration {iteration}", assembly.owners["encoder"],
                    engine.update_encoder, state, iteration == min(schedule),
                )
            current.state = state
            for name, values in chunk.items():
                current.pending[name] += int(np.asarray(values).sum())
            if iteration % config.log_every == 0 or extra or iteration == config.iterations:
                report(extra)
            if stop_requested() and current.iteration < config.iterations:
                raise KeyboardInterrupt
        interrupted = False
    finally:
        if current.state is not None:
            if checkpointed_at != current.iteration or not checkpoint.checkpoint_path(run_dir).exists():
                save_checkpoint()
            for reporter in reporters:
                reporter.finish(current, interrupted)
        if own_watchdog:
            watchdog.close()
    return current

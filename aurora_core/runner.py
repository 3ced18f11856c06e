"""The thin runner: calls the engine's pure steps on schedule and hands each record to
the reporters. It writes nothing itself; the run directory, TensorBoard and the
progress bar are reporters (``register_reporter``), and so is anything a third party
adds.

A record goes to the reporters after the initial population (iteration 0), at every
``log_every`` iteration, after every encoder update and at the last iteration.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jax
import numpy as np

from aurora_core import metrics
from aurora_core.assembly import Assembly
from aurora_core.config import RunConfig
from aurora_core.engine import Engine, RunState, chunk_length
from aurora_core.protocols import Reporter, SizeControlled
from aurora_core.records import Population
from aurora_core.schedule import encoder_update_iterations
from aurora_core.watchdog import Watchdog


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
    state: RunState | None = None
    records: list[dict[str, Any]] = field(default_factory=list)
    started: float = field(default_factory=time.monotonic)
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
        record[f"coverage/{task.name}"] = metrics.coverage(
            arrays[f"task_bd/{task.name}"], arrays[f"task_fitness/{task.name}"],
            task.descriptor_low, task.descriptor_high, task.grid_shape,
        )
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
) -> Run:
    """Run to ``config.iterations``, reporting as it goes. Reporters always get
    ``finish``, with ``interrupted`` True when the run was stopped or failed."""
    engine = Engine(assembly, config.batch_size, chunk_length(config.log_every))
    current = Run(config, assembly, engine, run_dir)
    own_watchdog = watchdog is None
    watchdog = watchdog or Watchdog()
    schedule = set(encoder_update_iterations(config.iterations)) if engine.uses_encoder else set()

    def wait(what, function, *args):
        with watchdog.waiting(what):
            return jax.block_until_ready(function(*args))

    def report(chunk_metrics, extra=None):
        record = _record(current, chunk_metrics, extra or {})
        current.records.append(record)
        for reporter in reporters:
            reporter.report(record, current)

    interrupted = True
    try:
        current.state, init_metrics = wait("the initial population (compiles the rollout)", engine.init, config.seed)
        for reporter in reporters:
            reporter.start(current)
        report(init_metrics)
        pending = {"added": 0, "replaced": 0, "invalid": 0}
        while current.iteration < config.iterations:
            steps = min(engine.chunk_length, config.iterations - current.iteration)
            state = engine.ensure_room(current.state, steps)
            first, last = current.iteration + 1, current.iteration + steps
            current.state, chunk = wait(f"iterations {first}-{last}", engine.run_chunk, state, steps)
            for name, values in chunk.items():
                pending[name] += int(np.asarray(values).sum())
            extra = {}
            if current.iteration in schedule:
                current.state, extra = wait(
                    f"encoder training at iteration {current.iteration}", engine.update_encoder,
                    current.state, current.iteration == min(schedule),
                )
            if current.iteration % config.log_every == 0 or extra or current.iteration == config.iterations:
                report(pending, extra)
                pending = {name: 0 for name in pending}
        interrupted = False
    finally:
        if current.state is not None:
            for reporter in reporters:
                reporter.finish(current, interrupted)
        if own_watchdog:
            watchdog.close()
    return current

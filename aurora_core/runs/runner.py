"""The thin runner: drives the algorithm's loop (aurora_core.algorithm.evolution, the
same loop as ``aurora_core.evolve``) and hands each record to the reporters. The run
directory, TensorBoard and the progress bar are reporters (``register_reporter``), and
so is anything a third party adds.

A record goes to the reporters after the initial population (iteration 0), at every
``log_every`` iteration, after every encoder update and at the last iteration.

The runner itself writes one file, the checkpoint: at the first record at or after
every ``checkpoint_every`` iterations, after the reporters have written that record
(so a resumed run never misses a line), and at the end, also when stopped. A run
resumed from it continues exactly where it stopped (docs/resume.md).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jax
import numpy as np

from aurora_core.algorithm.components import Components
from aurora_core.algorithm.engine import Engine, RunState, chunk_length
from aurora_core.algorithm.evolution import (
    ALL_COMPONENTS,
    COUNTS,
    ENCODER,
    chunks,
    make_record,
    population_arrays,
)
from aurora_core.assembly.building import Assembly
from aurora_core.assembly.config import RunConfig
from aurora_core.errors import ComponentFailure, blamed
from aurora_core.protocols import Reporter, SizeControlled
from aurora_core.records import Population
from aurora_core.runs import checkpoint
from aurora_core.runs.watchdog import Watchdog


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
    def current_state(self) -> RunState:
        if self.state is None:
            raise RuntimeError("the run has no state before its initial population")
        return self.state

    @property
    def iteration(self) -> int:
        return int(self.current_state.iteration)

    @property
    def components(self) -> Components:
        return self.assembly.components

    @property
    def wall_s(self) -> float:
        return time.monotonic() - self.started

    def population(self) -> Population:
        return self.engine.population(self.current_state)

    def arrays(self) -> dict[str, np.ndarray]:
        """The population's archive.npz arrays at the current iteration (computed once)."""
        if self._arrays is None or self._arrays[0] != self.iteration:
            self._arrays = (self.iteration, population_arrays(self.population()))
        return self._arrays[1]

    def description(self) -> dict[str, Any]:
        """config.json: the resolved configuration and who provided each component."""
        container = self.components.container
        return {
            **self.config.to_dict(),
            "target_size_resolved": container.target_size if isinstance(container, SizeControlled) else None,
            "components": dict(self.assembly.provenance),
            "task_fits": {name: dict(fit) for name, fit in self.assembly.task_fits.items()},
            "skipped": list(self.assembly.skipped),
            "jax": jax.__version__,
        }


def engine_for(config: RunConfig, assembly: Assembly) -> Engine:
    """The Engine that runs ``config`` with ``assembly``'s components."""
    return Engine(assembly.components, config.batch_size, chunk_length(config.log_every), sampling=assembly.sampling)


def run(
    config: RunConfig,
    assembly: Assembly,
    run_dir: Path,
    reporters: Sequence[Reporter],
    watchdog: Watchdog | None = None,
    resume: checkpoint.Checkpoint | None = None,
    stop_requested: Callable[[], bool] = lambda: False,
    reporter_owners: Sequence[str] | None = None,
) -> Run:
    """Run to ``config.iterations``, reporting as it goes, from the start or from a
    loaded checkpoint (``resume``). ``stop_requested`` is asked after every chunk; True
    stops the run there as an interrupt. Reporters always get ``finish``, with
    ``interrupted`` True when the run was stopped or failed. A reporter that raises is
    named by ``reporter_owners`` (aurora_core.assembly.building.reporter_owners), else by its class."""
    own_watchdog = watchdog is None
    driver = Driver(
        Run(config, assembly, engine_for(config, assembly), run_dir), reporters, watchdog or Watchdog(), reporter_owners
    )
    try:
        driver.drive(resume, stop_requested)
    finally:
        if own_watchdog:
            driver.watchdog.close()
    return driver.run


class Driver:
    """Drives one Run through evolution's chunks: each due record to every reporter,
    the checkpoint on its schedule and at the end, every failure blamed on its owner."""

    def __init__(
        self, current: Run, reporters: Sequence[Reporter], watchdog: Watchdog, reporter_owners: Sequence[str] | None
    ) -> None:
        self.run, self.watchdog = current, watchdog
        owners = (
            list(reporter_owners)
            if reporter_owners is not None
            else [f"reporter {type(r).__name__} ({type(r).__module__})" for r in reporters]
        )
        self.reporters = list(zip(owners, reporters, strict=True))
        self.every_component = f"one of the components ({', '.join(current.assembly.owners.values())})"
        self.checkpointed_at = 0
        # A checkpoint may only hold an iteration whose records every reporter has
        # written: a resumed run writes the records after it, never the ones before.
        self.unreported = False

    def wait(self, what: str, blamed_on: str, function: Callable, *args: Any) -> Any:
        """``function(*args)``, watched; a failure is blamed on the component(s) named."""
        assembly = self.run.assembly
        owner = assembly.owners.get("encoder", "the encoder") if blamed_on == ENCODER else self.every_component
        with self.watchdog.waiting(what), blamed(f"the run failed during {what}, in {owner}", ComponentFailure):
            return jax.block_until_ready(function(*args))

    def each_reporter(self, what: str, method: str, *args: Any) -> None:
        for owner, reporter in self.reporters:
            with blamed(f"{owner} failed in {what}", ComponentFailure):
                getattr(reporter, method)(*args)

    def save_checkpoint(self) -> None:
        current = self.run
        with blamed("the run failed writing its checkpoint", ComponentFailure):
            checkpoint.save(current.run_dir, current.current_state, current.pending, current.config.to_dict())
        self.checkpointed_at = current.iteration

    def report(self, extra: dict[str, Any]) -> None:
        current = self.run
        record = make_record(
            current.engine, current.current_state, current.arrays(), current.pending, extra, current.wall_s
        )
        current.pending = dict.fromkeys(COUNTS, 0)
        current.records.append(record)
        self.unreported = True
        self.each_reporter("report", "report", record, current)
        self.unreported = False
        if current.iteration - self.checkpointed_at >= current.config.checkpoint_every:
            self.save_checkpoint()

    def start(self, resume: checkpoint.Checkpoint | None) -> None:
        current = self.run
        if resume is None:
            current.state, initial = self.wait(
                "the initial population (compiles the rollout)",
                ALL_COMPONENTS,
                current.engine.init,
                current.config.seed,
            )
            current.pending.update(initial)
            self.each_reporter("start", "start", current)
            self.report({})
            return
        template = current.engine.state_template()
        current.state = resume.restore(template)
        current.pending = {name: resume.pending.get(name, 0) for name in COUNTS}
        current.resumed_from = self.checkpointed_at = current.iteration
        self.each_reporter("start", "start", current)

    def drive(self, resume: checkpoint.Checkpoint | None, stop_requested: Callable[[], bool]) -> None:
        current, config = self.run, self.run.config
        interrupted = True
        try:
            self.start(resume)
            for chunk in chunks(current.engine, current.current_state, config.iterations, config.log_every, self.wait):
                current.state = chunk.state
                for name, value in chunk.counts.items():
                    current.pending[name] += value
                if chunk.record_due:
                    self.report(chunk.extra)
                if stop_requested() and current.iteration < config.iterations:
                    raise KeyboardInterrupt
            interrupted = False
        finally:
            self.close(interrupted, failing=sys.exc_info()[1] is not None)

    def close(self, interrupted: bool, failing: bool) -> None:
        """The last checkpoint and every reporter's ``finish``. While a failure is on its
        way out, a second one on the way (the same full disk) must not hide it."""

        def closing(function, *args):
            try:
                function(*args)
            except Exception:
                if not failing:
                    raise

        current = self.run
        if current.state is None:
            return
        if not self.unreported and (
            self.checkpointed_at != current.iteration or not checkpoint.checkpoint_path(current.run_dir).exists()
        ):
            closing(self.save_checkpoint)
        for owner, reporter in self.reporters:

            def finish(owner=owner, reporter=reporter):
                with blamed(f"{owner} failed in finish", ComponentFailure):
                    reporter.finish(current, interrupted)

            closing(finish)

"""``aurora sweep`` on a terminal: check every run first, then run them with one
progress bar for the whole sweep."""

from __future__ import annotations

import queue
import signal
import sys
import threading
from collections.abc import Sequence
from pathlib import Path

from aurora_core.errors import AuroraError, ConfigError
from aurora_core.host.registry import Registry
from aurora_studies import sweep

# Each run of a sweep is this command in its own process, with the run's arguments.
RUN_COMMAND = (sys.executable, "-m", "aurora_cli.app", "run")
# The options a sweep sets for each run itself.
OWNED_OPTIONS = ("--task", "--descriptor", "--container", "--seed", "--out", "--resume")


def check_run_options(run_options: Sequence[str]) -> None:
    """A ConfigError for a run option that the sweep sets for each run itself."""
    for option in run_options:
        if option.split("=", 1)[0] in OWNED_OPTIONS:
            raise ConfigError(
                f"{option} cannot be given to a sweep: it sets {', '.join(OWNED_OPTIONS[:5])} "
                "of each run itself (use --tasks, --variants, --containers, --seeds and --out)"
            )


def fresh_arguments(run: sweep.SweepRun, run_options: Sequence[str]) -> list[str]:
    """The ``aurora run`` arguments that start ``run`` afresh, without ``--out``."""
    return [
        "--task",
        run.task,
        "--descriptor",
        run.descriptor,
        "--container",
        run.container,
        "--seed",
        str(run.seed),
        *run_options,
    ]


def run_command(launch: sweep.Launch, run_options: Sequence[str]) -> list[str]:
    """The one command line of a sweep's launch: ``aurora run`` resuming its run
    directory to its iterations, or starting it afresh there."""
    if launch.resume:
        return [*RUN_COMMAND, "--resume", str(launch.run_dir), "--iterations", str(launch.iterations)]
    return [*RUN_COMMAND, *fresh_arguments(launch.run, run_options), "--out", str(launch.run_dir)]


def sweep_from_terminal(
    spec: sweep.SweepSpec,
    out: Path,
    registry: Registry,
    executor_name: str,
    jobs: int,
    address: str | None,
    cpus_per_run: float,
) -> None:
    """Resolve every run, then run those left with one progress bar; exits 130 when
    stopped with runs unfinished, 1 when any failed or was lost."""
    from rich.console import Console

    from aurora_core.runs import rundir

    rundir.check_writable_destination(out)
    iterations = resolved_iterations(spec, out, registry)
    executor = _executor(executor_name, jobs, address, cpus_per_run, spec.run_options)
    sweep.open_sweep(out, spec)
    console = Console(stderr=True, soft_wrap=True)
    try:
        with sweep.locked(out):
            launches, finished = sweep.plan(out, spec, iterations.__getitem__)
            console.print(
                f"sweep {out}: {len(spec.runs)} runs, {len(finished)} finished already, "
                f"{len(launches)} to run ({executor_name})",
                highlight=False,
            )
            if not launches:
                return
            outcomes = SweepProgress(launches, console)
            outcomes.follow(executor, out)
    finally:
        executor.close()
    exit_status(outcomes, spec, out, console)


def resolved_iterations(spec: sweep.SweepSpec, out: Path, registry: Registry) -> dict[sweep.SweepRun, int]:
    """Each run's iterations, from its configuration resolved before anything starts: a
    bad option is one error naming the run, not a failure per run."""
    from aurora_cli.app import resolve_run_arguments

    iterations = {}
    for run in spec.runs:
        try:
            config, _ = resolve_run_arguments(
                registry, [*fresh_arguments(run, spec.run_options), "--out", str(sweep.run_directory(out, run))]
            )
        except AuroraError as error:
            hint = (
                ""
                if run.variant in sweep.VARIANT_DESCRIPTORS
                else (
                    f" (variant {run.variant!r} is read as a descriptor's name; the paper's variants are "
                    f"{', '.join(sweep.VARIANT_DESCRIPTORS)})"
                )
            )
            raise AuroraError(f"run {run.name}: {error}{hint}") from None
        iterations[run] = config.iterations
    return iterations


class SweepProgress:
    """The launches of a sweep as they end (done, failed, lost), and one progress bar of
    the iterations they reach; ``follow`` runs them and returns when all have ended or
    a second stop request came."""

    def __init__(self, launches: list[sweep.Launch], console) -> None:
        self.launches, self.console = launches, console
        self.done: list = []
        self.failed: list = []
        self.lost: list = []
        self.ended: set = set()
        self.started_at = {launch: sweep.latest_iteration(launch.run_dir) for launch in launches}
        self.reached = dict(self.started_at)

    @property
    def unfinished(self) -> int:
        return len(self.launches) - len(self.done) - len(self.failed) - len(self.lost)

    def follow(self, executor, out: Path) -> None:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        results: queue.Queue = queue.Queue()

        def drain():
            try:
                for launch, code in executor.execute(self.launches):
                    results.put((launch, code))
            finally:
                results.put(None)

        progress = Progress(
            TextColumn("[bold]sweep[/bold] {task.fields[runs]}"),
            BarColumn(),
            TextColumn("{task.percentage:>3.0f}% of iterations"),
            TimeElapsedColumn(),
            TextColumn("eta"),
            TimeRemainingColumn(),
            console=self.console,
        )
        total = sum(launch.iterations - self.started_at[launch] for launch in self.launches)
        # Ray's driver installs handlers of its own; the sweep's stop must win.
        previous = {
            number: signal.signal(number, signal.default_int_handler) for number in (signal.SIGINT, signal.SIGTERM)
        }
        try:
            with progress:
                bar = progress.add_task("sweep", total=total, runs=self._runs_line())
                threading.Thread(target=drain, daemon=True).start()
                while not self._step(results, progress, bar, out):
                    pass
        finally:
            for number, handler in previous.items():
                signal.signal(number, handler)

    def _step(self, results: queue.Queue, progress, bar, out: Path) -> bool:
        """Wait up to a second for a launch to end and redraw the bar; True when all have."""
        try:
            try:
                item = results.get(timeout=1.0)
            except queue.Empty:
                item = ()
            if item is None:
                return True
            # An ended run's metrics no longer change: read them once more, then never.
            for launch in self.launches:
                if launch not in self.ended:
                    self.reached[launch] = min(sweep.latest_iteration(launch.run_dir), launch.iterations)
            if item:
                launch, outcome = item
                self._ended(launch, outcome, progress.console)
            progress.update(
                bar,
                completed=sum(self.reached[launch] - self.started_at[launch] for launch in self.launches),
                runs=self._runs_line(),
            )
        except KeyboardInterrupt:
            if sweep.request_stop(out) == 1:
                self.console.print("stopping: each running run writes its checkpoint (again to stop at once)")
            else:
                self.console.print("stopping every run at once")
        return False

    def _ended(self, launch, outcome, console) -> None:
        self.ended.add(launch)
        if isinstance(outcome, sweep.Lost):
            self.lost.append(launch)
            where = f" on node {outcome.node}" if outcome.node else ""
            console.print(
                f"[yellow]lost:[/yellow] run {launch.run.name}{where} ({outcome.reason}); the other runs "
                "go on, and the same command continues it from its last checkpoint",
                soft_wrap=True,
                highlight=False,
            )
        elif outcome == 0:
            self.done.append(launch)
        elif outcome is not None:
            self.failed.append(launch)
            console.print(
                f"[red]failed:[/red] run {launch.run.name} exited with {outcome}: "
                f"{_last_error(launch.log)} (its output: {launch.log}); it is not retried",
                soft_wrap=True,
                highlight=False,
            )

    def _runs_line(self) -> str:
        return (
            f"{len(self.done)}/{len(self.launches)} runs"
            + (f", {len(self.failed)} failed" if self.failed else "")
            + (f", {len(self.lost)} lost" if self.lost else "")
        )


def exit_status(outcomes: SweepProgress, spec: sweep.SweepSpec, out: Path, console) -> None:
    """Say how the sweep ended; SystemExit 130 when stopped with runs unfinished, 1 when
    a run failed or was lost, nothing when every run is done."""
    for launch in outcomes.failed:
        console.print(
            f"[red]failed:[/red] run {launch.run.name}; its output is in {launch.log}", soft_wrap=True, highlight=False
        )
    if outcomes.unfinished:
        console.print(
            f"stopped with {outcomes.unfinished} runs unfinished; run the same command again to continue",
            highlight=False,
        )
        raise SystemExit(130)
    if outcomes.lost:
        names = ", ".join(launch.run.name for launch in outcomes.lost)
        console.print(
            f"{len(outcomes.lost)} run(s) lost with their worker ({names}); run the same command again "
            "to continue them from their last checkpoints",
            soft_wrap=True,
            highlight=False,
        )
    if outcomes.failed or outcomes.lost:
        raise SystemExit(1)
    console.print(
        f"done: {len(spec.runs)} runs in {out / sweep.RUNS}; `aurora report {out}` draws the figures",
        highlight=False,
        soft_wrap=True,
    )


def _last_error(log: Path) -> str:
    """The run's own one-line error (``error: ...``) from its log, or what the log ends with."""
    try:
        lines = [line.strip() for line in log.read_text(errors="replace").splitlines() if line.strip()]
    except OSError:
        return "its log cannot be read"
    errors = [line for line in lines if line.startswith("error:")]
    return (errors or lines or ["its log is empty"])[-1]


def _executor(name: str, jobs: int, address: str | None, cpus_per_run: float, run_options: Sequence[str]):
    def command_of(launch: sweep.Launch) -> list[str]:
        return run_command(launch, run_options)

    if name == "ray":
        return sweep.RayExecutor(command_of, address, cpus_per_run)
    return sweep.LocalExecutor(command_of, jobs)

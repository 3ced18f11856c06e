"""``aurora sweep`` on a terminal: check every run first, then run them with one
progress bar for the whole sweep."""

from __future__ import annotations

import queue
import signal
import sys
import threading
from pathlib import Path

from aurora_core.errors import AuroraError
from aurora_core.host.registry import Registry
from aurora_studies import sweep

# Each run of a sweep is this command in its own process, with the run's arguments.
RUN_COMMAND = (sys.executable, "-m", "aurora_cli.app", "run")


def sweep_from_terminal(spec: sweep.SweepSpec, out: Path, registry: Registry, executor_name: str,
                        jobs: int, address: str | None, cpus_per_run: float) -> None:
    """Every run's configuration is resolved before anything starts, so a bad option is
    one error naming the run, not a failure per run."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    from aurora_cli.app import resolve_run_arguments
    from aurora_core.runs import rundir

    rundir.check_writable_destination(out)
    iterations = {}
    for run in spec.runs:
        try:
            config, _ = resolve_run_arguments(registry, [*run.arguments(spec.run_options), "--out",
                                                         str(sweep.run_directory(out, run))])
        except AuroraError as error:
            hint = "" if run.variant in sweep.VARIANT_DESCRIPTORS else (
                f" (variant {run.variant!r} is read as a descriptor's name; the paper's variants are "
                f"{', '.join(sweep.VARIANT_DESCRIPTORS)})")
            raise AuroraError(f"run {run.name}: {error}{hint}") from None
        iterations[run] = config.iterations
    executor = _executor(executor_name, jobs, address, cpus_per_run)
    sweep.open_sweep(out, spec)
    with sweep.locked(out):
        launches, finished = sweep.plan(out, spec, iterations.__getitem__)
        console = Console(stderr=True, soft_wrap=True)
        console.print(f"sweep {out}: {len(spec.runs)} runs, {len(finished)} finished already, "
                      f"{len(launches)} to run ({executor_name})", highlight=False)
        if not launches:
            return
        results: queue.Queue = queue.Queue()

        def drain():
            try:
                for launch, code in executor.execute(launches):
                    results.put((launch, code))
            finally:
                results.put(None)

        started_at = {launch: sweep.latest_iteration(launch.run_dir) for launch in launches}
        total = sum(launch.iterations - started_at[launch] for launch in launches)
        progress = Progress(
            TextColumn("[bold]sweep[/bold] {task.fields[runs]}"), BarColumn(),
            TextColumn("{task.percentage:>3.0f}% of iterations"), TimeElapsedColumn(),
            TextColumn("eta"), TimeRemainingColumn(), console=console,
        )
        done, failed, lost, ended, reached = [], [], [], set(), dict(started_at)
        # Ray's driver installs handlers of its own; the sweep's stop must win.
        previous = {number: signal.signal(number, signal.default_int_handler)
                    for number in (signal.SIGINT, signal.SIGTERM)}
        worker = threading.Thread(target=drain, daemon=True)
        with progress:
            bar = progress.add_task("sweep", total=total, runs=f"0/{len(launches)} runs")
            worker.start()
            while True:
                try:
                    try:
                        item = results.get(timeout=1.0)
                    except queue.Empty:
                        item = ()
                    if item is None:
                        break
                    # An ended run's metrics no longer change: read them once more, then never.
                    for launch in launches:
                        if launch not in ended:
                            reached[launch] = min(sweep.latest_iteration(launch.run_dir), launch.iterations)
                    if item:
                        launch, outcome = item
                        ended.add(launch)
                        if isinstance(outcome, sweep.Lost):
                            lost.append(launch)
                            where = f" on node {outcome.node}" if outcome.node else ""
                            progress.console.print(
                                f"[yellow]lost:[/yellow] run {launch.run.name}{where} ({outcome.reason}); "
                                "the other runs go on, and the same command continues it from its "
                                "last checkpoint", soft_wrap=True, highlight=False)
                        elif outcome == 0:
                            done.append(launch)
                        elif outcome is not None:
                            failed.append(launch)
                            progress.console.print(
                                f"[red]failed:[/red] run {launch.run.name} exited with {outcome}: "
                                f"{_last_error(launch.log)} (its output: {launch.log}); it is not retried",
                                soft_wrap=True, highlight=False)
                    progress.update(
                        bar, completed=sum(reached[launch] - started_at[launch] for launch in launches),
                        runs=f"{len(done)}/{len(launches)} runs" + (f", {len(failed)} failed" if failed else "")
                        + (f", {len(lost)} lost" if lost else ""),
                    )
                except KeyboardInterrupt:
                    if sweep.request_stop(out) == 1:
                        console.print("stopping: each running run writes its checkpoint (again to stop at once)")
                    else:
                        console.print("stopping every run at once")
        for number, handler in previous.items():
            signal.signal(number, handler)
        executor.close()
    for launch in failed:
        console.print(f"[red]failed:[/red] run {launch.run.name}; its output is in {launch.log}",
                      soft_wrap=True, highlight=False)
    unfinished = len(launches) - len(done) - len(failed) - len(lost)
    if unfinished:
        console.print(f"stopped with {unfinished} runs unfinished; run the same command again to continue",
                      highlight=False)
        raise SystemExit(130)
    if lost:
        console.print(f"{len(lost)} run(s) lost with their worker ({', '.join(launch.run.name for launch in lost)}); "
                      "run the same command again to continue them from their last checkpoints",
                      soft_wrap=True, highlight=False)
    if failed or lost:
        raise SystemExit(1)
    console.print(f"done: {len(spec.runs)} runs in {out / sweep.RUNS}; `aurora report {out}` draws the "
                  "figures", highlight=False, soft_wrap=True)


def _last_error(log: Path) -> str:
    """The run's own one-line error (``error: ...``) from its log, or what the log ends with."""
    try:
        lines = [line.strip() for line in log.read_text(errors="replace").splitlines() if line.strip()]
    except OSError:
        return "its log cannot be read"
    errors = [line for line in lines if line.startswith("error:")]
    return (errors or lines or ["its log is empty"])[-1]


def _executor(name: str, jobs: int, address: str | None, cpus_per_run: float):
    if name == "ray":
        return sweep.RayExecutor(RUN_COMMAND, address, cpus_per_run)
    return sweep.LocalExecutor(RUN_COMMAND, jobs)

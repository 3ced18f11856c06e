"""``aurora run`` on a terminal: assemble, run with the reporters, stop cleanly."""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path

from aurora_core.assembly.building import assemble, build_reporters, reporter_owners
from aurora_core.assembly.config import RunConfig
from aurora_core.errors import ComponentFailure
from aurora_core.host.registry import Registry
from aurora_core.runs import compilation_cache, rundir
from aurora_core.runs.checkpoint import Checkpoint
from aurora_core.runs.runner import run
from aurora_core.runs.watchdog import PARENT_PID_VARIABLE


class StopOnSignal:
    """The first SIGTERM or Ctrl-C asks the run to stop at the end of its current chunk
    of iterations, where the state is consistent and a checkpoint is written. A signal
    raised as an exception could land inside a JAX callback and be swallowed there.
    A second one stops at once: the iterations in flight are dropped (``at_once``)."""

    def __init__(self, console):
        self.console, self.requested, self.at_once = console, False, False
        for number in (signal.SIGTERM, signal.SIGINT):
            signal.signal(number, self._handle)
        # A run a sweep started also stops so when that process dies (aurora_studies.sweep).
        parent = os.environ.get(PARENT_PID_VARIABLE, "")
        self.parent = int(parent) if parent.isdigit() else None

    def _handle(self, signum, frame):
        if self.requested:
            self.at_once = True
            raise KeyboardInterrupt
        self.requested = True
        self.console.print("stopping after the current iterations (again to stop at once)")

    def __call__(self) -> bool:
        if not self.requested and self.parent is not None and os.getppid() != self.parent:
            self.requested = True
            self.console.print(
                f"stopping after the current iterations: the sweep process {self.parent} that started this run is gone",
                soft_wrap=True,
                highlight=False,
            )
        return self.requested


def run_from_terminal(config: RunConfig, registry: Registry, checkpoint: Checkpoint | None = None) -> None:
    """Validate and assemble first (no compilation yet), then run, from the start or
    from ``checkpoint``; the progress bar and the summary are the ``progress``
    reporter's. A component failing mid-run is one line (exit 1), with its traceback
    in the run directory's error.log."""
    from rich.console import Console

    names = config.components
    out = Path(config.out) if config.out else rundir.default_run_dir(names.task, names.descriptor)
    rundir.check_writable_destination(
        out, "--resume" if checkpoint is not None else "--out", create_parents=not config.out
    )
    if checkpoint is None:
        rundir.refuse_taken_run_directory(out)
    # Assembly traces the evaluation (seconds on brax): a stop there has nothing to save.
    with leaving_on_signal("interrupted before the run started: nothing is written"):
        assembly = assemble(config, registry)
    reporters = build_reporters(config, registry)
    owners = reporter_owners(config, registry)
    console = Console(stderr=True)
    for reason in assembly.skipped:
        console.print(f"[yellow]warning:[/yellow] not evaluated: {reason}", soft_wrap=True, highlight=False)
    compilation_cache.enable_configured()
    if checkpoint is None:
        run_dir = rundir.prepare_run_directory(out)
    else:
        run_dir = out
        done = checkpoint.iteration
        if done >= config.iterations:
            console.print(f"{run_dir} is complete at {done} iterations; extend it with --iterations N")
            return
        console.print(f"resuming {run_dir} at iteration {done} of {config.iterations}", highlight=False)
    stop = StopOnSignal(console)
    try:
        with rundir.in_use(run_dir):
            run(config, assembly, run_dir, reporters, resume=checkpoint, stop_requested=stop, reporter_owners=owners)
    except KeyboardInterrupt:
        console.print(
            f"interrupted: the archive so far is saved in {run_dir}; continue with `aurora run --resume {run_dir}`",
            highlight=False,
            soft_wrap=True,
        )
        if stop.at_once:
            leave_at_once(130)
        raise SystemExit(130) from None
    except ComponentFailure as failure:
        log = run_dir / "error.log"
        try:
            log.write_text("".join(traceback.format_exception(failure.__cause__ or failure)))
            where = f"traceback in {log}"
        except OSError as error:
            where = f"no traceback: {log} could not be written either ({error.strerror})"
        then = (
            f"; once its cause is gone, continue with `aurora run --resume {run_dir}`"
            if failure.resumable
            else "; a resume would meet it again until that code is fixed"
        )
        console.print(f"[red]error:[/red] {failure} ({where}{then})", soft_wrap=True, highlight=False)
        raise SystemExit(1) from None


def leave_at_once(code: int) -> None:
    """End the process now with ``code``, once what the command saves is saved. Work it
    stopped waiting for (a run's chunk after a second signal) still runs in XLA's
    threads: an interpreter that exits normally waits for it, and on the mujoco
    simulators its next physics call met a pool already closed at exit (a traceback) or
    a half-finalized interpreter (a hang)."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


@contextlib.contextmanager
def leaving_on_signal(said: str) -> Iterator[None]:
    """Inside, Ctrl-C or SIGTERM ends the process at once, saying ``said`` (exit 130).
    For a command that writes its output whole at its end, so that a stop loses only
    the work in flight: a KeyboardInterrupt would land inside a simulator's JAX
    callback, and come out as its traceback."""

    def leave(signum, frame):
        print(said, file=sys.stderr)
        leave_at_once(130)

    saved = {number: signal.signal(number, leave) for number in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for number, handler in saved.items():
            signal.signal(number, handler)

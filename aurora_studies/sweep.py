"""Sweeps: every (task, variant, container, seed) of a study, each an ``aurora run`` of its own.

The layout of a sweep directory (docs/experiments.md):

    sweep.json              what the sweep is: tasks, variants, containers, seeds, the run
                            options; a rerun may add to the first four, never change them
    runs/<task>-<variant>[@<container>]-<seed>/   one run directory each (docs/run-directory.md);
                            the container is named unless it is the default, unstructured
    logs/<name>.log         each run's terminal output, appended on resume
    abandoned/              run directories stopped before their first checkpoint
    .lock, .stop            held while a sweep runs; its stop requests, read by every run

A run's state is read from its directory alone, so the same command picks a stopped
sweep up: a run whose checkpoint holds all its iterations is skipped, one with an
earlier checkpoint is resumed, and one stopped before any checkpoint starts again
(its directory is moved to abandoned/, not deleted).

Each run is a process of its own, which keeps JAX's state and memory per run. The
executors only decide where those processes start: here (``LocalExecutor``) or as
Ray tasks on a cluster (``RayExecutor``).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import subprocess
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

from aurora_core.assembly.config import ComponentNames
from aurora_core.errors import ConfigError, bare_name, setting
from aurora_core.runs import rundir
from aurora_core.runs.watchdog import PARENT_PID_VARIABLE

SPEC, RUNS, LOGS, ABANDONED, LOCK, STOP = "sweep.json", "runs", "logs", "abandoned", ".lock", ".stop"
STOP_POLL_S = 0.5
# The paper's variants, by the descriptor each runs; any other variant is taken as a
# descriptor's registered name, so a third-party descriptor joins a sweep as it is.
VARIANT_DESCRIPTORS = {"aurora": "ae", "mes": "mes", "hc": "hc"}
# The container a run is not named after: AURORA's, and every sweep's before containers were an axis.
DEFAULT_CONTAINER = ComponentNames().container
AXES = ("tasks", "variants", "containers", "seeds")


def variant_of(descriptor: str) -> str:
    """The variant a run of ``descriptor`` belongs to: ``ae`` -> ``aurora``; any other
    descriptor is its own variant."""
    descriptor = bare_name(descriptor)
    return {d: v for v, d in VARIANT_DESCRIPTORS.items()}.get(descriptor, descriptor)


def container_suffix(container: str) -> str:
    """``@<container>`` for any container but the default, in run names and report labels."""
    bare = bare_name(container)
    return "" if bare == DEFAULT_CONTAINER else f"@{bare}"


@dataclass(frozen=True)
class SweepRun:
    """One run of a sweep."""

    task: str
    variant: str
    seed: int
    container: str = DEFAULT_CONTAINER

    @property
    def name(self) -> str:
        return f"{bare_name(self.task)}-{bare_name(self.variant)}{container_suffix(self.container)}-{self.seed}"

    @property
    def descriptor(self) -> str:
        return VARIANT_DESCRIPTORS.get(self.variant, self.variant)


@dataclass(frozen=True)
class SweepSpec:
    """What a sweep runs: every task x variant x container x seed, each with the same run options."""

    tasks: tuple[str, ...]
    variants: tuple[str, ...]
    seeds: tuple[int, ...]
    run_options: tuple[str, ...] = ()
    containers: tuple[str, ...] = (DEFAULT_CONTAINER,)

    def __post_init__(self):
        for field_name in AXES:
            values = getattr(self, field_name)
            if not values:
                raise ConfigError(f"a sweep needs at least one of {setting(field_name)}")
            if len(set(values)) != len(values):
                raise ConfigError(f"{setting(field_name)} lists a value twice: {', '.join(map(str, values))}")
        names = [container_suffix(c) for c in self.containers]
        if len(set(names)) != len(names):
            raise ConfigError(f"{setting('containers')} names one container twice: {', '.join(self.containers)}")

    @property
    def runs(self) -> list[SweepRun]:
        return [
            SweepRun(t, v, s, c) for t in self.tasks for v in self.variants for c in self.containers for s in self.seeds
        ]

    def to_dict(self) -> dict:
        return {key: list(value) for key, value in asdict(self).items()}


def run_directory(out: Path, run: SweepRun) -> Path:
    return Path(out) / RUNS / run.name


def log_path(out: Path, run: SweepRun) -> Path:
    return Path(out) / LOGS / f"{run.name}.log"


def open_sweep(out: Path, spec: SweepSpec) -> None:
    """Create the sweep directory, or check that the one there holds this same sweep."""
    out = Path(out)
    path = out / SPEC
    if path.exists():
        try:
            stored = json.loads(path.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as error:
            raise ConfigError(f"{str(path)!r} is corrupt: {error}") from None
        if stored == spec.to_dict():
            return
        if _grows(stored, spec.to_dict()):
            _write_spec(path, spec)
            return
        differences = ", ".join(
            f"{key} {stored.get(key)!r} there, {value!r} now"
            for key, value in spec.to_dict().items()
            if stored.get(key) != value
        )
        raise ConfigError(
            f"{str(out)!r} holds another sweep ({differences}); rerun it with its own options to "
            f"continue it (it may grow by tasks, variants, containers or seeds), or choose a new {setting('out')}"
        )
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ConfigError(
            f"{str(out)!r} already exists and is not a sweep directory (it has no {SPEC}); "
            f"choose a new {setting('out')} so that nothing in it is overwritten"
        )
    for folder in (RUNS, LOGS):
        (out / folder).mkdir(parents=True, exist_ok=True)
    _write_spec(path, spec)


def _write_spec(path: Path, spec: SweepSpec) -> None:
    rundir.replace_atomically(path, lambda h: h.write(json.dumps(spec.to_dict(), indent=2).encode()))


def locked(out: Path) -> contextlib.AbstractContextManager[None]:
    """Hold the sweep directory's lock: two sweeps in one directory would run each run twice."""
    return rundir.held_alone(
        Path(out) / LOCK, f"another sweep is running in {str(out)!r}; wait for it or stop it first"
    )


def _grows(stored: dict, given: dict) -> bool:
    """Whether ``given`` is ``stored`` with more tasks, variants, containers or seeds and
    the same run options: every run already made stays part of the sweep. A sweep made
    before containers were an axis ran the default one."""
    stored = {"containers": [DEFAULT_CONTAINER], **stored}
    return stored.get("run_options") == given["run_options"] and all(
        set(stored.get(key, ())) <= set(given[key]) for key in AXES
    )


def completed_iterations(run_dir: Path) -> int | None:
    """Iterations held by the run's checkpoint; None when it has none."""
    from aurora_core.runs import checkpoint

    if not checkpoint.checkpoint_path(run_dir).exists():
        return None
    return checkpoint.load(run_dir).iteration


@dataclass(frozen=True)
class Launch:
    """One run to start: fresh, or continued from its checkpoint to ``iterations``
    (``resume``), and where its output goes. The front end turns it into its own run
    command (``command_of`` of the executors)."""

    run: SweepRun
    resume: bool
    log: Path
    run_dir: Path
    iterations: int
    stop_marker: Path


def plan(out: Path, spec: SweepSpec, iterations_of: Callable[[SweepRun], int]) -> tuple[list[Launch], list[SweepRun]]:
    """The launches that the sweep still needs, and the runs already finished.

    A run directory that has no checkpoint (stopped during its first iterations) is
    moved to abandoned/ and its run starts again.
    """
    (Path(out) / STOP).unlink(missing_ok=True)  # the requests of an earlier, stopped sweep
    launches, finished = [], []
    for run in spec.runs:
        run_dir, iterations = run_directory(out, run), iterations_of(run)
        done = completed_iterations(run_dir) if run_dir.exists() else None
        if done is not None and done >= iterations:
            finished.append(run)
            continue
        if done is None and run_dir.exists():
            _abandon(out, run_dir)
        launches.append(Launch(run, done is not None, log_path(out, run), run_dir, iterations, Path(out) / STOP))
    return launches, finished


def _abandon(out: Path, run_dir: Path) -> None:
    target = Path(out) / ABANDONED / run_dir.name
    number = 1
    while target.exists():
        number += 1
        target = target.with_name(f"{run_dir.name}.{number}")
    target.parent.mkdir(exist_ok=True)
    shutil.move(str(run_dir), str(target))


def latest_iteration(run_dir: Path) -> int:
    """The last iteration in the run's metrics.jsonl (0 before the first line)."""
    records = rundir.read_metrics(run_dir)
    return int(records[-1]["iteration"]) if records else 0


def request_stop(out: Path) -> int:
    """Ask every run of the sweep to stop, wherever it runs: the stop file on the sweep's
    (shared) storage counts the requests. The first makes each run write its checkpoint
    at the end of its current iterations, the second stops it at once. Returns the count."""
    marker = Path(out) / STOP
    requests = _stop_requests(marker) + 1
    rundir.replace_atomically(marker, lambda h: h.write(str(requests).encode()))
    return requests


def _stop_requests(marker: Path) -> int:
    try:
        return int(marker.read_text() or 1)
    except (OSError, ValueError):
        return 0


@dataclass(frozen=True)
class Lost:
    """A run whose process went with the machine or worker that ran it (not a failure of
    the run's own code): the same sweep command continues it from its last checkpoint."""

    reason: str
    node: str | None = None


# What a launch ended with: an exit code, None when stopped on request, or Lost.
Outcome = int | None | Lost
NODE_LINE = "[aurora sweep] on node "


def run_process(command: Sequence[str], log: Path, stop_marker: Path) -> int | None:
    """A run's command (the front end's run command and the run's arguments) in a new
    process, its output appended to ``log``: its exit code, or None when a stop was
    requested (``request_stop``). Each request becomes a
    SIGTERM to the run, which handles them as on a terminal. The run gets a session of
    its own, so that a Ctrl-C reaches the sweep alone, and ends with the process that
    started it."""
    if _stop_requests(stop_marker):
        return None
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "ab") as output:
        process = subprocess.Popen(
            list(command),
            stdout=output,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
            env={**os.environ, PARENT_PID_VARIABLE: str(os.getpid())},
        )
        signalled = 0
        try:
            while True:
                try:
                    code = process.wait(timeout=STOP_POLL_S)
                    return None if signalled else code
                except subprocess.TimeoutExpired:
                    while signalled < _stop_requests(stop_marker):
                        process.send_signal(signal.SIGTERM)
                        signalled += 1
        except BaseException:
            process.terminate()
            process.wait()
            raise


class LocalExecutor:
    """Runs on this machine, ``jobs`` at a time."""

    def __init__(self, command_of: Callable[[Launch], Sequence[str]], jobs: int = 1):
        if jobs < 1:
            raise ConfigError(f"{setting('jobs')} must be at least 1, got {jobs}")
        self.command_of, self.jobs = command_of, jobs

    def execute(self, launches: Sequence[Launch]) -> Iterator[tuple[Launch, Outcome]]:
        """Each launch with its exit code as it ends (None: stopped before it finished)."""
        with ThreadPoolExecutor(max_workers=self.jobs) as pool:
            futures = {
                pool.submit(run_process, self.command_of(launch), launch.log, launch.stop_marker): launch
                for launch in launches
            }
            for future in as_completed(futures):
                yield futures[future], future.result()

    def close(self) -> None:
        """The runs are this machine's processes, all ended by now: nothing to release."""


class RayExecutor:
    """Runs each launch as a Ray task on the cluster at ``address`` (a new local Ray
    instance when None). The sweep directory must be on storage that every node sees
    at the same path: the runs write there, and read their stop requests from there."""

    def __init__(self, command_of: Callable[[Launch], Sequence[str]], address: str | None, cpus_per_run: float = 1.0):
        try:
            import ray
            from ray.exceptions import RayError
        except ImportError:
            raise ConfigError('the ray executor needs Ray: pip install "aurora-qd[ray]"') from None
        self._ray, self._ray_error = ray, RayError
        if address is not None:
            _check_reachable(address)
        try:
            ray.init(
                address=address,
                ignore_reinit_error=True,
                log_to_driver=False,
                include_dashboard=False,
                configure_logging=False,
            )
        except (ConnectionError, RuntimeError, ValueError) as error:
            where = f"the Ray cluster at {address!r}" if address else "a local Ray instance"
            raise ConfigError(f"cannot connect to {where}: {str(error).splitlines()[0]}") from None
        self.command_of = command_of
        # No retries by Ray: a run lost with its worker is the sweep's to continue, from
        # its checkpoint, when the same command runs again.
        self._remote = ray.remote(num_cpus=cpus_per_run, max_retries=0)(run_on_ray_node)

    def execute(self, launches: Sequence[Launch]) -> Iterator[tuple[Launch, Outcome]]:
        ray = self._ray
        pending = {
            self._remote.remote(list(self.command_of(launch)), launch.log, launch.stop_marker): launch
            for launch in launches
        }
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1, timeout=1.0)
            for reference in done:
                launch = pending.pop(reference)
                try:
                    outcome: Outcome = ray.get(reference)
                except self._ray_error as error:
                    # The task itself failed: its worker or its node died, or it could not start.
                    reason = (str(error).strip().splitlines() or [type(error).__name__])[0]
                    outcome = Lost(f"{type(error).__name__}: {reason}", last_node(launch.log))
                yield launch, outcome

    def close(self) -> None:
        self._ray.shutdown()


def run_on_ray_node(command: Sequence[str], log: Path, stop_marker: Path) -> int | None:
    """``run_process`` on a Ray worker, first naming the node and the worker's process in
    the run's log, so that a run lost with its worker can be traced to where it ran."""
    import ray

    context = ray.get_runtime_context()
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "a") as output:
        output.write(
            f"{NODE_LINE}{context.get_node_id()} ({ray.util.get_node_ip_address()}), worker pid {os.getpid()}\n"
        )
    return run_process(command, log, stop_marker)


def last_node(log: Path) -> str | None:
    """The node the run's log says it last ran on, as ``run_on_ray_node`` wrote it."""
    try:
        lines = [line for line in log.read_text(errors="replace").splitlines() if line.startswith(NODE_LINE)]
    except OSError:
        return None
    return lines[-1][len(NODE_LINE) :].partition(", worker pid")[0] if lines else None


def _check_reachable(address: str) -> None:
    """Fail at once, naming ``address``, when nothing listens there: Ray itself retries
    an unreachable address for minutes. ``auto`` and ``ray://`` addresses are Ray's to
    resolve."""
    import socket

    host, _, port = address.rpartition(":")
    if address == "auto" or "://" in address:
        return
    if not host or not port.isdigit():
        raise ConfigError(
            f"{setting('address')} {address!r} must look like HOST:PORT (the head node's GCS port, "
            "6379 by default), auto, or ray://HOST:PORT"
        )
    try:
        socket.create_connection((host, int(port)), timeout=5).close()
    except OSError as error:
        raise ConfigError(
            f"no Ray cluster answers at {setting('address')} {address!r}: {error.strerror or error}; "
            "start one with `ray start --head` or check the address"
        ) from None

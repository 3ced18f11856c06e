"""The run directory contract (docs/run-directory.md): writing it and reading it back.

    config.json     resolved configuration, component names and versions, seed
    archive.npz     the container: genotype, fitness, descriptor, observation,
                    task_bd/<t>, task_fitness/<t> for every installed task t
    metrics.jsonl   one JSON object per logged iteration
    tb/             TensorBoard event files
    checkpoint.msgpack  the whole run state, to resume from (aurora_core/runs/checkpoint.py)

Every file is written whole (to a temporary name, then renamed) or appended line by
line, so a run killed at any moment leaves a readable directory behind.
"""

from __future__ import annotations

import contextlib
import json
import os
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aurora_core.archive import Archive
from aurora_core.errors import ConfigError, bare_name, setting

CONFIG, ARCHIVE, METRICS, TENSORBOARD = "config.json", "archive.npz", "metrics.jsonl", "tb"
CHECKPOINT, LOCK = "checkpoint.msgpack", ".lock"


def default_run_dir(task: str, descriptor: str) -> Path:
    """runs/<date>-<time>-<task>-<descriptor>, relative to the working directory; a
    qualified ``plugin:name`` contributes its name."""
    task, descriptor = bare_name(task), bare_name(descriptor)
    return Path("runs") / f"{time.strftime('%Y%m%d-%H%M%S')}-{task}-{descriptor}"


def refuse_taken_run_directory(path: Path) -> None:
    """Raise ConfigError when ``path`` already holds anything: checked before a new run
    assembles, so that a taken --out is refused in a second, not after the tracing."""
    if path.exists() and (not path.is_dir() or any(path.iterdir())):
        if (path / CHECKPOINT).exists():
            raise ConfigError(
                f"run directory {str(path)!r} already holds a run; continue it with "
                f"`aurora run --resume {path}`, or choose a new {setting('out')}"
            )
        raise ConfigError(
            f"run directory {str(path)!r} already exists and is not empty; "
            f"choose a new {setting('out')} so that no earlier run is overwritten"
        )


def check_writable_destination(path: Path, what: str = setting("out"), create_parents: bool = False) -> None:
    """ConfigError naming ``path`` unless it can be written, checked before anything is
    created or compiled: an existing directory that this process may write in, or a
    new one whose parent is such a directory. With ``create_parents`` (the default
    runs/ folder) missing parents are made; otherwise a missing parent is an error, since
    it is more often a mistyped mount point than a wish."""
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise ConfigError(f"{what} {str(path)!r} is a file, not a directory; choose a directory")
        target = path
    else:
        target = path.parent
        while create_parents and not target.exists() and target != target.parent:
            target = target.parent
        if not target.exists():
            raise ConfigError(
                f"{what} {str(path)!r} is in a directory that does not exist ({str(target)!r}); "
                "create it first, or check the path"
            )
        if not target.is_dir():
            raise ConfigError(f"{what} {str(path)!r} is below {str(target)!r}, which is a file, not a directory")
    if not os.access(target, os.W_OK | os.X_OK):
        raise ConfigError(
            f"{what} {str(path)!r} cannot be written: {str(target)!r} is read-only or not yours "
            "to write in; choose another directory"
        )


def prepare_run_directory(path: Path) -> Path:
    """Create ``path`` for a new run; refuse one that already holds anything."""
    refuse_taken_run_directory(path)
    path.mkdir(parents=True, exist_ok=True)
    return path


@contextlib.contextmanager
def held_alone(lock: Path, busy: str) -> Iterator[None]:
    """Hold ``lock`` (an flock, released when the process ends, however it ends), or
    raise ConfigError(``busy``) when another process holds it."""
    import fcntl

    with open(lock, "w") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise ConfigError(busy) from None
        yield


def in_use(path: Path) -> contextlib.AbstractContextManager[None]:
    """Hold the run directory for one process: a second ``aurora run --resume`` of the
    same directory (or a sweep continuing a run that is still going) would write over
    the first's files."""
    return held_alone(
        Path(path) / LOCK,
        f"run directory {str(path)!r} is in use by another aurora process; wait for it to end or stop it first",
    )


def held_by_another_process(run_dir: Path) -> bool:
    """Whether a run (or a resume) is going in ``run_dir`` now: its lock is held. Asked
    without creating anything, so a reader may ask about any directory."""
    import fcntl

    lock = Path(run_dir) / LOCK
    if not lock.exists():
        return False
    with open(lock, "rb") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return True
        fcntl.flock(handle, fcntl.LOCK_UN)
        return False


@dataclass(frozen=True)
class RunProgress:
    """How far a run directory is: the iterations it was asked for, the iteration of its
    last complete record, and whether a process is running it now."""

    iterations: int
    recorded: int
    running: bool

    @property
    def finished(self) -> bool:
        return not self.running and self.recorded >= self.iterations

    def __str__(self) -> str:
        state = "running" if self.running else "finished" if self.finished else "stopped"
        return f"{state}, at iteration {self.recorded} of {self.iterations}"


def progress(run_dir: Path) -> RunProgress:
    """The run's progress from its config.json, metrics.jsonl and lock."""
    records = read_metrics(run_dir)
    stored = StoredConfig(read_config(run_dir), Path(run_dir) / CONFIG)
    try:
        iterations = stored.iterations
    except ConfigError:  # a config.json without iterations: as far as it has recorded
        iterations = records[-1]["iteration"] if records else 0
    return RunProgress(iterations, int(records[-1]["iteration"]) if records else 0, held_by_another_process(run_dir))


def replace_atomically(path: Path, write) -> None:
    """Write ``path`` through a temporary file and a rename: readers see the old file or
    the new one, never half of one. A write that fails (a full disk) removes the
    temporary file and raises an OSError naming ``path``."""
    temporary = path.with_name(f".{path.name}.partial")
    try:
        with open(temporary, "wb") as handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    except OSError as error:
        temporary.unlink(missing_ok=True)
        raise OSError(error.errno, error.strerror or str(error), str(path)) from error


def append_line(path: Path, line: str) -> None:
    """Append one line; a write that fails (a full disk) leaves the file as it was, so
    no half line joins the next one, and raises an OSError naming ``path``."""
    descriptor = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        size = os.lseek(descriptor, 0, os.SEEK_END)
        data = line.encode() + b"\n"
        try:
            while data:  # unbuffered, so that nothing is left to flush once it fails
                data = data[os.write(descriptor, data) :]
        except OSError as error:
            os.ftruncate(descriptor, size)
            raise OSError(error.errno, error.strerror or str(error), str(path)) from error
    finally:
        os.close(descriptor)


def write_config(run_dir: Path, config: dict[str, Any]) -> None:
    replace_atomically(run_dir / CONFIG, lambda h: h.write(json.dumps(config, indent=2).encode()))


def append_metrics(run_dir: Path, record: dict[str, Any]) -> None:
    append_line(run_dir / METRICS, json.dumps(record))


def write_archive(run_dir: Path, arrays: Mapping[str, np.ndarray]) -> None:
    # Uncompressed: float genotypes and descriptors barely compress (8 % smaller at a
    # container of 5,000), and zlib took 0.76 of the 1.06 s a paper run's record costs.
    # numpy's stubs match **arrays against savez's allow_pickle (a keyword only numpy 2.x has).
    replace_atomically(run_dir / ARCHIVE, lambda h: np.savez(h, **arrays))  # pyright: ignore[reportArgumentType]


def read_archive(run_dir: Path) -> Archive:
    """The run's archive.npz, read whole (aurora_core.archive names its arrays)."""
    path = Path(run_dir) / ARCHIVE
    try:
        with np.load(path) as data:
            return Archive({name: data[name] for name in data.files})
    except FileNotFoundError:
        raise ConfigError(f"{str(path)!r} does not exist") from None
    except Exception as error:
        # The checkpoint is written apart from the archive: a run killed while its
        # archive was written can still be resumed, and resuming rewrites the archive.
        fix = (
            f"; the run has a checkpoint: `aurora run --resume {str(run_dir)!r}` writes the archive again"
            if (Path(run_dir) / CHECKPOINT).exists()
            else ""
        )
        raise ConfigError(f"{str(path)!r} is corrupt or truncated: {type(error).__name__}: {error}{fix}") from None


def read_metrics(run_dir: Path) -> list[dict[str, Any]]:
    """Every whole line of metrics.jsonl; a line cut short by a kill is left out."""
    path = Path(run_dir) / METRICS
    if not path.exists():
        return []
    records = []
    for line in path.read_text().splitlines():
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return records


def keep_metrics_through(run_dir: Path, iteration: int) -> None:
    """Drop the metrics lines past ``iteration`` (a resumed run writes them again)."""
    kept = [r for r in read_metrics(run_dir) if r.get("iteration", 0) <= iteration]
    replace_atomically(Path(run_dir) / METRICS, lambda h: h.write("".join(json.dumps(r) + "\n" for r in kept).encode()))


@dataclass(frozen=True)
class StoredConfig:
    """A run's config.json, read in one place: the settings it ran with and who
    provided each component. ``values`` is the whole file; a genotype file has none."""

    values: Mapping[str, Any]
    path: Path | None = None

    def component(self, key: str) -> str | None:
        """The name of the run's component of config key ``key`` (``task``, ``sim``, ...),
        as registered (bare); None when the run had none (MeS's encoder) or no file."""
        provided = self.values.get("components", {}).get(key)
        if provided is None:
            return None
        if not isinstance(provided, Mapping) or "name" not in provided:
            raise ConfigError(f"{str(self.path)!r} is not a run's configuration: components.{key} has no name")
        return bare_name(provided["name"])

    def options_of(self, key: str) -> dict[str, Any]:
        """The run's options of config key ``key`` (``{}`` for none)."""
        return dict(self.values.get("options", {}).get(key, {}))

    def task_options(self, name: str) -> dict[str, Any]:
        """The options task ``name`` scored this run with: the run's task options for its
        own task, then what the task's fit to the simulator set (``task_fits``: none in a
        run directory written before it, whose tasks were all built with their defaults)."""
        own = self.options_of("task") if name == self.task else {}
        return {**own, **dict(self.values.get("task_fits", {}).get(name, {}))}

    @property
    def task(self) -> str | None:
        return self.component("task")

    @property
    def seed(self) -> int:
        return self._integer("seed")

    @property
    def iterations(self) -> int:
        return self._integer("iterations")

    @property
    def batch_size(self) -> int:
        return self._integer("batch_size")

    @property
    def samples(self) -> int:
        """Evaluations per policy: 1, or K with ``--samples K`` (absent before 0.3)."""
        return self._integer("samples", default=1)

    def _integer(self, name: str, default: int | None = None) -> int:
        if name not in self.values and default is not None:
            return default
        try:
            return int(self.values[name])
        except (KeyError, TypeError, ValueError) as error:
            raise ConfigError(f"{str(self.path)!r} is not a run's configuration: no {name} ({error})") from None


def read_stored_config(run_dir: Path) -> StoredConfig:
    """The run directory's config.json as a StoredConfig; ConfigError naming the file
    when it is missing, corrupt or not a run's configuration."""
    stored = StoredConfig(read_config(run_dir), Path(run_dir) / CONFIG)
    if stored.task is None:
        raise ConfigError(f"{str(stored.path)!r} is not a run's configuration: it names no task")
    return stored


def read_config(run_dir: Path) -> dict[str, Any]:
    """config.json as it is (``read_stored_config`` reads it typed)."""
    path = Path(run_dir) / CONFIG
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        if Path(run_dir).is_dir() and not (Path(run_dir) / ARCHIVE).exists():
            raise ConfigError(
                f"{str(run_dir)!r} is not a run directory: it has neither {CONFIG} nor {ARCHIVE} "
                "(`aurora run --out DIR` writes one)"
            ) from None
        if not Path(run_dir).exists():
            raise ConfigError(f"{str(run_dir)!r} does not exist") from None
        raise ConfigError(f"{str(path)!r} does not exist") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ConfigError(f"{str(path)!r} is corrupt or truncated: {error}") from None

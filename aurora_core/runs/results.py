"""A run directory read back as a Result (aurora_core.algorithm.result)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from aurora_core.algorithm.result import Result
from aurora_core.grids import Grid
from aurora_core.host.registry import Registry, load_registry
from aurora_core.runs import rundir


def task_grid(registry: Registry, name: str, options: dict[str, Any]) -> Grid:
    """The grid of the installed task ``name``, built with ``options``."""
    from aurora_core.assembly.building import build

    return Grid.of(build(registry.get("task", name), options))


def load_run(run_dir: str | Path, registry: Registry | None = None) -> Result:
    """The Result of a run directory that `aurora run` wrote: its archive, its
    records, and the grids of the tasks that scored it (built from the installed
    tasks with the options each scored the run with)."""
    run_dir = Path(run_dir)
    return result_of(run_dir, rundir.read_stored_config(run_dir), registry or load_registry())


def result_of(run_dir: Path, stored: rundir.StoredConfig, registry: Registry) -> Result:
    """``load_run`` for a run whose config.json is already read (``stored``)."""
    archive = rundir.read_archive(run_dir)
    grids = {name: task_grid(registry, name, stored.task_options(name)) for name in archive.tasks}
    return Result(archive, rundir.read_metrics(run_dir), grids, str(stored.task), run_dir=run_dir)

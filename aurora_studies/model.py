"""The studies' data model: a study is the runs found under a folder, each a RunResult
(the core's Result of the run directory, with its variant, seed and container), and
the names the readers share.

report, claims, figures, tables and explore import this module; none of them imports
another's orchestration, so no import hides a cycle.

A run is found by its config.json and archive.npz, or compact.npz for a compact run
(aurora_studies.compact: what a report reads of a run, small enough to commit). Its container is named
``<variant>-<task>`` after the descriptor it used and the task it optimised:
``aurora-<task>``, ``mes-<task>``, ``hc-<task>`` (HC-x in the paper), and, for any
container component but the default unstructured one, ``@<container>``
(``hc-<task>@grid``: MAP-Elites over the task's hand-coded BD). Every policy is
scored by every installed task, so each container is projected into each task's grid
from the archive alone, without simulating again.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.algorithm.result import Result
from aurora_core.archive import task_fitness_key
from aurora_core.errors import ConfigError
from aurora_core.grids import Grid
from aurora_core.host.registry import Registry
from aurora_core.runs import rundir
from aurora_core.runs.results import result_of, task_grid
from aurora_studies import compact
from aurora_studies.sweep import ABANDONED, DEFAULT_CONTAINER, SPEC, container_suffix, variant_of

HAND_CODED = "hc"
# The claims files of a report's re-evaluated runs: raw and corrected, per perturbation.
CLAIMS_RAW, CLAIMS_CORRECTED = "claims-raw-", "claims-corrected-"


LABELS = {"aurora": "AURORA", "mes": "MeS", "hc": "HC"}


def container_label(container: str) -> str:
    """``aurora-<task>`` -> ``AURORA-<task>``; likewise MeS and HC."""
    variant, _, rest = container.partition("-")
    return f"{LABELS.get(variant, variant)}-{rest}"


def summaries_cell(values: dict[str, Any]) -> str:
    """A task's declared summaries as one CSV cell: ``half_rolls=3;half_roll_cells=2``
    (records.csv and reevaluation.csv)."""
    return ";".join(f"{name}={value}" for name, value in values.items())


def summaries_of(cell: str) -> dict[str, float]:
    """The summaries of a cell that ``summaries_cell`` wrote."""
    return {name: float(value) for name, _, value in (part.partition("=") for part in cell.split(";") if part)}


# The paper-budget runs in the registration's order (docs/preregistrations.md), and the
# grid that decides claims 3 and 4 between the first two.
PAPER_CONTAINERS = ("aurora-roll", "hc-nav", "mes-roll", "hc-roll")
BUDGET_GRID = "roll"


def paper_runs(folder: Path) -> dict[str, tuple[Path, list[dict[str, Any]]]]:
    """Each committed paper-budget run of a folder (config.json and metrics.jsonl) by its
    container: (run folder, its records)."""
    runs = {}
    for metrics_file in sorted(folder.glob("*/metrics.jsonl")):
        components = json.loads((metrics_file.parent / "config.json").read_text())["components"]
        container = f"{variant_of(components['descriptor']['name'])}-{components['task']['name']}"
        runs[container] = (metrics_file.parent, [json.loads(line) for line in metrics_file.read_text().splitlines()])
    return runs


def final_records(study: Path, container: str, grid: str) -> list[dict[str, str]]:
    """A committed study's records.csv rows of one container in one grid at the last
    evaluation count it reached, one per seed."""
    with open(study / "records.csv") as handle:
        rows = [row for row in csv.DictReader(handle) if row["container"] == container and row["grid"] == grid]
    last = max((int(row["evaluations"]) for row in rows), default=0)
    return [row for row in rows if int(row["evaluations"]) == last]


@dataclass(frozen=True, eq=False)
class RunResult(Result):
    """One finished run as the studies read it: the core's Result of its directory (its
    archive ``arrays``, ``records``, ``task``, ``run_dir`` and the grids of the tasks
    that scored it), and what produced it."""

    run_dir: Path = field(kw_only=True)  # always read from one
    variant: str = field(kw_only=True)
    seed: int = field(kw_only=True)
    # Per task it was scored in, the options that task was built with (rundir.StoredConfig.task_options).
    task_options: dict[str, dict[str, Any]] = field(default_factory=dict, kw_only=True)
    container_name: str = field(default=DEFAULT_CONTAINER, kw_only=True)  # its container's registered name
    # A compact run's: how many members its archive had (its ``arrays`` hold one per
    # filled cell), and per re-evaluation label the archive of its members' medians.
    compacted_members: int | None = field(default=None, kw_only=True)
    corrected_archives: dict[str, dict[str, np.ndarray]] = field(default_factory=dict, kw_only=True)

    @property
    def members(self) -> int:
        """How many members the run's archive holds (a compact run's, before compacting)."""
        return self.size if self.compacted_members is None else self.compacted_members

    @property
    def variant_label(self) -> str:
        """The variant and, unless it is the default, the container: ``aurora``, ``hc@grid``."""
        return f"{self.variant}{container_suffix(self.container_name)}"

    @property
    def container(self) -> str:
        """What the report and the figures call the run's container: ``hc-<task>``, ``hc-<task>@grid``."""
        return f"{self.variant}-{self.task}{container_suffix(self.container_name)}"


def read_run(run_dir: Path, registry: Registry) -> RunResult:
    """The run at ``run_dir``: a run directory, or a compact run (aurora_studies.compact)."""
    stored = rundir.read_stored_config(run_dir)
    descriptor = stored.component("descriptor")
    if descriptor is None:
        raise ConfigError(f"{str(stored.path)!r} is not a run's configuration: it names no descriptor")
    variant, container_name = variant_of(descriptor), stored.component("container") or DEFAULT_CONTAINER
    if not (Path(run_dir) / rundir.ARCHIVE).exists() and (Path(run_dir) / compact.COMPACT).exists():
        members, cells = compact.read_compact(run_dir)
        grids = {name: task_grid(registry, name, stored.task_options(name)) for name in cells[compact.RAW]}
        archives = {label: compact.archive_of(per_task, grids) for label, per_task in cells.items()}
        return RunResult(
            archives.pop(compact.RAW),
            rundir.read_metrics(run_dir),
            grids,
            str(stored.task),
            task_options={name: stored.task_options(name) for name in grids},
            run_dir=Path(run_dir),
            variant=variant,
            seed=stored.seed,
            container_name=container_name,
            compacted_members=members,
            corrected_archives=archives,
        )
    result = result_of(Path(run_dir), stored, registry)
    return RunResult(
        result.arrays,
        result.records,
        result.grids,
        result.task,
        run_dir=Path(run_dir),
        variant=variant,
        seed=stored.seed,
        task_options={name: stored.task_options(name) for name in result.tasks},
        container_name=container_name,
    )


@dataclass(frozen=True)
class LeftOut:
    """A run directory the report did not read: still running, or stopped before its end."""

    run_dir: Path
    progress: rundir.RunProgress

    def __str__(self) -> str:
        return f"{self.run_dir}: {self.progress}"


def survey(path: Path, registry: Registry) -> tuple[list[RunResult], list[LeftOut]]:
    """The runs at ``path`` (a run directory, or every one below it, in a stable order),
    read, and the ones left unread. Below a directory, only finished runs are read: a
    running one's files are still changing, and a stopped one has another budget than
    its sweep. A run directory given alone is read unless it is running."""
    path = Path(path)
    if not path.is_dir():
        raise ConfigError(f"{str(path)!r} is not a directory; give a run directory or a sweep directory")
    if (path / rundir.CONFIG).exists():
        progress = rundir.progress(path)
        if progress.running:
            raise ConfigError(f"{str(path)!r} is {progress}; report it once it ends, or stop it first")
        return [read_run(path, registry)], []
    found = sorted(
        {
            p.parent
            for name in (rundir.ARCHIVE, compact.COMPACT)
            for p in path.rglob(name)
            if (p.parent / rundir.CONFIG).exists() and ABANDONED not in p.parent.relative_to(path).parts
        }
    )
    left_out = [LeftOut(run_dir, progress) for run_dir in found if not (progress := rundir.progress(run_dir)).finished]
    unread = {entry.run_dir for entry in left_out}
    runs = [read_run(run_dir, registry) for run_dir in found if run_dir not in unread]
    if not runs:
        detail = f"; not finished: {'; '.join(map(str, left_out))}" if left_out else ""
        raise ConfigError(
            f"{str(path)!r} holds no finished run directories (each has {rundir.CONFIG} and {rundir.ARCHIVE}, "
            f"or {compact.COMPACT}){detail}"
        )
    order = _sweep_order(path)
    runs = sorted(runs, key=lambda r: (order.get(r.task, len(order)), r.task, r.variant, r.container_name, r.seed))
    return runs, left_out


def find_runs(path: Path, registry: Registry) -> list[RunResult]:
    """The runs ``survey`` reads at ``path``."""
    return survey(path, registry)[0]


def _sweep_order(path: Path) -> dict[str, int]:
    """The tasks' order of the sweep at ``path`` (its --tasks), or of the report its
    compact runs come from, so that figures and tables follow it; empty for any other
    directory."""
    for name in (SPEC, compact.ORDER):
        try:
            tasks = json.loads((path / name).read_text())["tasks"]
        except (OSError, ValueError, KeyError, TypeError):
            continue
        return {task: index for index, task in enumerate(tasks)}
    return {}


def _task_options(runs: list[RunResult]) -> dict[str, dict[str, Any]]:
    """Every task of the runs, with the options it is built with: those of a run that
    optimised it, else those of the first run scored in it."""
    names = list(dict.fromkeys([*(run.task for run in runs), *(t for run in runs for t in run.tasks)]))
    return {
        name: next(
            (run.task_options.get(name, {}) for run in runs if run.task == name),
            next((run.task_options[name] for run in runs if name in run.task_options), {}),
        )
        for name in names
    }


def task_grids(runs: list[RunResult]) -> dict[str, Grid]:
    """Each task's one grid for all the runs: the grid of a run that optimised it, else
    of the first run scored in it (``_task_options``' choice)."""
    names = _task_options(runs)
    return {
        name: next(
            (run.grids[name] for run in runs if run.task == name and name in run.grids),
            next(run.grids[name] for run in runs if name in run.grids),
        )
        for name in names
    }


def built_tasks(runs: list[RunResult], registry) -> dict[str, Any]:
    """Each task of the runs, built as the runs built it (task_grids' tasks)."""
    from aurora_core.assembly.building import build

    return {name: build(registry.get("task", name), options) for name, options in _task_options(runs).items()}


def thresholds(runs: Sequence[RunResult], task: str) -> np.ndarray:
    """The minimum performances of ``task``'s curves: from just below the lowest fitness
    of the task's own containers (where the curve reads the total coverage) to their
    highest (where it reaches 0)."""
    return metrics.minimum_performances(
        np.concatenate([run.arrays[task_fitness_key(task)] for run in runs if run.task == task] or [np.zeros(0)])
    )

"""What a run returns: its archive as numpy arrays, its records, and the grids to
measure it in. ``aurora_core.evolve`` returns one; ``aurora_core.load_run`` reads one
from a run directory that `aurora run` wrote."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.grids import Grid


@dataclass(frozen=True)
class Result:
    """A run's final archive and its history.

    ``arrays`` holds the arrays of the run directory's archive.npz, one row per
    member: ``genotype``, ``fitness`` (the run's task), ``descriptor`` (the BDs the
    container decided with), ``observation``, and ``task_bd/<task>`` and
    ``task_fitness/<task>`` for every task that scored the policies. ``records`` are
    the metrics.jsonl lines. ``grids`` are the tasks' descriptor grids.
    """

    arrays: Mapping[str, np.ndarray]
    records: list[dict[str, Any]]
    grids: Mapping[str, Grid]
    task: str  # the task whose fitness the container used
    state: Any = field(default=None, repr=False)  # the final RunState, for a run made in memory
    run_dir: Path | None = None  # where it was read from, for a run read from disk
    engine: Any = field(default=None, repr=False)  # the Engine that made it, for a run made in memory

    @property
    def population(self) -> Mapping[str, np.ndarray]:
        """``arrays``, by its 0.2 name (a population is ``records.Population``, the
        container's members as the core reads them), with a warning
        (aurora_core.deprecation.OLD_FORMS)."""
        from aurora_core.deprecation import deprecated

        deprecated("Result.population")
        return self.arrays

    @property
    def size(self) -> int:
        """The number of members."""
        return len(self.arrays["fitness"])

    @property
    def tasks(self) -> list[str]:
        """Every task that scored the policies."""
        return list(self.grids)

    def cells(self, task: str | None = None) -> int:
        """How many cells ``task``'s grid has (default: the run's task): the most
        ``coverage`` can count."""
        return self._grid(task or self.task).cells

    def _grid(self, task: str) -> Grid:
        if task not in self.grids:
            raise KeyError(f"no task {task!r} scored this run; its tasks: {', '.join(self.grids)}")
        return self.grids[task]

    def population_frame(self) -> Any:
        """A pandas DataFrame, one row per member: ``fitness``, the BDs ``descriptor_0``...,
        and per task ``task_fitness/<task>`` and ``task_bd/<task>_0``... (the genotypes
        and observations stay in ``arrays``). Needs pandas (the tables extra)."""
        pandas = _pandas()
        columns: dict[str, np.ndarray] = {}
        for name, values in self.arrays.items():
            if name in ("genotype", "observation"):
                continue
            values = np.asarray(values)
            if values.ndim == 1:
                columns[name] = values
            else:
                for axis in range(values.shape[1]):
                    columns[f"{name}_{axis}"] = values[:, axis]
        return pandas.DataFrame(columns)

    def records_frame(self) -> Any:
        """A pandas DataFrame of the records, one row per record, indexed by iteration.
        Needs pandas (the tables extra)."""
        return _pandas().DataFrame(self.records).set_index("iteration")

    def coverage(self, task: str | None = None, min_fitness: float = -np.inf) -> int:
        """Cells of ``task``'s grid (default: the run's task) holding a member whose
        fitness in that task is above ``min_fitness`` (the paper's metric); of
        ``cells(task)`` in all."""
        task = task or self.task
        grid = self._grid(task)
        return metrics.coverage(
            self.arrays[task_bd_key(task)],
            self.arrays[task_fitness_key(task)],
            grid.low,
            grid.high,
            grid.shape,
            min_fitness,
        )

    def history(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(iterations, values) of one metric over the records that hold it, for a plot:
        ``result.history("archive_size")``, ``history(f"coverage/{task}")``."""
        rows = [(r["iteration"], r[name]) for r in self.records if r.get(name) is not None]
        if not rows:
            names = sorted({key for r in self.records for key in r})
            raise KeyError(f"no record holds {name!r}; the records hold: {', '.join(names)}")
        iterations, values = zip(*rows, strict=True)
        return np.asarray(iterations), np.asarray(values)


def _pandas() -> Any:
    try:
        import pandas
    except ModuleNotFoundError:
        raise ModuleNotFoundError(
            "Result's frames need pandas, which is not installed: pip install 'pandas>=2.2' "
            "(aurora's 'tables' extra; from a clone of aurora, pip install -e '.[tables]')"
        ) from None
    return pandas

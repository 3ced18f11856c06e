"""The run directory (docs/run-directory.md), written as the run goes."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from aurora_core.plugin_api import RunView
from aurora_core.runs import rundir


@dataclass
class RunDirectoryReporter:
    """config.json at the start; a metrics line and the archive at every record; the
    archive again at the end if the last record did not write it. A resumed run first
    drops the metrics lines past its checkpoint."""

    _saved_at: int | None = field(default=None, init=False)

    def start(self, run: RunView) -> None:
        if run.resumed_from is not None:
            # Lines written after the checkpoint, before the run stopped, come again.
            rundir.keep_metrics_through(run.run_dir, run.resumed_from)
            self._saved_at = None
        rundir.write_config(run.run_dir, run.description())

    def report(self, record: dict[str, Any], run: RunView) -> None:
        rundir.append_metrics(run.run_dir, record)
        self._save(run)

    def finish(self, run: RunView, interrupted: bool) -> None:
        if self._saved_at != run.iteration:
            self._save(run)

    def _save(self, run: RunView) -> None:
        rundir.write_archive(run.run_dir, run.arrays())
        self._saved_at = run.iteration

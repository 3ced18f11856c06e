"""A progress bar on stderr while the run goes, and one summary line at the end."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from aurora_core.plugin_api import RunView, SizeControlled, bare_name

# The paper's names of the built-in descriptors; any other is shown by its registered name.
VARIANT_TITLES = {"ae": "AURORA", "mes": "MeS"}


def run_label(components: Any) -> str:
    """What runs, as the paper and the report name it, and in which container:
    ``AURORA · unstructured``, ``HC-nav · grid``, ``MeS · unstructured``."""
    descriptor, task, container = (
        bare_name(name) for name in (components.descriptor, components.task, components.container)
    )
    variant = f"HC-{task}" if descriptor == "hc" else VARIANT_TITLES.get(descriptor, descriptor)
    return f"{variant} · {container}"


@dataclass
class ProgressReporter:
    """What runs and in which container, the iteration, ETA, archive size, l (for a
    size-controlled container) and the latest encoder loss (for a run with an encoder);
    then the run's time, size and coverage."""

    _progress: Any = field(default=None, init=False)
    _bar: Any = field(default=None, init=False)
    _loss: str = field(default="-", init=False)

    def columns(self, run: RunView) -> tuple[Any, ...]:
        from rich.markup import escape
        from rich.progress import BarColumn, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        state = "archive {task.fields[size]}"
        if isinstance(run.components.container, SizeControlled):
            state += "  l {task.fields[l]}"
        if run.components.encoder is not None:
            state += "  loss {task.fields[loss]}"
        return (
            TextColumn(f"[bold]{escape(run_label(run.config.components))}[/bold] {{task.completed}}/{{task.total}} it"),
            BarColumn(),
            TimeElapsedColumn(),
            TextColumn("eta"),
            TimeRemainingColumn(),
            TextColumn(state),
        )

    def start(self, run: RunView) -> None:
        from rich.console import Console
        from rich.progress import Progress

        self._progress = Progress(*self.columns(run), console=Console(stderr=True))
        self._progress.start()
        self._bar = self._progress.add_task(
            "run", total=run.config.iterations, completed=run.iteration, size=0, l="-", loss="-"
        )

    def report(self, record: dict[str, Any], run: RunView) -> None:
        if record.get("encoder_loss") is not None:
            self._loss = f"{record['encoder_loss']:.4f}"
        self._progress.update(
            self._bar,
            completed=record["iteration"],
            size=record["archive_size"],
            l=f"{record['l']:.3g}" if "l" in record else "-",
            loss=self._loss,
        )

    def finish(self, run: RunView, interrupted: bool) -> None:
        if self._progress is None:
            return
        self._progress.stop()
        console = self._progress.console
        if interrupted:
            console.print(f"interrupted at iteration {run.iteration}: results so far in {run.run_dir}")
            return
        last = run.records[-1] if run.records else {}
        coverage = ", ".join(f"{k} {v}" for k, v in last.items() if k.startswith("coverage/"))
        console.print(
            f"done in {run.wall_s:.0f} s: archive of {last.get('archive_size', 0)} policies, "
            f"{coverage}; results in {run.run_dir}"
        )

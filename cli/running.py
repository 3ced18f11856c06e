"""``aurora run`` on a terminal: assemble, run with a progress bar, report."""

from __future__ import annotations

import signal
from pathlib import Path

from aurora_core import compilation_cache, rundir
from aurora_core.assembly import assemble
from aurora_core.config import RunConfig
from aurora_core.engine import run
from aurora_core.registry import Registry


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def run_with_progress(config: RunConfig, registry: Registry) -> None:
    """Validate and assemble first (no compilation yet), then run and print a summary."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    assembly = assemble(config, registry)
    console = Console(stderr=True)
    for reason in assembly.skipped:
        console.print(f"[yellow]warning:[/yellow] not evaluated: {reason}", soft_wrap=True, highlight=False)
    compilation_cache.enable(compilation_cache.cache_directory())
    out = Path(config.out) if config.out else rundir.default_run_dir(config.components.task, config.components.descriptor)
    run_dir = rundir.prepare_run_directory(out)
    # SIGTERM (a scheduler's kill) unwinds like Ctrl-C, so the archive is saved first.
    signal.signal(signal.SIGTERM, _interrupt)
    columns = (
        TextColumn("[bold]AURORA[/bold] {task.completed}/{task.total} it"), BarColumn(),
        TimeElapsedColumn(), TextColumn("eta"), TimeRemainingColumn(),
        TextColumn("archive {task.fields[size]}  l {task.fields[l]}  loss {task.fields[loss]}"),
    )
    with Progress(*columns, console=console) as progress:
        bar = progress.add_task("run", total=config.iterations, size=0, l="-", loss="-")

        def on_progress(record):
            loss = record.get("encoder_loss")
            progress.update(
                bar, completed=record["iteration"], size=record["archive_size"],
                l=f"{record['l']:.3g}", loss="-" if loss is None else f"{loss:.4f}",
            )

        try:
            report = run(config, assembly, run_dir, on_progress)
        except KeyboardInterrupt:
            console.print(f"interrupted: the archive so far is saved in {run_dir}")
            raise SystemExit(130) from None
    last = report.records[-1] if report.records else {}
    console.print(
        f"done in {report.wall_s:.0f} s: archive of {int(report.state.archive.size)} policies, "
        + ", ".join(f"{k} {v}" for k, v in last.items() if k.startswith("coverage/"))
        + f"; results in {run_dir}"
    )

"""``aurora run`` on a terminal: assemble, run with the reporters, stop cleanly."""

from __future__ import annotations

import signal
from pathlib import Path

from aurora_core import compilation_cache, rundir
from aurora_core.assembly import assemble, build_reporters
from aurora_core.config import RunConfig
from aurora_core.registry import Registry
from aurora_core.runner import run


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def run_from_terminal(config: RunConfig, registry: Registry) -> None:
    """Validate and assemble first (no compilation yet), then run; the progress bar and
    the summary are the ``progress`` reporter's."""
    from rich.console import Console

    assembly = assemble(config, registry)
    reporters = build_reporters(config, registry)
    console = Console(stderr=True)
    for reason in assembly.skipped:
        console.print(f"[yellow]warning:[/yellow] not evaluated: {reason}", soft_wrap=True, highlight=False)
    compilation_cache.enable(compilation_cache.cache_directory())
    out = Path(config.out) if config.out else rundir.default_run_dir(config.components.task, config.components.descriptor)
    run_dir = rundir.prepare_run_directory(out)
    # SIGTERM (a scheduler's kill) unwinds like Ctrl-C, so the reporters finish first.
    signal.signal(signal.SIGTERM, _interrupt)
    try:
        run(config, assembly, run_dir, reporters)
    except KeyboardInterrupt:
        console.print(f"interrupted: the archive so far is saved in {run_dir}")
        raise SystemExit(130) from None

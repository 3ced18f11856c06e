"""The AURORA run loop (not yet implemented: see issue 4)."""

from __future__ import annotations

from aurora_core.config import RunConfig
from aurora_core.registry import Registry


def run_from_cli(config: RunConfig, registry: Registry) -> None:
    """Report the validated, assembled components; the engine itself comes next."""
    from rich.console import Console

    console = Console()
    for key, name in vars(config.components).items():
        console.print(f"{key:>11}: {name}")
    console.print("components validated; the QD engine is not implemented yet, so nothing ran")

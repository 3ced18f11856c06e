"""The ``aurora`` command line. Commands stay thin: they parse, then call aurora_core.

Heavy modules (jax, brax, flax) are imported inside the commands that need them, so
``aurora --help`` and ``aurora plugins list`` stay fast.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from aurora_core.errors import AuroraError

app = typer.Typer(
    help="AURORA: unsupervised quality-diversity on a simulated hexapod.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
plugins_app = typer.Typer(help="Inspect the installed plugins.", no_args_is_help=True)
app.add_typer(plugins_app, name="plugins")


def fail(message: str) -> None:
    """Print a user error to stderr and exit with code 2, without a traceback."""
    typer.secho(f"error: {message}", fg=typer.colors.RED, err=True)
    raise typer.Exit(code=2)


def _load_registry():
    from aurora_core.registry import load_registry

    try:
        return load_registry()
    except AuroraError as error:
        fail(str(error))


@plugins_app.command("list")
def plugins_list(
    as_json: Annotated[bool, typer.Option("--json", help="Print the listing as JSON.")] = False,
) -> None:
    """List every installed component by kind, with its provider and summary."""
    from aurora_cli.listing import plugin_listing, render_plugin_table

    listing = plugin_listing(_load_registry())
    if as_json:
        typer.echo(json.dumps(listing, indent=2))
    else:
        render_plugin_table(listing)


Name = Optional[str]


@app.command()
def run(
    sim: Annotated[Name, typer.Option(help="Simulator name.")] = None,
    controller: Annotated[Name, typer.Option(help="Controller name.")] = None,
    task: Annotated[Name, typer.Option(help="Task whose fitness the container uses.")] = None,
    descriptor: Annotated[Name, typer.Option(help="Descriptor name: ae, mes, hc, ...")] = None,
    encoder: Annotated[Name, typer.Option(help="Encoder used by the ae descriptor.")] = None,
    container: Annotated[Name, typer.Option(help="Container name.")] = None,
    selector: Annotated[Name, typer.Option(help="Selector name.")] = None,
    variation: Annotated[Name, typer.Option(help="Variation operator name.")] = None,
    iterations: Annotated[Optional[int], typer.Option(help="QD iterations.")] = None,
    batch_size: Annotated[Optional[int], typer.Option(help="Offspring per iteration.")] = None,
    target_size: Annotated[Optional[int], typer.Option(help="Target container size N_C.")] = None,
    latent_dim: Annotated[Optional[int], typer.Option(help="Latent dimension of the encoder.")] = None,
    seed: Annotated[Optional[int], typer.Option(help="Random seed.")] = None,
    out: Annotated[Optional[Path], typer.Option(help="Run directory to write.")] = None,
    config: Annotated[Optional[Path], typer.Option(help="TOML file of run settings.")] = None,
    preset: Annotated[Name, typer.Option(help="quick (default) or paper.")] = None,
) -> None:
    """Run AURORA (or a baseline) with components chosen by name."""
    from aurora_core.config import read_config_file, resolve_config

    registry = _load_registry()
    names = dict(
        sim=sim, controller=controller, task=task, descriptor=descriptor, encoder=encoder,
        container=container, selector=selector, variation=variation,
    )
    flags = dict(
        iterations=iterations, batch_size=batch_size, target_size=target_size,
        latent_dim=latent_dim, seed=seed, out=None if out is None else str(out),
        components={k: v for k, v in names.items() if v is not None},
    )
    try:
        file_values = read_config_file(config) if config is not None else None
        resolved = resolve_config(preset, file_values, flags)
        from aurora_core.assembly import check_component_names

        check_component_names(resolved, registry)
        from aurora_cli.running import run_with_progress

        run_with_progress(resolved, registry)
    except AuroraError as error:
        fail(str(error))


@app.command()
def show(
    source: Annotated[Path, typer.Argument(help="A run directory, or a genotype .npy file.")],
    out: Annotated[Path, typer.Option(help="HTML file to write.")],
    index: Annotated[Optional[int], typer.Option(help="Which policy of the archive.")] = None,
    best: Annotated[bool, typer.Option("--best", help="The fittest policy for --task.")] = False,
    task: Annotated[Name, typer.Option(help="Task whose fitness --best uses (default: the run's).")] = None,
) -> None:
    """Render one policy's episode to an interactive HTML viewer (brax.io.html)."""
    from aurora_core.show import choose_genotype, render_policy

    try:
        if out.exists():
            raise AuroraError(f"{str(out)!r} already exists; choose another --out")
        if best and index is not None:
            raise AuroraError("give either --index or --best, not both")
        genotype, stored = choose_genotype(source, index, best, task)
        page = render_policy(genotype, stored, _load_registry())
    except AuroraError as error:
        fail(str(error))
    out.write_text(page)
    typer.echo(f"wrote {out}")


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":
    sys.exit(main())

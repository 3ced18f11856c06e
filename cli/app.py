"""The ``aurora`` command line: each command parses its arguments, resolves and checks
them (exit 2 with one line on a bad value), and hands the work to aurora_core or
aurora_studies; the longer terminal handling lives beside it (running.py, sweeping.py).

Heavy modules (jax, brax, flax) are imported inside the commands that need them, so
``aurora --help`` and ``aurora plugins list`` stay fast.
"""

from __future__ import annotations

import inspect
import json
import os
import re
import sys
from pathlib import Path
from typing import Annotated, NoReturn

import typer

from aurora_core.errors import AuroraError
from aurora_core.runs import compilation_cache  # no jax until a command enables it

app = typer.Typer(
    help="AURORA: unsupervised quality-diversity on a simulated hexapod.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
plugins_app = typer.Typer(help="Inspect the installed plugins.", no_args_is_help=True)
app.add_typer(plugins_app, name="plugins")


def _print_version(asked: bool) -> None:
    if asked:
        from importlib import metadata

        import aurora_core

        api = ".".join(map(str, aurora_core.PLUGIN_API_VERSION))
        typer.echo(f"aurora {metadata.version('aurora-qd')} (plugin API {api})")
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[
        bool, typer.Option("--version", callback=_print_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """AURORA: unsupervised quality-diversity on a simulated hexapod."""


def quiet_xla() -> None:
    """Hide XLA's C++ log lines unless AURORA_XLA_LOGS is set. Loading a program from
    the persistent compilation cache logs "Assume version compatibility" and, per
    program, an "E"-level line about CPU feature flags (+prefer-no-gather), which are
    harmless on the machine that compiled them but read as errors. Must run before jax
    is imported: XLA reads the level once. The level is set, not defaulted, because
    any parent process that imported jax (a test runner, a sweep) exported jax's
    own default of 1."""
    if not os.environ.get("AURORA_XLA_LOGS"):
        os.environ["TF_CPP_MIN_LOG_LEVEL"] = "3"


# A setting named in an error (aurora_core.errors.setting): `batch_size` is --batch-size here.
NAMED_SETTING = re.compile(r"`([a-z][a-z_]*)`")


def as_flags(message: str) -> str:
    """``message`` with each setting it names spelled as the flag that gives it."""
    return NAMED_SETTING.sub(lambda m: "-o" if m[1] == "options" else "--" + m[1].replace("_", "-"), message)


def fail(message: str) -> NoReturn:
    """Print a user error to stderr and exit with code 2, without a traceback; each
    setting it names is spelled as its flag."""
    typer.secho(f"error: {as_flags(message)}", fg=typer.colors.RED, err=True)
    raise typer.Exit(code=2)


def _load_registry():
    from aurora_core.host.registry import load_registry

    try:
        return load_registry()
    except AuroraError as error:
        fail(str(error))


@plugins_app.command("list")
def plugins_list(
    as_json: Annotated[bool, typer.Option("--json", help="Print the listing as JSON.")] = False,
) -> None:
    """List every installed component by kind, with its provider and summary, and the
    plugins that failed to load."""
    from aurora_cli.listing import plugin_listing, render_plugin_table

    listing = plugin_listing(_load_registry())
    if as_json:
        typer.echo(json.dumps(listing, indent=2))
    else:
        render_plugin_table(listing)


@plugins_app.command("show")
def plugins_show(
    kind: Annotated[str, typer.Argument(help="The kind: simulator, task, encoder, ...")],
    name: Annotated[str, typer.Argument(help="The component's name (PLUGIN:NAME for one of two).")],
    as_json: Annotated[bool, typer.Option("--json", help="Print it as JSON.")] = False,
) -> None:
    """Show one component: its provider and its options, with their types and defaults."""
    from aurora_cli.listing import component_details, render_component_details

    try:
        details = component_details(_load_registry(), kind, name)
    except AuroraError as error:
        fail(str(error))
    if as_json:
        typer.echo(json.dumps(details, indent=2, default=repr))
    else:
        render_component_details(details)


Name = str | None


def _with_component_flags(command):
    """Give ``command`` one ``--<key> NAME`` flag per kind of aurora_core.host.kinds.KINDS
    (``NAME,NAME`` for a kind a run uses several of), collected by its ``**components``."""
    from aurora_core.host.kinds import KINDS

    def help_of(kind):
        if kind.multiple:
            return f"The {kind.name}s, comma-separated: {kind.role} (default {','.join(kind.default)})."
        return f"The {kind.name}: {kind.role} (default {kind.default})."

    flags = [
        inspect.Parameter(
            kind.key,
            inspect.Parameter.POSITIONAL_OR_KEYWORD,
            default=None,
            annotation=Annotated[Name, typer.Option(f"--{kind.key}", help=help_of(kind), show_default=False)],
        )
        for kind in KINDS
    ]
    signature = inspect.signature(command, eval_str=True)
    rest = [p for p in signature.parameters.values() if p.kind is not inspect.Parameter.VAR_KEYWORD]
    command.__signature__ = signature.replace(parameters=flags + rest)
    return command


@app.command()
@_with_component_flags
def run(
    iterations: Annotated[
        int | None, typer.Option(help="QD iterations (default: the preset's, 100 quick, 15,000 paper).")
    ] = None,
    batch_size: Annotated[
        int | None, typer.Option(help="Offspring per iteration (default: 64 quick, 128 paper).")
    ] = None,
    target_size: Annotated[
        int | None,
        typer.Option(
            help="Target container size N_C (default: 1,000 quick; paper: the task's, 5,000 or 1,500 for nav)."
        ),
    ] = None,
    latent_dim: Annotated[int | None, typer.Option(help="Latent dimension of the encoder (default 10).")] = None,
    seed: Annotated[int | None, typer.Option(help="Random seed (default 0).")] = None,
    checkpoint_every: Annotated[
        int | None,
        typer.Option(
            help="Write a checkpoint at the first record at or after every K iterations (default 50); "
            "one is also written at the end and when the run is stopped."
        ),
    ] = None,
    out: Annotated[
        Path | None, typer.Option(help="Run directory to write (default: runs/<date>-<time>-<task>-<descriptor>).")
    ] = None,
    resume: Annotated[
        Path | None,
        typer.Option(
            help="Continue the run in this directory from its last checkpoint, with its own settings; "
            "only --iterations may grow (docs/resume.md)."
        ),
    ] = None,
    config: Annotated[Path | None, typer.Option(help="TOML file of run settings.")] = None,
    preset: Annotated[Name, typer.Option(help="quick (default) or paper.")] = None,
    samples: Annotated[
        int | None,
        typer.Option(
            help="Search under noise: evaluate each policy K times under --noise; the container sees the "
            "medians (default 1; docs/reevaluation.md)."
        ),
    ] = None,
    noise: Annotated[
        list[str] | None,
        typer.Option(help="NAME=SCALE: the noise of the search, as `aurora reevaluate --noise` (repeatable)."),
    ] = None,
    option: Annotated[
        list[str] | None,
        typer.Option(
            "-o",
            "--option",
            metavar="KIND.OPTION=VALUE",
            help="Set one component option, e.g. -o encoder.latent_dim=7 (repeatable; "
            "`aurora plugins show KIND NAME` lists them).",
        ),
    ] = None,
    **components: Name,
) -> None:
    """Run AURORA (or a baseline) with components chosen by name (PLUGIN:NAME picks one
    of two providers)."""
    quiet_xla()
    registry = _load_registry()
    try:
        resolved, checkpoint = resolve_run(
            registry,
            iterations=iterations,
            batch_size=batch_size,
            target_size=target_size,
            latent_dim=latent_dim,
            seed=seed,
            checkpoint_every=checkpoint_every,
            out=out,
            resume=resume,
            config=config,
            preset=preset,
            option=option,
            samples=samples,
            noise=noise,
            **components,
        )
        from aurora_cli.running import run_from_terminal

        run_from_terminal(resolved, registry, checkpoint)
    except AuroraError as error:
        fail(str(error))


def _comma_list(value: str) -> tuple[str, ...]:
    return tuple(part.strip() for part in value.split(",") if part.strip())


# The run's count flags and the least each takes: checked here, so that the error
# names the flag the user typed, not the configuration key behind it.
COUNT_FLAGS = {"iterations": 1, "batch_size": 1, "checkpoint_every": 1, "latent_dim": 1, "samples": 1, "target_size": 2}


def _check_counts(flags: dict) -> None:
    for key, least in COUNT_FLAGS.items():
        value = flags.get(key)
        if value is not None and value < least:
            kind = "a positive integer" if least == 1 else f"an integer of at least {least}"
            raise AuroraError(f"--{key.replace('_', '-')} must be {kind}, got {value}; pass {least} or more")


def resolve_run(
    registry,
    *,
    iterations,
    batch_size,
    target_size,
    latent_dim,
    seed,
    checkpoint_every,
    out,
    resume,
    config,
    preset,
    option,
    samples=None,
    noise=None,
    **components,
):
    """The configuration of ``aurora run`` with these parameters, and the checkpoint it
    resumes from (None for a new run); AuroraError for any bad value."""
    from aurora_core.assembly.building import check_qualified_options, check_run_settings, chosen_entries
    from aurora_core.assembly.config import parse_option_assignments, read_config_file, resolve_config
    from aurora_core.host.kinds import BY_KEY

    chosen = {
        key: _comma_list(value) if BY_KEY[key].multiple else value
        for key, value in components.items()
        if value is not None
    }
    flags = dict(
        iterations=iterations,
        batch_size=batch_size,
        target_size=target_size,
        latent_dim=latent_dim,
        seed=seed,
        checkpoint_every=checkpoint_every,
        samples=samples,
        noise=_noise_assignments(list(noise)) if noise else None,
        out=None if out is None else str(out),
        components=chosen,
        options=parse_option_assignments(option or []),
    )
    _check_counts(flags)
    checkpoint = None
    if resume is not None:
        if config is not None:
            raise AuroraError("give either --resume or --config: a resumed run keeps its own settings")
        from aurora_core.assembly.config import resolve_resumed
        from aurora_core.runs import checkpoint as checkpoints

        checkpoint = checkpoints.load(resume)
        resolved = resolve_resumed(
            checkpoint.config, f"checkpoint {str(checkpoint.path)!r}", {**flags, "preset": preset}, resume
        )
    else:
        file_values = read_config_file(config) if config is not None else None
        for layer in (file_values or {}, flags):
            sections = layer.get("options")
            if isinstance(sections, dict):
                check_qualified_options({k: v for k, v in sections.items() if isinstance(v, dict)}, registry)
        resolved = resolve_config(preset, file_values, flags)
    chosen_entries(resolved, registry)
    check_run_settings(resolved, registry)
    return resolved, checkpoint


@app.command(context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
def sweep(
    context: typer.Context,
    out: Annotated[Path, typer.Option(help="The sweep directory (docs/experiments.md).")],
    tasks: Annotated[str, typer.Option(help="Tasks, comma-separated; each run optimises one.")] = "nav,forw,roll",
    variants: Annotated[
        str,
        typer.Option(
            help="Variants, comma-separated: aurora (AE descriptor), mes, hc (the run's task's hand-coded "
            "BD), or any installed descriptor's name."
        ),
    ] = "aurora,mes,hc",
    containers: Annotated[
        str,
        typer.Option(
            help="Containers, comma-separated, each run with every variant: unstructured (AURORA's), "
            "grid (MAP-Elites), or any installed container's name."
        ),
    ] = "unstructured",
    seeds: Annotated[int, typer.Option(help="Replications per (task, variant, container): seeds 0 to N-1.")] = 3,
    executor: Annotated[str, typer.Option(help="local (this machine) or ray (a Ray cluster).")] = "local",
    jobs: Annotated[int, typer.Option(help="Runs at once with --executor local.")] = 1,
    address: Annotated[
        str | None,
        typer.Option(help="The Ray cluster's address with --executor ray (default: start a local Ray instance)."),
    ] = None,
    cpus_per_run: Annotated[float, typer.Option(help="CPUs Ray reserves for each run.")] = 1.0,
) -> None:
    """Run every task x variant x container x seed, each an `aurora run` with the options
    that follow (any `aurora run` option except --task, --descriptor, --container, --seed,
    --out and --resume).
    Rerun the same command to continue a stopped sweep: finished runs are skipped,
    stopped ones resumed."""
    quiet_xla()
    from aurora_studies.sweep import SweepSpec

    run_options = tuple(context.args)
    try:
        if seeds < 1:
            raise AuroraError(f"--seeds must be at least 1, got {seeds}")
        if executor not in ("local", "ray"):
            raise AuroraError(f"unknown executor {executor!r}; valid executors: local, ray")
        if executor == "local" and address is not None:
            raise AuroraError("--address is for --executor ray")
        from aurora_cli.sweeping import check_run_options, sweep_from_terminal

        check_run_options(run_options)
        spec = SweepSpec(
            _comma_list(tasks), _comma_list(variants), tuple(range(seeds)), run_options, _comma_list(containers)
        )

        sweep_from_terminal(
            spec, out, _load_registry(), executor, jobs=jobs, address=address, cpus_per_run=cpus_per_run
        )
    except AuroraError as error:
        fail(str(error))


def resolve_run_arguments(registry, arguments: list[str]):
    """``resolve_run`` for an ``aurora run`` command line."""
    from typer.core import TyperGroup

    group = typer.main.get_command(app)
    assert isinstance(group, TyperGroup), "the aurora app is a group of commands"
    try:
        context = group.commands["run"].make_context("aurora run", list(arguments))
    except Exception as error:
        format_message = getattr(error, "format_message", None)
        if format_message is None:  # not a usage error of Typer's click
            raise
        raise AuroraError(f"{format_message()} (in `aurora run {' '.join(arguments)}`)") from None
    return resolve_run(registry, **context.params)


@app.command()
def report(
    source: Annotated[Path, typer.Argument(help="A sweep directory, any directory of runs, or one run directory.")],
    out: Annotated[Path, typer.Option(help="Directory to write coverage.csv, the figures and summary.md in.")],
    compact_runs: Annotated[
        Path | None,
        typer.Option(
            help="New directory to write every reported run in, compacted: its records, re-evaluation summaries "
            "and each grid's filled cells, a few hundred kB a run, from which `aurora report` gives this report again."
        ),
    ] = None,
) -> None:
    """Coverage given minimum performance for every run in every task's grid (coverage.csv),
    the paper's two figures, and a summary table."""
    quiet_xla()
    from aurora_studies.report import write_report

    try:
        from aurora_core.runs import rundir

        rundir.check_writable_destination(out)
        if out.exists() and (not out.is_dir() or any(out.iterdir())):
            raise AuroraError(
                f"{str(out)!r} already exists and is not empty; choose a new --out "
                "so that no earlier report is overwritten"
            )
        if compact_runs is not None:
            rundir.check_writable_destination(compact_runs, "--compact-runs")
            if compact_runs.resolve().is_relative_to(source.resolve()):
                raise AuroraError(
                    f"--compact-runs {str(compact_runs)!r} is inside {str(source)!r}, where the next report "
                    "would read each run twice; choose a directory outside it"
                )
            if compact_runs.exists():
                raise AuroraError(
                    f"--compact-runs {str(compact_runs)!r} already exists; choose a new directory "
                    "so that no compact run is overwritten"
                )
        written, left_out = write_report(source, out, _load_registry(), compact_runs)
    except KeyboardInterrupt:
        typer.echo(f"interrupted: {out} is not written", err=True)
        raise SystemExit(130) from None
    except AuroraError as error:
        fail(str(error))
    except OSError as error:  # a full disk, a folder gone: not the user's input, so exit 1
        typer.secho(f"error: {out} is not written: {error}", fg=typer.colors.RED, err=True)
        raise SystemExit(1) from None
    for entry in left_out:
        typer.echo(f"not reported: {entry}", err=True)
    for path in written:
        typer.echo(f"wrote {path}")
    if compact_runs is not None:
        typer.echo(f"wrote the compact runs in {compact_runs}")


def _check_new_file(path: Path, flag: str) -> None:
    """An output file that can be written and overwrites nothing, checked before any work."""
    import os

    if path.exists():
        raise AuroraError(f"{flag} {str(path)!r} already exists; choose another {flag}")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise AuroraError(f"{flag} {str(path)!r}: the directory {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK):
        raise AuroraError(f"{flag} {str(path)!r}: the directory {str(parent)!r} is not writable")


@app.command()
def show(
    source: Annotated[Path, typer.Argument(help="A run directory, or a genotype .npy file.")],
    out: Annotated[
        Path | None, typer.Option(help="HTML file to write: the episode in an interactive 3-D viewer.")
    ] = None,
    png: Annotated[
        Path | None, typer.Option(help="PNG file to write: a filmstrip of the episode, 8 frames from a fixed camera.")
    ] = None,
    paths: Annotated[
        Path | None, typer.Option(help="PNG file to write: the torso paths of the chosen policies over --task's grid.")
    ] = None,
    index: Annotated[
        list[int] | None,
        typer.Option(help="Which policy of the archive; repeat it to draw several paths with --paths."),
    ] = None,
    best: Annotated[bool, typer.Option("--best", help="The fittest policy for --task.")] = False,
    task: Annotated[
        Name, typer.Option(help="Task whose fitness --best uses and whose grid --paths draws (default: the run's).")
    ] = None,
    sim: Annotated[
        Name,
        typer.Option(help="Render with this simulator of the same robot instead of the run's (brax for a mujoco run)."),
    ] = None,
) -> None:
    """Show one policy's episode: an interactive HTML viewer (--out), a filmstrip (--png),
    or the torso paths of several policies (--paths, with --index repeated)."""
    quiet_xla()
    from aurora_cli.running import leaving_on_signal
    from aurora_studies import show as showing

    compilation_cache.enable_configured()  # a second picture of a run compiles nothing again

    indices = list(index or [])
    try:
        if not source.exists():
            raise AuroraError(f"{str(source)!r} does not exist; give a run directory or a genotype .npy file")
        outputs = [(flag, path) for flag, path in (("--out", out), ("--png", png), ("--paths", paths)) if path]
        if not outputs:
            raise AuroraError("give --out PAGE.html, --png FILM.png or --paths PATHS.png (docs/cli.md)")
        for flag, path in outputs:
            _check_new_file(path, flag)
        if best and indices and not paths:
            raise AuroraError("give either --index or --best, not both")
        if len(indices) + best > 1 and (out or png):
            raise AuroraError("--out and --png show one policy: give one --index (several are for --paths)")
        genotypes, chosen, stored = showing.choose_genotypes(source, indices, best, task)
        registry = _load_registry()
        with leaving_on_signal("interrupted: nothing is written"):
            page = showing.render_policy(genotypes[0], stored, registry, sim) if out else None
            components = showing.episode_components(stored, registry, sim) if (png or paths) else None
            shapes = showing.episode_shapes(components, genotypes[0]) if png and components else None
            drawn = showing.episode_paths(components, genotypes) if paths and components else None
    except AuroraError as error:
        fail(str(error))
    from aurora_studies import pictures

    label = f"{source.name}" + (f", policy {chosen[0]}" if len(chosen) == 1 else "")
    if out and page is not None:
        out.write_text(page)
        typer.echo(f"wrote {out}")
    if png and shapes is not None:
        pictures.filmstrip(shapes, png, title=label)
        typer.echo(f"wrote {png}")
        for line in showing.replay_fitness_lines(shapes, stored, chosen[0], source, registry):
            typer.echo(line)
    if paths and drawn is not None:
        grid = showing.path_grid(stored, registry, task)
        pictures.ground_paths(drawn, [f"policy {i}" for i in chosen], grid, paths, title=source.name)
        typer.echo(f"wrote {paths}")


@app.command()
def explore(
    source: Annotated[Path, typer.Argument(help="A run directory, or a sweep (any directory of runs).")],
    out: Annotated[Path, typer.Option(help="HTML file to write: one self-contained, offline page.")],
    sim: Annotated[
        Name,
        typer.Option(
            help="Replay the episodes with this simulator of the same robot instead of each run's own "
            "(a cross-simulator replay, labelled as such on the page)."
        ),
    ] = None,
    limit: Annotated[
        int, typer.Option(help="Episodes kept per container; a larger one keeps the best of each cell of every grid.")
    ] = 1500,
) -> None:
    """One offline page of every container of SOURCE in every task's grid: click a cell to
    play its best policy in a 3-D view, with its numbers and the command that shows it
    again (docs/explore.md)."""
    quiet_xla()
    from aurora_cli.running import leaving_on_signal
    from aurora_studies.explore import write_explorer

    compilation_cache.enable_configured()  # a second page of a run compiles nothing again

    try:
        _check_new_file(out, "--out")
        with leaving_on_signal(f"interrupted: {out} is not written"):
            data = write_explorer(source, out, _load_registry(), sim, limit)
    except AuroraError as error:
        fail(str(error))
    kept = sum(len(c["episodes"]) for c in data["containers"])
    typer.echo(
        f"wrote {out}: {len(data['containers'])} container(s), {kept} episodes, {out.stat().st_size / 1e6:.1f} MB"
    )


def _noise_assignments(values: list[str]) -> dict[str, float]:
    scales: dict[str, float] = {}
    for value in values:
        name, equals, scale = value.partition("=")
        try:
            scales[name.strip()] = float(scale)
        except ValueError:
            raise AuroraError(
                f"--noise {value!r} is not NAME=SCALE with a number for SCALE (for example --noise genotype=1e-7)"
            ) from None
        if not equals or not name.strip():
            raise AuroraError(f"--noise {value!r} is not NAME=SCALE (for example --noise genotype=1e-7)")
    return scales


@app.command()
def reevaluate(
    run_dir: Annotated[Path, typer.Argument(help="A run directory.")],
    samples: Annotated[int, typer.Option(help="Runs of each member, under --noise.")] = 1,
    noise: Annotated[
        list[str] | None,
        typer.Option(
            help="NAME=SCALE: Gaussian noise of standard deviation SCALE on genotype, actions or the "
            "simulator's own (initial_joint_angles on the hexapods); repeat it to combine."
        ),
    ] = None,
    batch_size: Annotated[
        int | None, typer.Option(help="Members evaluated at once (default: the run's batch).")
    ] = None,
    limit: Annotated[int | None, typer.Option(help="Re-evaluate only the first LIMIT members.")] = None,
    seed: Annotated[int, typer.Option(help="Seed of the noise.")] = 0,
) -> None:
    """Run a container's members again with the run's own components. With no --noise, each
    must give back its fitness, task descriptors and features bit for bit: the command says
    how many do per task, and exits 1 when any does not. With --noise and --samples K, each
    member runs K times, and the command gives per task the share of samples that stay in
    their cell and the corrected coverage (docs/reevaluation.md). Both are written into
    RUN_DIR/reevaluations/."""
    quiet_xla()
    from aurora_cli.running import leaving_on_signal
    from aurora_core.runs.reevaluation import reevaluate_run

    compilation_cache.enable_configured()  # the run's own evaluation program, compiled by the run

    try:
        with leaving_on_signal("interrupted: nothing of this re-evaluation is written"):
            summary = reevaluate_run(
                run_dir, _load_registry(), _noise_assignments(list(noise or [])), samples, batch_size, limit, seed
            )
    except AuroraError as error:
        fail(str(error))
    members, batch = summary["members"], summary["batch_size"]
    if "exact" in summary:
        typer.echo(f"{members} members re-evaluated exactly, {batch} at a time:")
        for task, parts in summary["tasks"].items():
            typer.echo(
                f"  {task}: fitness {parts['fitness']['identical']} of {members} identical "
                f"(largest difference {parts['fitness']['largest_difference']:.3g}), task descriptor "
                f"{parts['task_descriptor']['identical']} of {members} "
                f"(largest {parts['task_descriptor']['largest_difference']:.3g})"
            )
        features = summary["features"]
        typer.echo(
            f"  features: {features['identical']} of {members} identical "
            f"(largest difference {features['largest_difference']:.3g})"
        )
        if not summary["exact"]:
            typer.echo(
                "not every member reproduced: the run's simulator is deterministic, so this is a fault "
                "(docs/reevaluation.md)",
                err=True,
            )
            raise typer.Exit(code=1)
        return
    scales = ", ".join(f"{name}={scale:g}" for name, scale in summary["perturbation"].items())
    typer.echo(f"{members} members re-evaluated {summary['samples']} times each under {scales}:")
    for task, part in summary["tasks"].items():
        typer.echo(
            f"  {task}: mean stay {part['mean_stay']:.2f}; coverage {part['total']}, corrected "
            f"{part['corrected_total']}, reproducible cells {part['reproducible_total']}"
        )
        for name, value in part.get("summaries", {}).items():
            typer.echo(f"    {name.replace('_', ' ')}: {value}, corrected {part['corrected_summaries'][name]}")


def reflowed(text: str) -> str:
    """A docstring as paragraphs: its line breaks, kept as they are by Typer's help, joined,
    so that the terminal wraps each paragraph at its own width."""
    import inspect

    paragraphs = inspect.cleandoc(text).split("\n\n")
    return "\n\n".join(" ".join(paragraph.split()) for paragraph in paragraphs)


for _typer_app in (app, plugins_app):
    for _command in _typer_app.registered_commands:
        if _command.help is None and _command.callback is not None and _command.callback.__doc__:
            _command.help = reflowed(_command.callback.__doc__)


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":
    sys.exit(main())

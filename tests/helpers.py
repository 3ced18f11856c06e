"""What several test modules share: the tiny run configuration, the console script in a
subprocess, a tiny run on one and two devices, the check of an exact replay, the
browser check and the mark of fixtures that make a test slow. Test
modules import these from here; conftest.py holds only fixtures and hooks."""

import contextlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

# mujoco compiles in seconds where brax takes a minute; the CLI tests cover brax runs.
TINY = {
    "iterations": 20,
    "batch_size": 8,
    "log_every": 5,
    "target_size": 20,
    "components": {"sim": "mujoco"},
    "options": {"sim": {"episode_steps": 10}, "encoder": {"max_epochs": 3}},
}

# The functions of the fixtures made with ``slow_fixture``: conftest.py marks every test
# that uses one (directly or through another) with pyproject.toml's `slow` marker, so
# that `-m "not slow"` skips them all. Functions, not names: a test's own argument or
# fixture that shares a slow fixture's name (``page``) is not slow. Tests that run the
# engine themselves carry the mark.
SLOW_FIXTURES: set[Callable] = set()


def slow_fixture(*args, **kwargs):
    """``pytest.fixture`` for a fixture that compiles a full-size rollout or runs the
    engine end to end: every test that uses it is marked slow."""

    def decorate(function):
        SLOW_FIXTURES.add(function)
        return pytest.fixture(*args, **kwargs)(function)

    return decorate


def uses_a_slow_fixture(item: pytest.Item) -> bool:
    """Whether the test ``item`` uses a slow fixture, directly or through another
    fixture: the fixture definitions it resolved, matched by function."""
    definitions = getattr(item, "_fixtureinfo", None)
    if definitions is None:
        return False
    return any(defs and defs[-1].func in SLOW_FIXTURES for defs in definitions.name2fixturedefs.values())


def tiny_run(registry, out, **overrides):
    """A run of the TINY configuration (with ``overrides``) written to ``out``."""
    from aurora_core.assembly.building import assemble, build_reporters
    from aurora_core.assembly.config import resolve_config
    from aurora_core.runs import rundir
    from aurora_core.runs.runner import run

    config = resolve_config(None, TINY, overrides)
    return run(config, assemble(config, registry), rundir.prepare_run_directory(out), build_reporters(config, registry))


TINY_RUN = [
    "--sim",
    "mujoco",
    "--iterations",
    "12",
    "--batch-size",
    "8",
    "--target-size",
    "20",
    "--checkpoint-every",
    "2",
    "-o",
    "sim.episode_steps=10",
    "-o",
    "encoder.max_epochs=2",
]


def tiny_run_for(iterations: int) -> list[str]:
    """TINY_RUN's flags with ``iterations`` instead of its 12."""
    at = TINY_RUN.index("--iterations")
    return [*TINY_RUN[: at + 1], str(iterations), *TINY_RUN[at + 2 :]]


# test_run's runs, and the suite's one brax run (tests.conftest's tiny_brax_run).
TINY_TOML = """
iterations = 12
batch_size = 8
log_every = 5
target_size = 20
[options.sim]
episode_steps = 10
[options.encoder]
max_epochs = 2
"""


TINY_SWEEP = ["--tasks", "roll,nav", "--variants", "aurora,hc", "--seeds", "1"]


def sweep_in_this_process(out: Path, tasks: str, variants: str, seeds: int, run_options: list[str]) -> Path:
    """The sweep directory ``aurora sweep --out OUT --tasks TASKS --variants VARIANTS
    --seeds SEEDS RUN_OPTIONS`` makes, its runs made one after another in this process
    through `aurora run` with the arguments the sweep gives each
    (aurora_cli.sweeping.fresh_arguments). The seeds of one task and variant then share
    their compiled programs: the three-seed study's 18 tiny runs and its report took
    62.5 s so, against 145.6 s as the sweep's processes (2026-12-23). The sweep's own
    processes are tested with ``tiny_sweep`` and in tests/studies/test_sweep_command.py."""
    from typer.testing import CliRunner

    from aurora_cli.app import app
    from aurora_cli.sweeping import fresh_arguments
    from aurora_studies import sweep

    spec = sweep.SweepSpec(tuple(tasks.split(",")), tuple(variants.split(",")), tuple(range(seeds)), tuple(run_options))
    sweep.open_sweep(out, spec)
    for run in spec.runs:
        arguments = ["run", *fresh_arguments(run, spec.run_options), "--out", str(sweep.run_directory(out, run))]
        result = CliRunner().invoke(app, arguments)
        assert result.exit_code == 0, f"aurora {' '.join(arguments)}: {result.output[-3000:]}"
    return out


DEVICE_RUN = Path(__file__).parent / "core" / "algorithm" / "device_run.py"


def runs_on_one_and_two_devices(
    simulator: str, descriptor: str, episode_steps: int, folder: Path, model: str | None = None
) -> dict[int, Path]:
    """The same tiny run (tests/core/algorithm/device_run.py) on 1 and on 2 forced CPU
    devices, in ``folder`` (of the robot in the MJCF file ``model``, when one is given):
    each run's directory by its device count. The two go at the same time (each
    compiles for most of its life, and the machine has 2 cores): the two-device run in a
    subprocess, the one-device run in this process, whose later replays of it then reuse
    its programs."""
    from tests.core.algorithm.device_run import device_run

    run_dirs = {devices: folder / f"devices-{devices}" for devices in (1, 2)}
    two = subprocess.Popen(
        [
            sys.executable,
            str(DEVICE_RUN),
            simulator,
            descriptor,
            str(episode_steps),
            str(run_dirs[2]),
            *([model] if model else []),
        ],
        env={**os.environ, "XLA_FLAGS": "--xla_force_host_platform_device_count=2"},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert device_run(simulator, descriptor, episode_steps, run_dirs[1], model) == 1
    finally:
        stdout, stderr = two.communicate(timeout=600)
    assert two.returncode == 0, stderr[-3000:]
    assert "devices 2" in stdout
    return run_dirs


# Both hexapod simulators record float32 (mujoco's float64 physics is cast) and a bool
# valid flag, so that their archives and tasks are interchangeable.
HEXAPOD_RECORD_DTYPES = {
    "observation": "float32",
    "valid": "bool",
    **{
        f"extras/{name}": "float32"
        for name in ("joint_angles", "joint_velocities", "torso_position", "torso_quaternion", "torso_euler")
    },
    "extras/foot_contact": "bool",
}


# The hexapod's 18 joints by kind: hip, knee and ankle of each leg in turn.
HIPS, KNEES, ANKLES = slice(0, None, 3), slice(1, None, 3), slice(2, None, 3)


def assert_within_the_original_amplitudes(joint_angles) -> None:
    """Joint angles [..., 18] of a hexapod run at ``amplitudes="original"`` (pi/8 at the
    hips, pi/4 at the knees): the servo tracks its target with a small lag and
    overshoot, never past it by much."""
    import numpy as np

    angles = np.abs(np.asarray(joint_angles))
    assert angles[..., HIPS].max() < math.pi / 8 + 0.05
    assert angles[..., KNEES].max() < math.pi / 4 + 0.05


def record_dtypes(rollout) -> dict[str, str]:
    """A rollout's dtypes by field (``extras/NAME`` for each extra)."""
    return {
        "observation": str(rollout.observation.dtype),
        "valid": str(rollout.valid.dtype),
        **{f"extras/{name}": str(leaf.dtype) for name, leaf in rollout.extras.items()},
    }


def assert_exact_replay(summary) -> None:
    """A re-evaluation's summary (aurora_core.runs.reevaluation) in which every member gave
    back its fitness, task descriptors and features bit for bit."""
    members = summary["members"]
    for task, parts in summary["tasks"].items():
        for part, agreement in parts.items():
            assert agreement["identical"] == members, (task, part, agreement)
    assert summary["features"]["identical"] == members
    assert summary["exact"]


# A plugin's CI often runs with warnings as errors: the examples' tests run aurora so.
WARNINGS_AS_ERRORS = ("-W", "error")


def aurora_command(*args: str, warnings_as_errors: bool = False) -> list[str]:
    """The command line of the console script, ``aurora ARGS``, as this environment's
    python runs it (under ``python -W error`` with ``warnings_as_errors``): for the tests
    that start it with ``subprocess.Popen``."""
    strict = WARNINGS_AS_ERRORS if warnings_as_errors else ()
    return [sys.executable, *strict, "-m", "aurora_cli.app", *args]


def aurora(*args, timeout=600, warnings_as_errors=False, **kwargs):
    """The console script, ``aurora ARGS``, in a subprocess (under ``python -W error``
    with ``warnings_as_errors``); its CompletedProcess."""
    return subprocess.run(
        aurora_command(*args, warnings_as_errors=warnings_as_errors),
        capture_output=True,
        text=True,
        timeout=timeout,
        **kwargs,
    )


# Chromium's flags for a WebGL page in a headless test: software rendering (SwiftShader),
# and nothing fetched or synced in the background.
CHROMIUM_WEBGL_FLAGS = (
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)


def chromium():
    """The system's Chromium, or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def require_browser(playwright=False):
    """Skip without Chromium (and, with ``playwright``, its Python driver), except in CI
    (``CI`` set), where .ci/run installs both: there a missing one fails the test."""
    reason = None
    if playwright:
        try:
            import playwright.sync_api  # noqa: F401
        except ImportError:
            reason = "the playwright package is not installed (pip install -e '.[test]')"
    if reason is None and chromium() is None:
        reason = "no Chromium installed (Debian: apt-get install chromium; .ci/run installs it)"
    if reason is None:
        return
    if os.environ.get("CI"):
        pytest.fail(f"CI is set but {reason}")
    pytest.skip(reason)


def found(pattern: str, text: str, flags: int = 0) -> str:
    """The first group of ``pattern``'s first match in ``text``; fails the test when none."""
    match = re.search(pattern, text, flags)
    assert match is not None, f"no match of {pattern!r}"
    return match.group(1)


def evaluations(count, valid: bool | list[bool] = True):
    """An Evaluation of ``count`` individuals with 2 x 3 observations and one task "t";
    ``valid`` is one flag for all or one per individual."""
    import jax.numpy as jnp

    from aurora_core.records import Evaluation

    return Evaluation(
        observation=jnp.zeros((count, 2, 3)),
        task_fitness={"t": jnp.zeros(count)},
        task_descriptor={"t": jnp.zeros((count, 2))},
        valid=jnp.full(count, valid) if isinstance(valid, bool) else jnp.asarray(valid),
    )


def reported(sweep, out, table):
    """`aurora report SWEEP --out OUT`, and the rows of its CSV ``table``."""
    import csv

    result = aurora("report", str(sweep), "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    with open(out / table) as handle:
        return out, list(csv.DictReader(handle))


def planted_paper_run(folder: Path, task: str, descriptor: str, iterations: int, records: list[dict]) -> Path:
    """A paper-budget run of seed 0 as the docs' tables read one, ``folder``/TASK-VARIANT-0:
    config.json (its task, descriptor and planned ``iterations``) and ``records``, each
    given its iteration (its index) and evaluations (256, then 128 more an iteration)."""
    variant = {"ae": "aurora"}.get(descriptor, descriptor)
    run = folder / f"{task}-{variant}-0"
    run.mkdir(parents=True)
    components = {"task": {"name": task}, "descriptor": {"name": descriptor}}
    (run / "config.json").write_text(json.dumps({"components": components, "seed": 0, "iterations": iterations}))
    lines = [
        json.dumps({"iteration": iteration, "evaluations": 256 + 128 * iteration, **record})
        for iteration, record in enumerate(records)
    ]
    (run / "metrics.jsonl").write_text("".join(line + "\n" for line in lines))
    return run


def planted_paper_run_and_long_study(tmp_path, long_coverage):
    """A paper-budget AURORA-roll run of 3 records, and a long study whose seed-0 run
    shares its first two, with the roll coverages given; HC-nav has study seeds only.
    Returns ``PAPER_FOLDER#STUDY``, as the docs' ``budgets`` table names them."""
    records = []
    for iteration, coverage in ((0, 10), (1, 20), (2, 30)):
        record = {"archive_size": 100 + iteration, "coverage/roll": coverage, "qd_score/roll": 1.5}
        record |= {"best_fitness/roll": 0.0, "mean_fitness/roll": -1.0}
        records.append(record | {"summary/roll/half_rolls": 3, "summary/roll/half_roll_cells": 2})
    planted_paper_run(tmp_path / "paper", "roll", "ae", 3, records)
    study = tmp_path / "long"
    study.mkdir()
    rows = [
        "container,seed,run_dir,iteration,evaluations,archive_size,grid,coverage,qd_score,best_fitness,mean_fitness,summaries"
    ]
    for iteration, coverage in enumerate(long_coverage):
        rows.append(
            f"aurora-roll,0,r,{iteration},{256 + 128 * iteration},{100 + iteration},roll,{coverage},1.5,0.0,-1.0,"
            "half_rolls=3;half_roll_cells=2"
        )
    for seed, (coverage, half_rolls) in enumerate(((40, 1), (50, 2), (90, 9))):
        rows.append(f"hc-nav,{seed},h{seed},1,384,50,roll,{coverage},1,0,-1,half_rolls={half_rolls};half_roll_cells=1")
    (study / "records.csv").write_text("\n".join(rows) + "\n")
    return tmp_path / "paper#long"


def assert_readings_from_files_are_the_reported(coverage, rows) -> int:
    """The readings ``readings_from_files`` computes from coverage.csv and the other
    claim cells of claims.csv ``rows`` equal the report's own reading rows, in order:
    names, per-seed values, p, Holm p and reading. Returns how many were compared."""
    # Here, not at the top: every test module imports this one, few need the studies.
    from aurora_studies.claims import CURVE_READINGS, EQUIVALENCE, readings_from_files

    readings = (*CURVE_READINGS, EQUIVALENCE)
    reported = [row for row in rows if row["claim"] in readings]
    from_files = readings_from_files(coverage, [row for row in rows if row["claim"] not in readings])
    for test, row in zip(from_files, reported, strict=True):
        assert (str(test.claim), test.quantity, test.first, test.second) == (
            row["claim"],
            row["quantity"],
            row["first"],
            row["second"],
        )
        assert ";".join(repr(v) for v in test.first_values) == row["first_values"]
        assert ";".join(repr(v) for v in test.second_values) == row["second_values"]
        assert (repr(test.p), repr(test.p_holm), test.reading) == (row["p"], row["p_holm"], row["reading"])
    return len(reported)


def signal_self(number: int) -> None:
    """Send this process ``number`` and give its handler the time to run: Python runs a
    signal's handler between two bytecodes of the main thread."""
    os.kill(os.getpid(), number)
    time.sleep(0.05)


def children_of(pid: int) -> list[int]:
    """The live processes whose parent is ``pid``, from /proc."""
    children = []
    for entry in Path("/proc").iterdir():
        with contextlib.suppress(OSError, ValueError, IndexError):
            # After the command's parentheses: the state, then the parent's pid.
            state, parent = (entry / "stat").read_text().rpartition(")")[2].split()[:2]
            if int(parent) == pid and state != "Z":
                children.append(int(entry.name))
    return children

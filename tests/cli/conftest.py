"""A tiny sweep, run once per session through the console script: the sweep, report
and Ray tests read it."""

import subprocess
import sys

import pytest

TINY_RUN = ["--sim", "mujoco", "--iterations", "12", "--batch-size", "8", "--target-size", "20",
            "--checkpoint-every", "2", "-o", "sim.episode_steps=10", "-o", "encoder.max_epochs=2"]
TINY_SWEEP = ["--tasks", "roll,nav", "--variants", "aurora,hc", "--seeds", "1"]


def aurora(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", "aurora_cli.app", *args], capture_output=True,
                          text=True, timeout=600, **kwargs)


@pytest.fixture(scope="session")
def tiny_sweep(tmp_path_factory):
    """4 runs (roll and nav; AURORA and HC; one seed), two at a time."""
    out = tmp_path_factory.mktemp("sweep") / "tiny"
    result = aurora("sweep", "--out", str(out), *TINY_SWEEP, "--jobs", "2", *TINY_RUN)
    assert result.returncode == 0, result.stderr[-3000:]
    return out


THREE_SEED_SWEEP = ["--tasks", "roll,nav", "--variants", "aurora,mes,hc", "--seeds", "3"]


@pytest.fixture(scope="session")
def three_seed_sweep(tmp_path_factory):
    """18 very short runs (roll and nav; AURORA, MeS and HC; seeds 0-2): a study small
    enough for CI, with every claim's cells and three seeds to test them on."""
    out = tmp_path_factory.mktemp("sweep") / "three-seeds"
    short = [*TINY_RUN[:TINY_RUN.index("--iterations")], "--iterations", "3",
             *TINY_RUN[TINY_RUN.index("--iterations") + 2:]]
    result = aurora("sweep", "--out", str(out), *THREE_SEED_SWEEP, "--jobs", "2", *short)
    assert result.returncode == 0, result.stderr[-3000:]
    return out


def reported(sweep, out, table):
    """`aurora report SWEEP --out OUT`, and the rows of its CSV ``table``."""
    import csv

    result = aurora("report", str(sweep), "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    with open(out / table) as handle:
        return out, list(csv.DictReader(handle))

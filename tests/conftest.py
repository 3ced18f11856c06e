"""Fixtures shared across the suite. Each distinct jitted function compiles once per session."""

import os
import shutil
import signal
from collections.abc import Callable
from pathlib import Path

import jax
import pytest
from filelock import FileLock

from aurora_core.host.registry import load_registry
from aurora_core.runs import compilation_cache as aurora_compilation_cache
from aurora_core.testing import check_simulator
from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.hexapod.model import HexapodEpisode
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod
from tests.helpers import (
    TINY_RUN,
    TINY_SWEEP,
    TINY_TOML,
    aurora,
    aurora_command,
    slow_fixture,
    sweep_in_this_process,
    tiny_run,
    tiny_run_for,
    uses_a_slow_fixture,
)


def pytest_collection_modifyitems(items):
    for item in items:
        if uses_a_slow_fixture(item):
            item.add_marker(pytest.mark.slow)


def session_root(tmp_path_factory) -> Path:
    """The folder every xdist worker of this test session sees (each worker's own
    basetemp is a folder inside it); the basetemp itself without workers."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def made_once(tmp_path_factory, name: str, make: Callable[[Path], None]) -> Path:
    """The folder ``name``, made by ``make`` once per test session, by whichever worker
    asks first; the others wait for it and read the same folder. Tests must not write
    into it (copy it first)."""
    root = session_root(tmp_path_factory)
    folder, made = root / name, root / f"{name}.made"
    with FileLock(str(root / f"{name}.lock")):
        if not made.exists():
            shutil.rmtree(folder, ignore_errors=True)
            make(folder)
            made.touch()
    return folder


@pytest.fixture
def signal_handlers():
    """Put back the SIGINT and SIGTERM handlers that a command's StopOnSignal replaces."""
    saved = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    yield
    for number, handler in saved.items():
        signal.signal(number, handler)


@pytest.fixture(scope="session", autouse=True)
def compilation_cache(tmp_path_factory):
    """The suite's ``aurora run`` subprocesses, and the tests in this process, cache
    compiled programs here, not in the user's cache directory: one directory for the
    session's every xdist worker, so that a program one worker compiled is the other's."""
    directory = session_root(tmp_path_factory) / "jax-compilation-cache"
    directory.mkdir(exist_ok=True)
    os.environ["AURORA_COMPILATION_CACHE"] = str(directory)
    # The tests' own programs too: many tests compile the same rollout again.
    aurora_compilation_cache.enable(directory)
    return directory


@slow_fixture(scope="session")
def batched_mlp_rollout():
    """A jitted batch-128, full-episode MLP rollout: what deadlocked jaxlib 0.10 (docs/hang.md).

    Shorter episodes hang less often (10 steps did not, here), so keep the full 150.
    """
    controller, simulator = MLPController.sized_for(HexapodEpisode()), BraxHexapod()
    return jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))


@pytest.fixture(scope="session")
def random_genotypes():
    return jax.random.uniform(jax.random.PRNGKey(0), (128, MLPController.sized_for(HexapodEpisode()).genotype_size))


@slow_fixture(scope="session")
def random_policy_rollout(batched_mlp_rollout, random_genotypes):
    """Real hexapod rollouts of 128 random MLP policies on brax."""
    return jax.block_until_ready(batched_mlp_rollout(random_genotypes))


@slow_fixture(scope="session")
def random_policy_episodes(random_genotypes):
    """The same 128 random policies' full episodes on MuJoCo's C library, one thread: the
    tests of a task or an encoder on real hexapod episodes need no brax, whose
    batch-128 rollout takes 25 to 45 s to trace and compile here."""
    simulator = MujocoHexapod(threads=1)
    controller = MLPController.sized_for(simulator)
    return jax.block_until_ready(
        jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))(random_genotypes)
    )


@pytest.fixture(scope="session")
def short_rollout():
    """Real 20-step mujoco rollouts of 8 random MLP policies (compile in seconds), which
    pass the conformance kit's simulator check on the way."""
    genotypes = jax.random.uniform(jax.random.PRNGKey(3), (8, MLPController.sized_for(HexapodEpisode()).genotype_size))
    return check_simulator(MujocoHexapod(episode_steps=20), MLPController.sized_for(HexapodEpisode()), genotypes)


@pytest.fixture(scope="session")
def registry():
    return load_registry()


@slow_fixture(scope="session")
def tiny_ae_run(registry, tmp_path_factory):
    return tiny_run(registry, tmp_path_factory.mktemp("runs") / "ae")


@slow_fixture(scope="session")
def tiny_brax_run(tmp_path_factory):
    """The README's main job on brax (AURORA on roll), tiny, through the console script,
    with its stdout and stderr beside it (run.stdout, run.stderr): the suite's one brax
    run, made once for all workers, since brax compiles for about a minute."""

    def make(folder: Path) -> None:
        import subprocess

        folder.mkdir(parents=True)
        (folder / "tiny.toml").write_text(TINY_TOML)
        command = aurora_command(
            *("run", "--config", str(folder / "tiny.toml"), "--sim", "brax", "--descriptor", "ae", "--task", "roll"),
            *("--out", str(folder / "run")),
        )
        with open(folder / "run.stdout", "w") as stdout, open(folder / "run.stderr", "w") as stderr:
            returncode = subprocess.run(command, stdout=stdout, stderr=stderr, text=True, timeout=900).returncode
        assert returncode == 0, (folder / "run.stderr").read_text()[-3000:]

    return made_once(tmp_path_factory, "tiny-brax-run", make) / "run"


@slow_fixture(scope="session")
def tiny_sweep(tmp_path_factory):
    """4 runs (roll and nav; AURORA and HC; one seed), two at a time, through the console
    script: the sweep, report and Ray tests read it (made once for all workers)."""

    def make(out: Path) -> None:
        result = aurora("sweep", "--out", str(out), *TINY_SWEEP, "--jobs", "2", *TINY_RUN)
        assert result.returncode == 0, result.stderr[-3000:]

    return made_once(tmp_path_factory, "tiny-sweep", make)


@slow_fixture(scope="session")
def reevaluated_tiny_sweep(tiny_sweep, registry, tmp_path_factory):
    """tiny_sweep with every run but roll-hc-0 re-evaluated twice under genotype noise
    1e-3 (made once for all workers; copy it before writing in it). roll-hc-0 stays
    raw, so that a claim it decides leaves the corrected and the raw reading alike."""

    def make(out: Path) -> None:
        from aurora_core.runs.reevaluation import reevaluate_run

        shutil.copytree(tiny_sweep, out)
        for run_dir in sorted((out / "runs").iterdir()):
            if run_dir.name != "roll-hc-0":
                reevaluate_run(run_dir, registry, {"genotype": 1e-3}, samples=2)

    return made_once(tmp_path_factory, "reevaluated-tiny-sweep", make)


@slow_fixture(scope="session")
def three_seed_sweep(tmp_path_factory):
    """18 very short runs (roll and nav; AURORA, MeS and HC; seeds 0-2): a study small
    enough for CI, with every claim's cells and three seeds to test them on."""
    out = tmp_path_factory.mktemp("sweep") / "three-seeds"
    return sweep_in_this_process(out, "roll,nav", "aurora,mes,hc", 3, tiny_run_for(3))

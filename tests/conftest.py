"""Fixtures shared across the suite. Each distinct jitted function compiles once per session."""

import os

import jax
import pytest

from aurora_core.assembly import assemble, build_reporters
from aurora_core.assembly.config import resolve_config
from aurora_core.host.registry import load_registry
from aurora_core.runs import rundir
from aurora_core.runs.runner import run
from aurora_core.testing import check_simulator
from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.hexapod.model import HexapodEpisode
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod


# Fixtures that compile a full-size rollout or run the engine end to end: pyproject.toml's
# `slow` marker, applied to every test that uses one (directly or through another), so that
# `-m "not slow"` skips them all. Tests that run the engine themselves carry the mark.
SLOW_FIXTURES = {
    "batched_mlp_rollout", "random_policy_rollout", "tiny_ae_run", "sampling_run", "tiny_sweep", "uninterrupted_run",
    "scripted_rollouts", "upside_down_rollout", "page", "two_containers", "explorer_page",
}


def pytest_collection_modifyitems(items):
    for item in items:
        if SLOW_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session", autouse=True)
def compilation_cache(tmp_path_factory):
    """The suite's ``aurora run`` subprocesses cache compiled programs here, not in the
    user's cache directory."""
    directory = tmp_path_factory.mktemp("jax-compilation-cache")
    os.environ["AURORA_COMPILATION_CACHE"] = str(directory)
    return directory


@pytest.fixture(scope="session")
def batched_mlp_rollout():
    """A jitted batch-128, full-episode MLP rollout: what deadlocked jaxlib 0.10 (docs/hang.md).

    Shorter episodes hang less often (10 steps did not, here), so keep the full 150.
    """
    controller, simulator = MLPController.sized_for(HexapodEpisode()), BraxHexapod()
    return jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))


@pytest.fixture(scope="session")
def random_genotypes():
    return jax.random.uniform(jax.random.PRNGKey(0), (128, MLPController.sized_for(HexapodEpisode()).genotype_size))


@pytest.fixture(scope="session")
def random_policy_rollout(batched_mlp_rollout, random_genotypes):
    """Real hexapod rollouts of 128 random MLP policies."""
    return jax.block_until_ready(batched_mlp_rollout(random_genotypes))


@pytest.fixture(scope="session")
def short_rollout():
    """Real 20-step mujoco rollouts of 8 random MLP policies (compile in seconds), which
    pass the conformance kit's simulator check on the way."""
    genotypes = jax.random.uniform(jax.random.PRNGKey(3), (8, MLPController.sized_for(HexapodEpisode()).genotype_size))
    return check_simulator(MujocoHexapod(episode_steps=20), MLPController.sized_for(HexapodEpisode()), genotypes)


# mujoco compiles in seconds where brax takes a minute; the CLI tests cover brax runs.
TINY = {
    "iterations": 20, "batch_size": 8, "log_every": 5, "target_size": 20,
    "components": {"sim": "mujoco"},
    "options": {"sim": {"episode_steps": 10}, "encoder": {"max_epochs": 3}},
}


@pytest.fixture(scope="session")
def registry():
    return load_registry()


def tiny_run(registry, out, **overrides):
    config = resolve_config(None, TINY, overrides)
    return run(config, assemble(config, registry), rundir.prepare_run_directory(out),
               build_reporters(config, registry))


@pytest.fixture(scope="session")
def tiny_ae_run(registry, tmp_path_factory):
    return tiny_run(registry, tmp_path_factory.mktemp("runs") / "ae")

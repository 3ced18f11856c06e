"""Fixtures shared across the suite. Each distinct jitted function compiles once per session."""

import os

import jax
import pytest

from aurora_core.testing import check_simulator
from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.hexapod.model import HexapodEpisode
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod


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

"""The brax rollout: validity, determinism, options, and the jaxlib 0.10 deadlock guard."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_core.testing import check_simulator
from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.hexapod.model import is_valid
from aurora_plugins.mlp.controller import MLPController
from tests.helpers import HEXAPOD_RECORD_DTYPES, assert_within_the_original_amplitudes, record_dtypes


def test_full_episode_observation_is_30_by_18():
    assert BraxHexapod().observation_shape == (30, 18)
    assert BraxHexapod().control_dt == pytest.approx(0.02)


def test_batch_128_rollout_in_scan_returns_and_is_bit_for_bit_deterministic(
    batched_mlp_rollout, random_genotypes, random_policy_rollout
):
    # pytest-timeout fails this test if the XLA CPU deadlock of docs/hang.md returns.
    first = random_policy_rollout
    second = jax.block_until_ready(batched_mlp_rollout(random_genotypes))
    for a, b in zip(jax.tree.leaves(first), jax.tree.leaves(second), strict=False):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
    assert first.observation.shape == (128, 30, 18)
    assert not np.allclose(np.asarray(first.extras["joint_angles"][0]), np.asarray(first.extras["joint_angles"][1]))


def test_exploded_state_is_invalid():
    calm = dict(
        q=jnp.zeros((5, 18)), position=jnp.zeros((5, 3)), quaternion=jnp.ones((5, 4)), root_velocity=jnp.zeros((5, 6))
    )
    assert bool(is_valid(**calm))
    assert not bool(is_valid(**{**calm, "root_velocity": calm["root_velocity"].at[3, 0].set(1e3)}))
    assert not bool(is_valid(**{**calm, "position": calm["position"].at[2, 2].set(50.0)}))
    assert not bool(is_valid(**{**calm, "q": calm["q"].at[1, 4].set(jnp.inf)}))


@pytest.mark.parametrize(
    ("options", "fragment"),
    [
        ({"pipeline": "bullet"}, "valid pipelines: mjx, generalized, positional, spring"),
        ({"episode_steps": 0}, "episode_steps must be a positive integer"),
        ({"episode_steps": 151}, "must be a multiple of observation_every"),
    ],
)
def test_bad_options_are_named(options, fragment):
    with pytest.raises(ConfigError, match=fragment):
        BraxHexapod(**options)


@pytest.mark.slow
def test_passes_the_conformance_kit_and_its_joints_stay_within_the_original_amplitudes():
    # One compilation for both (brax traces and compiles a rollout for half a minute
    # here): the mujoco hexapod's amplitude tests are in tests/plugins/hexapod.
    simulator = BraxHexapod(amplitudes="original", episode_steps=25)
    controller = MLPController.sized_for(simulator)
    genotypes = jax.random.uniform(jax.random.PRNGKey(4), (8, controller.genotype_size))
    rollout = check_simulator(simulator, controller, genotypes)
    assert record_dtypes(rollout) == HEXAPOD_RECORD_DTYPES  # the mujoco hexapod's too
    assert_within_the_original_amplitudes(rollout.extras["joint_angles"])

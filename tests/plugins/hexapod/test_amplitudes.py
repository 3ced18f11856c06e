"""The controller's joint amplitudes: a setting of both hexapod simulators that the MLP follows."""

import math
from types import SimpleNamespace

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.assembly.contracts import check_action_scale
from aurora_core.errors import ConfigError, ContractError
from aurora_core.testing import check_simulator
from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.hexapod.model import JOINT_LIMIT, joint_targets, parse_amplitudes
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod
from tests.helpers import ANKLES, HIPS, KNEES, assert_within_the_original_amplitudes


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("full", (JOINT_LIMIT, JOINT_LIMIT)),
        ("original", (math.pi / 8, math.pi / 4)),
        ("0.3,0.6", (0.3, 0.6)),
        (f"{JOINT_LIMIT},0.1", (JOINT_LIMIT, 0.1)),
    ],
)
def test_named_and_explicit_amplitudes(text, expected):
    assert parse_amplitudes(text) == pytest.approx(expected)


@pytest.mark.parametrize("text", ["wide", "0.3", "0.3,0.6,0.9", "0,0.5", "0.5,-0.1", "0.5,1.6", "a,b"])
def test_bad_amplitudes_name_the_value_and_the_valid_choices(text):
    with pytest.raises(ConfigError, match=r"full, original, or HIP,KNEE") as error:
        MujocoHexapod(amplitudes=text)
    assert repr(text) in str(error.value)


@pytest.mark.parametrize("simulator", [MujocoHexapod, BraxHexapod])
@pytest.mark.parametrize(
    ("text", "hip", "knee"), [("full", JOINT_LIMIT, JOINT_LIMIT), ("original", math.pi / 8, math.pi / 4)]
)
def test_action_scale_is_the_amplitude_of_each_action(simulator, text, hip, knee):
    scale = simulator(amplitudes=text).action_scale
    assert scale == pytest.approx((hip, knee) * 6)
    assert check_action_scale(simulator(amplitudes=text), "sim") == pytest.approx(scale)


@pytest.mark.parametrize("xp", [np, jnp])
@pytest.mark.parametrize("amplitudes", [(math.pi / 8, math.pi / 4), (0.3, 1.2), (JOINT_LIMIT, JOINT_LIMIT)])
def test_targets_are_clipped_per_joint_kind_and_the_ankle_is_minus_the_knee(xp, amplitudes):
    actions = np.random.default_rng(0).uniform(-3, 3, (200, 12))
    targets = np.asarray(joint_targets(xp.asarray(actions), amplitudes, xp=xp))
    hip, knee = amplitudes
    np.testing.assert_allclose(targets[:, HIPS], np.clip(actions[:, 0::2], -hip, hip), rtol=1e-6)
    np.testing.assert_allclose(targets[:, KNEES], np.clip(actions[:, 1::2], -knee, knee), rtol=1e-6)
    np.testing.assert_array_equal(targets[:, ANKLES], -targets[:, KNEES])


def test_the_mlp_follows_the_simulators_amplitudes():
    simulator = MujocoHexapod(amplitudes="original")
    controller = MLPController.sized_for(simulator)
    assert controller.output_scale == simulator.action_scale
    genotypes = jax.random.uniform(jax.random.PRNGKey(2), (256, controller.genotype_size))
    inputs = jax.random.normal(jax.random.PRNGKey(3), (256, 24)) * 3
    act = jax.vmap(controller.act, in_axes=(0, 0, None))
    actions = np.abs(np.asarray(act(controller.decode(genotypes), inputs, jnp.asarray(0.0))))
    assert actions[:, 0::2].max() <= math.pi / 8 + 1e-6 < actions[:, 1::2].max() <= math.pi / 4 + 1e-6


def test_a_scale_per_output_must_have_one_entry_per_output():
    with pytest.raises(ConfigError, match="output_scale has 3 entries for 12 outputs"):
        MLPController(input_size=24, output_size=12, output_scale=(1.0, 1.0, 1.0))


@pytest.mark.parametrize("scale", [-1.0, 0.0, (1.0,) * 11, (1.0,) * 11 + (float("inf"),), True, "1"])
def test_bad_action_scale_declarations_are_contract_errors(scale):
    simulator = SimpleNamespace(action_scale=scale, action_size=12)
    with pytest.raises(ContractError, match="action_scale must be a positive number or a tuple of 12"):
        check_action_scale(simulator, "simulator bad (plugin x)")


def test_joints_stay_within_the_original_amplitudes_and_go_past_them_at_full():
    """On mujoco; brax's rollout is checked so with its conformance kit
    (tests/plugins/brax_hexapod/test_rollout.py), to compile it once."""
    genotypes = jax.random.uniform(jax.random.PRNGKey(4), (8, 308))
    angles = {}
    for text in ("full", "original"):
        sim = MujocoHexapod(amplitudes=text, episode_steps=25)
        rollout = check_simulator(sim, MLPController.sized_for(sim), genotypes)
        angles[text] = np.abs(np.asarray(rollout.extras["joint_angles"]))
    assert_within_the_original_amplitudes(angles["original"])
    assert angles["full"][..., KNEES].max() > math.pi / 4 + 0.2


def test_the_conformance_kit_rejects_a_controller_wider_than_the_simulator():
    sim = MujocoHexapod(amplitudes="original", episode_steps=5)
    genotypes = jax.random.uniform(jax.random.PRNGKey(0), (4, 308))
    with pytest.raises(ContractError, match="exceed action_scale"):
        check_simulator(sim, MLPController.sized_for(MujocoHexapod()), genotypes)

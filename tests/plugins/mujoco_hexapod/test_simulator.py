"""The mujoco simulator: deterministic whatever its threads, the brax simulator's record."""

from typing import Any

import jax
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.hexapod.model import HexapodEpisode
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod
from tests.helpers import HEXAPOD_RECORD_DTYPES, record_dtypes

SHORT: dict[str, Any] = {"episode_steps": 20}


def short_rollout(genotypes, **options):
    controller, simulator = MLPController.sized_for(HexapodEpisode()), MujocoHexapod(**SHORT, **options)
    return jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))(genotypes)


@pytest.fixture(scope="module")
def genotypes():
    return jax.random.uniform(jax.random.PRNGKey(5), (16, MLPController.sized_for(HexapodEpisode()).genotype_size))


def test_same_genotypes_give_the_same_record_on_any_threads_and_in_any_order(genotypes):
    one, two = short_rollout(genotypes, threads=1), short_rollout(genotypes, threads=2)
    reversed_two = short_rollout(genotypes[::-1], threads=2)
    for a, b, c in zip(jax.tree.leaves(one), jax.tree.leaves(two), jax.tree.leaves(reversed_two), strict=False):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
        np.testing.assert_array_equal(np.asarray(a), np.asarray(c)[::-1])
    assert not np.allclose(np.asarray(one.extras["joint_angles"][0]), np.asarray(one.extras["joint_angles"][1]))


def test_the_record_has_the_brax_simulators_structure_and_dtypes(genotypes):
    """Brax's declarations, and the dtypes its real rollout is checked to have in
    tests/plugins/brax_hexapod/test_rollout.py (tracing brax here would take 15 s)."""
    ours, brax = short_rollout(genotypes[:2]), BraxHexapod(**SHORT)
    assert {name: leaf.shape for name, leaf in ours.extras.items()} == {
        name: (2, *shape) for name, shape in brax.extras.items()
    }
    assert ours.observation.shape == (2, *brax.observation_shape) and ours.valid.shape == (2,)
    assert record_dtypes(ours) == HEXAPOD_RECORD_DTYPES
    assert MujocoHexapod().observation_shape == BraxHexapod().observation_shape == (30, 18)
    assert MujocoHexapod().control_dt == pytest.approx(BraxHexapod().control_dt)


def test_it_runs_inside_a_jitted_scan(genotypes):
    controller, simulator = MLPController.sized_for(HexapodEpisode()), MujocoHexapod(**SHORT)

    def body(carry, g):
        return carry + simulator.rollout(controller, controller.decode(g)).extras["torso_position"][
            :, -1, 0
        ].sum(), None

    total, _ = jax.jit(lambda gs: jax.lax.scan(body, 0.0, gs))(genotypes.reshape(2, 8, -1))
    assert np.isfinite(float(total))


@pytest.mark.parametrize(
    ("options", "fragment"),
    [
        ({"threads": 0}, "threads must be a positive integer"),
        ({"episode_steps": 0}, "episode_steps must be a positive integer"),
        ({"episode_steps": 151}, "must be a multiple of observation_every"),
    ],
)
def test_bad_options_are_named(options, fragment):
    with pytest.raises(ConfigError, match=fragment):
        MujocoHexapod(**options)


@pytest.mark.timeout(240)
def test_engine_init_does_not_deadlock_on_the_host_callback():
    """The reproducer of the second hang of docs/hang.md: the engine's initial
    population at batch 64, dispatched asynchronously and then reduced. With the
    controller called from inside the callback it hung 2 runs in 3."""
    from aurora_core.algorithm.engine import Engine
    from aurora_core.assembly.building import assemble
    from aurora_core.assembly.config import resolve_config
    from aurora_core.host.registry import load_registry

    config = resolve_config(None, {"components": {"sim": "mujoco", "descriptor": "hc"}}, {})
    engine = Engine(assemble(config, load_registry()).components, config.batch_size, 5)
    for seed in (0, 1):
        state, _ = jax.block_until_ready(engine.init(seed))
        assert int(engine.population(state).size) > 0


def test_passes_the_conformance_kit(short_rollout):
    assert short_rollout.observation.shape[0] == 8  # checked by check_simulator in the fixture

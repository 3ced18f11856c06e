"""Session-scoped rollouts of hand-written behaviours on every hexapod simulator.

Each (simulator, behaviour set) compiles once per session; tests that take
``scripted_rollouts`` run once per simulator.
"""

from dataclasses import dataclass

import jax
import jax.numpy as jnp
import pytest

from aurora_plugins.brax_hexapod.simulator import BraxHexapod
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod
from tests.helpers import slow_fixture

from .gaits import StandStill, TripodGait

SCRIPTS = ("stand", "tripod", "nan")
SIMULATORS = {"brax": BraxHexapod, "mujoco": MujocoHexapod}


@dataclass(frozen=True)
class ScriptedController:
    """Picks a hand-written behaviour per policy, so one compile serves them all."""

    input_size: int = 24
    output_size: int = 12

    def act(self, params, inputs, time):
        behaviours = [
            lambda: StandStill().act(None, inputs, time),
            lambda: TripodGait().act(None, inputs, time),
            lambda: jnp.full(12, jnp.nan),
        ]
        return jax.lax.switch(params, behaviours)


@pytest.fixture(scope="session", params=sorted(SIMULATORS))
def simulator_name(request):
    return request.param


@slow_fixture(scope="session")
def scripted_rollouts(simulator_name):
    """Full 3 s episodes of every script, by name."""
    simulator = SIMULATORS[simulator_name]()
    rollout = jax.jit(lambda p: simulator.rollout(ScriptedController(), p))(jnp.arange(len(SCRIPTS)))
    return {name: jax.tree.map(lambda x, i=i: x[i : i + 1], rollout) for i, name in enumerate(SCRIPTS)}


@slow_fixture(scope="session")
def upside_down_rollout(simulator_name):
    simulator = SIMULATORS[simulator_name](start_upside_down=True, episode_steps=25)
    return jax.jit(lambda p: simulator.rollout(StandStill(), p))(jnp.zeros(1))

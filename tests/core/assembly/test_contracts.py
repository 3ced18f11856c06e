"""The contract trace runs the engine's own steps: a change to a step changes the trace."""

import pytest

from aurora_core.algorithm.engine import Engine
from aurora_core.api import build_components, check_components
from aurora_core.errors import ContractError

BATCH = 8


@pytest.fixture(scope="module")
def components():
    return build_components(
        task="nav", descriptor="hc", sim="mujoco", batch_size=BATCH, options={"sim": {"episode_steps": 10}}
    )


@pytest.mark.parametrize("step", ["evaluate", "start", "ask", "tell"])
def test_the_trace_calls_the_engines_own_step(components, monkeypatch, step):
    original, calls = getattr(Engine, step), []

    def replaced(self, *args, **kwargs):
        calls.append(step)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Engine, step, replaced)
    check_components(components, batch_size=BATCH)
    assert calls, f"the trace did not call Engine.{step}"


def test_a_step_that_asks_for_one_parent_too_many_is_caught_and_blamed_on_the_selector(components, monkeypatch):
    # A change to the step is seen by the trace: here ask is made to select batch + 1
    # parents, and the selector's output no longer fits the batch.
    def ask_one_more(self, state):
        parents = self.components.selector.select(state.key, self.population(state), self.batch_size + 1)
        return state, self.components.variation.vary(state.key, parents)

    monkeypatch.setattr(Engine, "ask", ask_one_more)
    with pytest.raises(ContractError, match=rf"selector UniformSelector .* returns parents of shape \({BATCH + 1}, "):
        check_components(components, batch_size=BATCH)


def test_a_task_that_raises_inside_the_engines_evaluation_is_named_as_the_plugin(components, monkeypatch):
    task = components.task

    def broken(rollout):
        raise RuntimeError("no ground position")

    monkeypatch.setattr(type(task), "evaluate", lambda self, rollout: broken(rollout))
    with pytest.raises(ContractError, match=r"task NavigationTask .* failed to evaluate a rollout: RuntimeError"):
        check_components(components, batch_size=BATCH)

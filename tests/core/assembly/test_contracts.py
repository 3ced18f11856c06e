"""The contract trace runs the engine's own steps: a change to a step changes the trace,
and the run calls the evaluation program the trace made."""

import dataclasses

import jax
import pytest

from aurora_core.algorithm.engine import Engine
from aurora_core.api import build_components, check_components
from aurora_core.assembly import contracts
from aurora_core.assembly.building import assemble, build_reporters
from aurora_core.assembly.config import resolve_config
from aurora_core.errors import ContractError
from aurora_core.runs import rundir
from aurora_core.runs.runner import run
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod

BATCH = 8
OWNERS = {
    key: f"the {key} under test" for key in ("sim", "controller", "descriptor", "container", "selector", "variation")
}


@pytest.fixture(scope="module")
def components():
    return build_components(
        task="nav", descriptor="hc", sim="mujoco", batch_size=BATCH, options={"sim": {"episode_steps": 10}}
    )


@pytest.fixture(autouse=True)
def checks_not_passed_before():
    """Each test changes the engine's or a plugin's code, as a new release would, and a
    new release runs in a new process: none of its checks passed before."""
    contracts.PASSED.clear()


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


def counting_rollouts(monkeypatch, simulator_class) -> list[int]:
    """Patch ``simulator_class.rollout`` to count its calls: each is one trace of it."""
    original, calls = simulator_class.rollout, []

    def counted(self, *args, **kwargs):
        calls.append(1)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(simulator_class, "rollout", counted)
    return calls


def task_owners_of(components) -> dict[str, str]:
    return {task.name: f"the task {task.name} under test" for task in components.tasks}


def test_checked_copies_equal_and_hash_as_their_originals_unless_asked_not_to(components):
    task_owners = task_owners_of(components)
    checked = contracts.checked_components(components, OWNERS, BATCH, task_owners, contracts.TraceLog())
    assert checked == components and hash(checked) == hash(components)
    assert type(checked.simulator) is not type(components.simulator)  # a wrapped copy, not the original
    unequal = contracts.checked_components(components, OWNERS, BATCH, task_owners, contracts.TraceLog(), equal=False)
    assert unequal != components and unequal.simulator != components.simulator


@pytest.mark.slow
def test_a_run_calls_the_evaluation_its_contract_check_traced_and_traces_it_no_more(registry, monkeypatch, tmp_path):
    # 35 steps: an episode length no other test uses, so that no program of an
    # equal engine is in this process already. Unequal checked copies made it 2.
    calls = counting_rollouts(monkeypatch, MujocoHexapod)
    config = resolve_config(
        None,
        {
            "iterations": 2,
            "batch_size": BATCH,
            "log_every": 2,
            "components": {"sim": "mujoco", "descriptor": "hc", "task": "nav", "reporters": ["run-directory"]},
            "options": {"sim": {"episode_steps": 35}},
        },
    )
    assembly = assemble(config, registry)
    assert len(calls) == 1
    run(config, assembly, rundir.prepare_run_directory(tmp_path / "run"), build_reporters(config, registry))
    assert len(calls) == 1
    assert len(rundir.read_archive(tmp_path / "run")["fitness"]) > 0


def test_an_evaluation_traced_without_the_checks_does_not_excuse_its_components_from_them(components):
    # An engine built by hand evaluates first, unchecked; the check of equal
    # components then finds its traced program and must trace again, with the checks.
    @dataclasses.dataclass(frozen=True)
    class RecordsAnUndeclaredExtra(MujocoHexapod):
        def rollout(self, controller, params, joint_noise=None):
            rollout = super().rollout(controller, params, joint_noise)
            return rollout.replace(extras={**rollout.extras, "stray": rollout.valid})

    stray = dataclasses.replace(components, simulator=RecordsAnUndeclaredExtra(episode_steps=5))
    genotypes = jax.numpy.zeros((BATCH, components.controller.genotype_size))
    Engine(stray, BATCH, 1).evaluate(genotypes, None)
    with pytest.raises(ContractError, match=r"declares the extras \[.*\] but its rollout holds \[.*'stray'"):
        check_components(stray, batch_size=BATCH)


def test_a_failing_other_tasks_zeros_are_never_what_an_engine_with_that_task_evaluates(components):
    # The check gives a misfitting task other than the run's zeros to trace on; the run
    # skips that task, but an engine that keeps it must evaluate the task itself.
    @dataclasses.dataclass(frozen=True)
    class OnesOfTheWrongShape:
        name: str = "wrong"
        descriptor_low: tuple = (0.0,)
        descriptor_high: tuple = (1.0,)
        grid_shape: tuple = (4,)

        def evaluate(self, rollout):
            rows = rollout.valid.shape[0]
            return jax.numpy.ones((rows, 2)), jax.numpy.ones((rows, 1))

    tasks = (*components.tasks, OnesOfTheWrongShape())
    with_wrong = dataclasses.replace(components, tasks=tasks)
    failures = contracts.trace_iteration(with_wrong, OWNERS, BATCH, task_owners_of(with_wrong))
    assert list(failures) == ["wrong"]
    genotypes = jax.numpy.zeros((BATCH, components.controller.genotype_size))
    evaluation, _ = Engine(with_wrong, BATCH, 1).evaluate(genotypes, None)
    assert evaluation.task_fitness["wrong"].shape == (BATCH, 2)
    assert (evaluation.task_fitness["wrong"] == 1).all()


def test_a_second_check_of_equal_components_traces_nothing(monkeypatch):
    options = {"sim": {"episode_steps": 15}}
    first = build_components(task="roll", descriptor="mes", sim="mujoco", batch_size=BATCH, options=options)
    again = build_components(task="roll", descriptor="mes", sim="mujoco", batch_size=BATCH, options=options)
    assert again == first
    calls = counting_rollouts(monkeypatch, MujocoHexapod)
    check_components(first, batch_size=BATCH)
    assert len(calls) == 1
    check_components(again, batch_size=BATCH)
    assert len(calls) == 1

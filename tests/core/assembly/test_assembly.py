"""Assembly: every component checked against its contract before compiling, with
throwaway plugins registered beside the built-ins."""

import sys
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import ClassVar

import pytest

from aurora_core import hookimpl
from aurora_core.algorithm.engine import EVALUATED_ROWS as ROWS
from aurora_core.assembly.building import assemble
from aurora_core.assembly.config import resolve_config
from aurora_core.errors import ConfigError, ContractError, DuplicateComponentError
from aurora_core.host.registry import load_registry
from aurora_core.protocols import SizeControlled

# The installable fixture's flawed components, used here in-process, without installing.
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "data" / "flawed-plugins"))
from aurora_flawed_plugins.narrow_encoder import NarrowEncoder  # noqa: E402
from aurora_flawed_plugins.wide_task import WideTask  # noqa: E402

TINY = {"batch_size": 8, "components": {"sim": "mujoco"}, "options": {"sim": {"episode_steps": 10}}}


@dataclass(frozen=True)
class CrashingTask(WideTask):
    name: str = "crashing"

    def evaluate(self, rollout):
        return rollout.valid.sum(), rollout.no_such_field


def plugin(kind, name, factory):
    def register(registry):
        registry.add(name, factory, summary="a throwaway")

    return SimpleNamespace(**{f"register_{kind}": hookimpl(register)})


def registry_with(*plugins):
    return load_registry([(f"throwaway-{i}", p) for i, p in enumerate(plugins)])


def assembled(registry, **overrides):
    flags = {**TINY, **overrides, "components": {**TINY["components"], **overrides.get("components", {})}}
    return assemble(resolve_config(None, None, flags), registry)


@pytest.fixture(scope="module")
def flawed_registry():
    return registry_with(
        plugin("task", "wide", WideTask),
        plugin("task", "crashing", CrashingTask),
        plugin("task", "hollow", lambda: SimpleNamespace()),
        plugin("task", "misnamed", lambda: WideTask(name="other")),
        plugin("encoder", "narrow", NarrowEncoder),
    )


@pytest.mark.parametrize(
    "task, says",
    [
        # The engine evaluates at least EVALUATED_ROWS rows at once: a batch of 8 is padded.
        ("wide", f"returns a task descriptor of shape ({ROWS}, 3), expected ({ROWS}, 2): its bounds and grid are 2-D"),
        ("crashing", "failed to evaluate a rollout: AttributeError"),
        ("hollow", "lacks name, needs, descriptor_low, descriptor_high, grid_shape, evaluate"),
        ("misnamed", "registered as 'misnamed' but its Task.name is 'other'"),
    ],
)
def test_the_runs_own_flawed_task_is_an_error_naming_its_plugin(flawed_registry, task, says):
    with pytest.raises(ContractError) as caught:
        assembled(flawed_registry, components={"task": task, "descriptor": "mes"})
    message = str(caught.value)
    assert says in message and f"task '{task}' from plugin 'throwaway-" in message


def test_flawed_tasks_the_run_does_not_use_are_skipped(flawed_registry):
    assembly = assembled(flawed_registry, components={"task": "nav", "descriptor": "mes"})
    assert {t.name for t in assembly.components.tasks} == {"nav", "forw", "roll"}
    assert len(assembly.skipped) == 4
    for name in ("wide", "crashing", "hollow", "misnamed"):
        assert sum(f"task '{name}'" in reason for reason in assembly.skipped) == 1


def test_an_encoder_narrower_than_its_latent_dim_is_named(flawed_registry):
    with pytest.raises(
        ContractError,
        match=r"encoder 'narrow' from plugin .* returns latent codes of "
        rf"shape \({ROWS}, 3\), expected \({ROWS}, 10\).*latent_dim = 10",
    ):
        assembled(flawed_registry, components={"task": "nav", "encoder": "narrow"})


def test_a_component_that_raises_while_built_is_named():
    def explode(**options):
        raise RuntimeError("no GPU here")

    with pytest.raises(
        ContractError,
        match=r"selector 'boom' from plugin 'throwaway-0' failed to build: "
        r"RuntimeError: no GPU here",
    ):
        assembled(registry_with(plugin("selector", "boom", explode)), components={"selector": "boom"})


def test_a_contested_name_fails_only_when_used_and_a_qualified_name_picks_one():
    sound = WideTask(name="nav", descriptor_low=(-1.0,) * 3, descriptor_high=(1.0,) * 3, grid_shape=(5,) * 3)
    registry = registry_with(plugin("task", "nav", lambda: sound))
    with pytest.raises(DuplicateComponentError, match="tasks:nav or throwaway-0:nav"):
        assembled(registry, components={"task": "nav", "descriptor": "mes"})
    others = assembled(registry, components={"task": "roll", "descriptor": "mes"})
    assert {t.name for t in others.components.tasks} == {"forw", "roll"}
    assert any("neither is evaluated" in reason for reason in others.skipped)
    ours = assembled(registry, components={"task": "throwaway-0:nav", "descriptor": "mes"})
    assert isinstance(ours.components.task, WideTask) and ours.provenance["task"]["plugin"] == "throwaway-0"


@pytest.fixture(scope="module")
def registry():
    return load_registry()


def test_the_encoders_latent_dim_option_reaches_the_encoder_and_the_descriptor(registry):
    assembly = assembled(registry, options={**TINY["options"], "encoder": {"latent_dim": 7}})
    assert assembly.components.encoder is not None
    assert assembly.components.encoder.latent_dim == 7 and assembly.components.descriptor.dimension == 7


def test_the_containers_target_size_option_reaches_the_container(registry):
    assembly = assembled(registry, options={**TINY["options"], "container": {"target_size": 50}})
    container = assembly.components.container
    assert isinstance(container, SizeControlled) and container.target_size == 50


def test_an_unknown_component_option_suggests_the_closest(registry):
    with pytest.raises(ConfigError, match=r"unknown option container.size_gian \(did you mean 'size_gain'\?\)"):
        assembled(registry, options={**TINY["options"], "container": {"size_gian": 0.1}})


def test_a_run_without_an_encoder_records_none(registry):
    assembly = assembled(registry, components={"descriptor": "hc"})
    assert assembly.components.encoder is None and assembly.provenance["encoder"] is None
    assert assembly.provenance["descriptor"]["distribution"] == "aurora-qd"


def test_the_mlp_is_sized_from_the_simulator(registry):
    assembly = assembled(registry)
    assert (assembly.components.controller.input_size, assembly.components.controller.output_size) == (24, 12)
    assert assembly.components.controller.genotype_size == 308


def test_a_controller_that_does_not_fit_the_simulator_names_both():
    from aurora_plugins.mlp.controller import MLPController

    fixed = plugin("controller", "fixed", lambda: MLPController(input_size=24, output_size=5, output_scale=1.0))
    with pytest.raises(ContractError, match=r"controller 'fixed' .* maps 24 inputs to 5 actions.*simulator 'mujoco'"):
        assembled(registry_with(fixed), components={"controller": "fixed"})


def test_a_task_for_another_simulator_is_left_out_quietly(registry):
    @dataclass(frozen=True)
    class WheelTask(WideTask):
        name: str = "wheels"
        needs: ClassVar[tuple] = ("wheel_speeds",)

    registry = registry_with(plugin("task", "wheels", WheelTask))
    assembly = assembled(registry, components={"task": "nav", "descriptor": "mes"})
    assert "wheels" not in {t.name for t in assembly.components.tasks} and assembly.skipped == ()
    with pytest.raises(ContractError, match="needs the rollout extras wheel_speeds.*records: joint_angles"):
        assembled(registry, components={"task": "wheels", "descriptor": "mes"})


def test_a_container_with_half_of_the_size_control_protocol_is_refused(registry):
    class HalfControlled:
        """The core protocol, and calibrate and control_size without the rest."""

        def init(self, genotype_size, descriptor_size, evaluation, capacity): ...
        def add(self, state, genotypes, descriptors, fitness, evaluation): ...
        def rebuild(self, state, descriptors, evaluation): ...
        def population(self, state): ...
        def calibrate(self, state, descriptors, valid): ...
        def control_size(self, state): ...

    with pytest.raises(
        ContractError,
        match="has calibrate, control_size of the optional SizeControlled protocol but lacks target_size, threshold",
    ):
        assembled(registry_with(plugin("container", "half", HalfControlled)), components={"container": "half"})

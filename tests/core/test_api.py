"""The Python API: components by hand and by name, evolve, Result, load_run, the lazy namespace."""

import subprocess
import sys
from typing import Any

import numpy as np
import pytest

import aurora_core as aurora
from aurora_core.errors import AuroraError, ContractError

EPISODE: dict[str, Any] = {"episode_steps": 10}
SETTINGS: dict[str, Any] = {"iterations": 12, "batch_size": 8, "seed": 0, "log_every": 5}


def by_hand():
    """The run of by_name() below, written out component by component, as in QDax's examples."""
    from aurora_plugins.containers.unstructured import UnstructuredContainer
    from aurora_plugins.descriptors.builtin import LatentDescriptor
    from aurora_plugins.encoders.conv_ae import ConvAutoEncoder
    from aurora_plugins.mlp.controller import MLPController
    from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod
    from aurora_plugins.selectors.uniform import UniformSelector
    from aurora_plugins.variation.polynomial import PolynomialMutation
    from aurora_tasks.forw import ForwardTask
    from aurora_tasks.nav import NavigationTask
    from aurora_tasks.roll import HalfRollTask

    simulator = MujocoHexapod(**EPISODE)
    roll = HalfRollTask()
    return aurora.Components(
        simulator=simulator,
        controller=MLPController.sized_for(simulator),
        task=roll,
        tasks=(NavigationTask(), ForwardTask(), roll),
        descriptor=LatentDescriptor(encoder=ConvAutoEncoder(latent_dim=10, max_epochs=2)),
        container=UnstructuredContainer(target_size=20, size_gain=0.1),
        selector=UniformSelector(),
        variation=PolynomialMutation(),
    )


def by_name():
    return aurora.build_components(
        sim="mujoco",
        task="roll",
        descriptor="ae",
        target_size=20,
        batch_size=8,
        options={"sim": EPISODE, "encoder": {"max_epochs": 2}},
    )


@pytest.fixture(scope="module")
def hand_result():
    records = []
    result = aurora.evolve(by_hand(), callback=records.append, **SETTINGS)
    return result, records


@pytest.mark.slow
def test_hand_built_and_named_components_give_the_same_archive(hand_result):
    named = aurora.evolve(by_name(), **SETTINGS)
    result, _ = hand_result
    assert set(named.arrays) == set(result.arrays)
    for key, values in result.arrays.items():
        np.testing.assert_array_equal(values, named.arrays[key], err_msg=key)


def test_the_callback_gets_every_record_of_the_result(hand_result):
    result, records = hand_result
    assert records == result.records
    assert [r["iteration"] for r in records] == [0, 5, 10, 12]  # encoder updates at 10 fall on a record
    assert "encoder_loss" in records[2] and records[-1]["evaluations"] == 2 * 8 + 12 * 8


def test_the_result_measures_what_the_records_say(hand_result):
    result, records = hand_result
    assert result.size == records[-1]["archive_size"] == len(result.arrays["genotype"]) > 0
    assert result.tasks == ["nav", "forw", "roll"] and result.task == "roll"
    for task in result.tasks:
        assert result.coverage(task) == records[-1][f"coverage/{task}"]
    assert result.coverage() == result.coverage("roll") >= result.coverage("roll", min_fitness=-3.0)
    iterations, sizes = result.history("archive_size")
    assert iterations.tolist() == [0, 5, 10, 12] and sizes[-1] == result.size
    with pytest.raises(KeyError, match="the records hold"):
        result.history("no such metric")
    with pytest.raises(KeyError, match="its tasks: nav, forw, roll"):
        result.coverage("maze")


def test_load_run_reads_a_run_directory_into_the_same_result(tiny_ae_run):
    loaded = aurora.load_run(tiny_ae_run.run_dir)
    assert loaded.run_dir == tiny_ae_run.run_dir and loaded.task == "roll"
    assert loaded.size == int(tiny_ae_run.population().size)
    assert loaded.records == tiny_ae_run.records
    assert loaded.coverage("nav") == tiny_ae_run.records[-1]["coverage/nav"]


def test_a_hand_built_component_that_does_not_fit_is_named():
    from aurora_plugins.mlp.controller import MLPController

    wrong = by_hand().__class__(
        **{**vars(by_hand()), "controller": MLPController(input_size=24, output_size=5, output_scale=1.0)}
    )
    with pytest.raises(
        ContractError,
        match=r"controller MLPController \(aurora_plugins.mlp.controller\) maps "
        r"24 inputs to 5 actions.*sized_for",
    ):
        aurora.evolve(wrong, **SETTINGS)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: aurora.build_components(simulator="mujoco"),
            r"unknown argument 'simulator' of build_components \(did you mean 'sim'\?\); valid: sim, controller",
        ),
        (lambda: aurora.build_components(sim="mujocoo"), "mujocoo"),
        (lambda: aurora.evolve(by_hand(), iterations=0, batch_size=8), "iterations must be a positive integer, got 0"),
    ],
)
def test_bad_arguments_are_named(call, message):
    with pytest.raises(AuroraError, match=message):
        call()


def test_components_put_the_runs_task_among_its_tasks():
    components = by_hand()
    alone = components.__class__(**{**vars(components), "tasks": ()})
    assert alone.tasks == (components.task,)
    assert components.encoder is components.descriptor.encoder


def test_the_namespace_is_lazy_and_lists_what_it_offers():
    assert sorted(aurora.__all__) == sorted(["PLUGIN_API_VERSION", "__version__", *aurora._LAZY])
    code = (
        "import sys, aurora_core; from aurora_core import hookimpl; aurora_core.PLUGIN_API_VERSION; "
        "print(sorted(m for m in ('jax', 'flax', 'brax', 'mujoco') if m in sys.modules))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.stdout.strip() == "[]", result.stderr
    with pytest.raises(AttributeError, match="no attribute 'evolv'"):
        aurora.evolv  # noqa: B018


def test_every_public_name_is_documented_with_a_docstring():
    from pathlib import Path

    table = (Path(__file__).resolve().parents[2] / "docs" / "python-api.md").read_text()
    for name in aurora.__all__:
        assert f"| `{name}` |" in table, name
        value = getattr(aurora, name)
        if callable(value):
            assert (value.__doc__ or "").strip(), name

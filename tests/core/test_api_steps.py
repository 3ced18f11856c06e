"""The Python API around the happy path: every argument checked before compiling, a
result continued or driven step by step, tables and grid sizes."""

import dataclasses

import numpy as np
import pytest

import aurora_core as aurora
from aurora_core.errors import AuroraError, ConfigError, ContractError
from tests.core.test_api import EPISODE, by_hand

MES = {
    "sim": "mujoco",
    "task": "roll",
    "descriptor": "mes",
    "target_size": 20,
    "batch_size": 8,
    "options": {"sim": EPISODE},
}


@pytest.fixture(scope="module")
def mes_components():
    return aurora.build_components(**MES)


def one_line(error: BaseException) -> str:
    message = str(error)
    assert "\n" not in message, message
    return message


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"seed": "0"}, "evolve: seed must be an integer >= 0, got '0'; pass seed=0"),
        ({"seed": -1}, "evolve: seed must be an integer >= 0, got -1"),
        ({"batch_size": 8.0}, "evolve: batch_size must be a positive integer, got 8.0; pass batch_size=8"),
        ({"log_every": 0}, "evolve: log_every must be a positive integer, got 0; pass log_every=1 or more"),
        ({"iterations": True}, "evolve: iterations must be a positive integer, got True"),
    ],
)
def test_a_bad_run_argument_is_named_before_anything_compiles(mes_components, arguments, message, monkeypatch):
    from aurora_core.assembly import contracts

    monkeypatch.setattr(contracts, "trace_iteration", lambda *a, **k: pytest.fail("traced before the check"))
    with pytest.raises(ConfigError) as raised:
        aurora.evolve(mes_components, **{"iterations": 2, "batch_size": 8, **arguments})
    assert one_line(raised.value) == message


def test_a_class_where_an_instance_belongs_says_to_call_it(mes_components):
    from aurora_plugins.selectors.uniform import UniformSelector

    wrong = dataclasses.replace(mes_components, selector=UniformSelector)
    with pytest.raises(ConfigError) as raised:
        aurora.evolve(wrong, iterations=2, batch_size=8)
    assert one_line(raised.value) == "selector=UniformSelector is a class; pass an instance, UniformSelector(...)"


def test_a_name_where_a_component_belongs_points_to_build_components(mes_components):
    wrong = dataclasses.replace(mes_components, descriptor="mes")
    with pytest.raises(ConfigError) as raised:
        aurora.check_components(wrong, 8)
    assert one_line(raised.value) == (
        "descriptor='mes' is a name, not a component; build components by name "
        "with aurora.build_components(descriptor='mes')"
    )


def test_a_component_given_to_build_components_points_to_components():
    from aurora_plugins.selectors.uniform import UniformSelector

    with pytest.raises(
        ConfigError,
        match=r"build_components\(selector=...\) takes a registered name, got "
        r"UniformSelector\(\); put a component you built yourself into "
        r"aurora.Components",
    ):
        aurora.build_components(selector=UniformSelector())


@dataclasses.dataclass(frozen=True)
class StateOnlyEncoder:
    """An encoder whose train forgets to return the loss."""

    latent_dim: int = 2

    def init(self, key, observation_shape):
        return {"weights": np.zeros((int(np.prod(observation_shape)), self.latent_dim), np.float32)}

    def encode(self, state, observations):
        return observations.reshape(observations.shape[0], -1) @ state["weights"]

    def train(self, state, observations, valid, key):
        return state


def test_a_train_that_returns_no_loss_fails_before_the_first_iteration(mes_components):
    from aurora_plugins.descriptors.builtin import LatentDescriptor

    wrong = dataclasses.replace(mes_components, descriptor=LatentDescriptor(encoder=StateOnlyEncoder()))
    records = []
    with pytest.raises(ContractError) as raised:
        aurora.evolve(wrong, iterations=12, batch_size=8, callback=records.append)
    assert records == []  # not even the initial population
    assert one_line(raised.value).startswith(
        "encoder StateOnlyEncoder (tests.core.test_api_steps)'s train "
        "returned a dict, not a (state, loss) pair. Encoder.train must "
        "return (state, loss)"
    )


def test_check_encoder_names_a_train_that_returns_no_loss():
    import jax.numpy as jnp

    from aurora_core.testing import check_encoder

    with pytest.raises(ContractError, match=r"train returned a dict, not a \(state, loss\) pair"):
        check_encoder(StateOnlyEncoder(), jnp.zeros((4, 3, 2), jnp.float32))


@pytest.mark.slow
def test_six_iterations_and_six_more_equal_twelve_array_by_array():
    """Through an encoder update (at iteration 10) and a rebuild: the AURORA run."""
    components = by_hand()
    whole = aurora.evolve(components, iterations=12, batch_size=8, log_every=5)
    half = aurora.evolve(components, iterations=6, batch_size=8, log_every=5)
    continued = aurora.evolve(components, iterations=12, batch_size=8, log_every=5, init=half)
    assert set(continued.arrays) == set(whole.arrays)
    for name, values in whole.arrays.items():
        np.testing.assert_array_equal(continued.arrays[name], values, err_msg=name)
    # The first run's own last record (6) stays; from there the records are the whole run's.
    assert [r["iteration"] for r in continued.records] == [0, 5, 6, 10, 12]
    assert [r["iteration"] for r in whole.records] == [0, 5, 10, 12]
    assert continued.records[-1]["evaluations"] == whole.records[-1]["evaluations"]


def test_a_result_continues_only_with_its_own_components_and_batch(mes_components):
    result = aurora.evolve(mes_components, iterations=2, batch_size=8)
    with pytest.raises(ConfigError, match="init= was made at batch_size=8; continue it at that batch size"):
        aurora.evolve(mes_components, iterations=4, batch_size=16, init=result)
    other = dataclasses.replace(mes_components, task=mes_components.tasks[0])
    with pytest.raises(ConfigError, match="init= was made with other components"):
        aurora.evolve(other, iterations=4, batch_size=8, init=result)


def test_iterate_lets_a_custom_rule_stop_the_run_and_evolve_continue_it(mes_components):
    seen, step = [], None
    for step in aurora.iterate(mes_components, iterations=20, batch_size=8, log_every=2):
        seen.append(step.record["iteration"])
        if step.record["archive_size"] >= 20 or step.record["iteration"] >= 6:  # a stopping rule of one's own
            break
    assert step is not None
    stopped = step.result()
    assert seen[-1] == stopped.records[-1]["iteration"] < 20
    finished = aurora.evolve(mes_components, iterations=8, batch_size=8, log_every=2, init=stopped)
    assert finished.records[-1]["iteration"] == 8


def test_iterate_keeps_every_record_in_each_steps_result(mes_components):
    pandas = pytest.importorskip("pandas")
    steps = list(aurora.iterate(mes_components, iterations=6, batch_size=8, log_every=2))
    assert [step.record["iteration"] for step in steps] == [0, 2, 4, 6]
    frame = steps[-1].result().records_frame()
    assert isinstance(frame, pandas.DataFrame) and list(frame.index) == [0, 2, 4, 6]
    assert len(steps[1].result().records_frame()) == 2
    continued = aurora.evolve(mes_components, iterations=8, batch_size=8, log_every=2, init=steps[-1].result())
    assert [r["iteration"] for r in continued.records] == [0, 2, 4, 6, 8]


def test_continuing_with_no_more_iterations_is_refused_with_the_total_to_pass(mes_components):
    half = aurora.evolve(mes_components, iterations=3, batch_size=8)
    with pytest.raises(ConfigError) as raised:
        aurora.evolve(mes_components, iterations=3, batch_size=8, init=half)
    assert one_line(raised.value) == (
        "iterations=3 is not more than the 3 that init= already ran: iterations is the total, as for "
        "`aurora run --resume --iterations`; pass iterations=6 for 3 more"
    )


def test_frames_and_grid_sizes(mes_components):
    pandas = pytest.importorskip("pandas")
    result = aurora.evolve(mes_components, iterations=2, batch_size=8, log_every=1)
    population = result.population_frame()
    assert isinstance(population, pandas.DataFrame) and len(population) == result.size
    np.testing.assert_array_equal(population["task_fitness/roll"], result.arrays["task_fitness/roll"])
    np.testing.assert_array_equal(population["task_bd/nav_1"], result.arrays["task_bd/nav"][:, 1])
    records = result.records_frame()
    assert list(records.index) == [0, 1, 2]
    assert records.loc[2, "coverage/roll"] == result.coverage("roll")
    assert result.cells("nav") == 50 * 50 and result.cells() == result.grids["roll"].cells
    assert result.coverage("forw") <= result.cells("forw") == 5**6


def test_frames_without_pandas_say_how_to_install_it(mes_components, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def without_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ModuleNotFoundError("No module named 'pandas'")
        return real_import(name, *args, **kwargs)

    result = aurora.Result({"fitness": np.zeros(1)}, [{"iteration": 0}], {}, "roll")
    monkeypatch.setattr(builtins, "__import__", without_pandas)
    says = (
        r"pip install 'pandas>=2.2' \(aurora's 'tables' extra; from a clone of aurora, pip install -e '\.\[tables\]'\)"
    )
    with pytest.raises(ModuleNotFoundError, match=says):
        result.records_frame()


def test_unknown_build_components_arguments_suggest_the_closest():
    with pytest.raises(AuroraError, match=r"'batchsize' of build_components \(did you mean 'batch_size'\?\)"):
        aurora.build_components(batchsize=8)


@pytest.mark.parametrize("seeds", [["0", 1], [0, 0], [], [-1]])
def test_replications_name_bad_seeds_before_compiling(mes_components, seeds):
    from aurora_core.algorithm.engine import Engine
    from aurora_core.algorithm.replications import Replications

    with pytest.raises(ConfigError) as raised:
        Replications(Engine(mes_components, 8, 5)).init(seeds)
    assert one_line(raised.value) == f"Replications.init: seeds must be distinct integers >= 0, got {seeds!r}"


def test_a_run_read_from_disk_continues_from_its_checkpoint(tiny_ae_run):
    loaded = aurora.load_run(tiny_ae_run.run_dir)
    components = aurora.build_components(
        sim="mujoco", batch_size=8, target_size=20, options={"sim": EPISODE, "encoder": {"max_epochs": 3}}
    )
    continued = aurora.evolve(components, iterations=25, batch_size=8, log_every=5, init=loaded)
    assert [r["iteration"] for r in continued.records][-2:] == [20, 25]
    assert continued.records[-1]["evaluations"] == loaded.records[-1]["evaluations"] + 5 * 8

"""The runner and the built-in reporters: the run directory, TensorBoard, records."""

import json
from dataclasses import dataclass, field
from types import SimpleNamespace

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core import hookimpl
from aurora_core.assembly.building import assemble, build_reporters, reporter_owners
from aurora_core.assembly.config import resolve_config
from aurora_core.host.registry import load_registry
from aurora_core.records import ADDED, REJECTED, REPLACED, AddInfo, Population
from aurora_core.runs import rundir
from aurora_core.runs.runner import run


def test_run_directory_holds_the_contract(tiny_ae_run):
    archive = rundir.read_archive(tiny_ae_run.run_dir)
    size = len(archive["fitness"])
    assert size == int(tiny_ae_run.population().size) > 0
    assert archive["genotype"].shape == (size, 308)
    assert archive["descriptor"].shape == (size, 10)
    assert archive["observation"].shape == (size, 2, 18)
    for task in ("nav", "forw", "roll"):
        assert archive[f"task_fitness/{task}"].shape == (size,)
    assert archive["task_bd/forw"].shape == (size, 6)
    np.testing.assert_array_equal(archive["fitness"], archive["task_fitness/roll"])

    config = rundir.read_config(tiny_ae_run.run_dir)
    assert config["seed"] == 0 and config["components"]["encoder"]["name"] == "conv-ae"
    assert config["components"]["sim"]["distribution"] == "aurora-qd"

    records = rundir.read_metrics(tiny_ae_run.run_dir)
    assert [r["iteration"] for r in records] == [0, 5, 10, 15, 20]
    for name in (
        "evaluations",
        "archive_size",
        "l",
        "max_fitness",
        "coverage/nav",
        "coverage/forw",
        "coverage/roll",
        "elapsed_s",
        "evals_per_s",
        "added",
        "replaced",
        "invalid",
    ):
        assert name in records[-1], name
    assert "encoder_loss" in records[2] and "encoder_loss" not in records[1]
    assert records[2]["encoder_update_s"] > 0 and "encoder_update_s" not in records[1]
    assert records[2]["archive_size_before_update"] > 0
    assert records[0]["evaluations"] == 2 * 8 and records[0]["added"] > 0
    assert records[-1]["evaluations"] == 2 * 8 + 20 * 8


def test_refuses_to_overwrite_a_directory(tiny_ae_run):
    from aurora_core.errors import ConfigError

    with pytest.raises(ConfigError, match="already holds a run; continue it with `aurora run --resume"):
        rundir.prepare_run_directory(tiny_ae_run.run_dir)
    json.loads((tiny_ae_run.run_dir / "config.json").read_text())


@dataclass(frozen=True)
class GridContainer:
    """A MAP-Elites grid over 2-D descriptors in [-1.25, 1.25]^2: the core Container
    protocol only, with no threshold, size control or growth."""

    cells_per_axis: int = 8

    def init(self, genotype_size, descriptor_size, evaluation, capacity):
        cells = self.cells_per_axis**2
        empty = jax.tree.map(lambda x: jnp.zeros((cells, *x.shape[1:]), x.dtype), evaluation)
        return Population(
            jnp.zeros((cells, genotype_size)),
            jnp.zeros((cells, descriptor_size)),
            jnp.full((cells,), -jnp.inf),
            empty,
            jnp.zeros(cells, bool),
        )

    def _cell(self, descriptor):
        index = jnp.clip(
            ((descriptor + 1.25) / 2.5 * self.cells_per_axis).astype(jnp.int32), 0, self.cells_per_axis - 1
        )
        return index[0] * self.cells_per_axis + index[1]

    def _add_one(self, state, candidate):
        genotype, descriptor, fitness, evaluation = candidate
        cell = self._cell(descriptor)
        better = evaluation.valid & (fitness > state.fitness[cell])
        status = jnp.where(better, jnp.where(state.occupied[cell], REPLACED, ADDED), REJECTED)

        def put(stored, value):
            return stored.at[cell].set(jnp.where(better, value, stored[cell]))

        state = Population(
            put(state.genotypes, genotype),
            put(state.descriptors, descriptor),
            put(state.fitness, fitness),
            jax.tree.map(put, state.evaluation, evaluation),
            state.occupied.at[cell].set(state.occupied[cell] | better),
        )
        return state, status.astype(jnp.int32)

    def add(self, state, genotypes, descriptors, fitness, evaluation):
        state, status = jax.lax.scan(self._add_one, state, (genotypes, descriptors, fitness, evaluation))
        return state, AddInfo(status)

    def rebuild(self, state, descriptors, evaluation):
        empty = state.replace(fitness=jnp.full_like(state.fitness, -jnp.inf), occupied=jnp.zeros_like(state.occupied))
        members = evaluation.replace(valid=state.occupied & evaluation.valid)
        return self.add(empty, state.genotypes, descriptors, state.fitness, members)[0]

    def population(self, state):
        return state


@dataclass
class RecordingReporter:
    calls: list = field(default_factory=list)

    def start(self, run):
        self.calls.append(("start", run.iteration))

    def report(self, record, run):
        self.calls.append(("report", record["iteration"]))

    def finish(self, run, interrupted):
        self.calls.append(("finish", run.iteration, interrupted))


def throwaway(kind, name, factory):
    def register(registry):
        registry.add(name, factory, summary="a throwaway")

    return SimpleNamespace(**{f"register_{kind}": hookimpl(register)})


MUJOCO_TINY = {
    "iterations": 10,
    "batch_size": 8,
    "log_every": 5,
    "components": {"sim": "mujoco", "task": "nav"},
    "options": {"sim": {"episode_steps": 10}},
}


@pytest.mark.slow
def test_a_container_with_only_the_core_protocol_runs_through_the_engine(tmp_path):
    from aurora_core.testing import check_container

    check_container(GridContainer())
    registry = load_registry([("grid-plugin", throwaway("container", "toy-grid", GridContainer))])
    config = resolve_config(
        None,
        MUJOCO_TINY,
        {"components": {"container": "toy-grid", "descriptor": "hc", "reporters": ("run-directory",)}},
    )
    result = run(config, assemble(config, registry), tmp_path, build_reporters(config, registry))
    records = rundir.read_metrics(tmp_path)
    assert [r["iteration"] for r in records] == [0, 5, 10]
    assert all("l" not in r for r in records)
    assert sum(r["added"] for r in records) == records[-1]["archive_size"] == int(result.population().size)
    assert 0 < records[-1]["archive_size"] <= 64
    assert rundir.read_config(tmp_path)["target_size_resolved"] is None


@pytest.mark.slow
def test_a_third_party_reporter_registered_through_the_hook_gets_every_record(tmp_path):
    recorder = RecordingReporter()
    registry = load_registry([("recorder-plugin", throwaway("reporter", "recorder", lambda: recorder))])
    assert registry.get("reporter", "recorder").provider.plugin == "recorder-plugin"
    config = resolve_config(None, MUJOCO_TINY, {"components": {"descriptor": "hc", "reporters": ("recorder",)}})
    run(config, assemble(config, registry), tmp_path, build_reporters(config, registry))
    assert recorder.calls == [("start", 0), ("report", 0), ("report", 5), ("report", 10), ("finish", 10, False)]
    # No run-directory reporter: no files but the runner's own checkpoint.
    assert [p.name for p in tmp_path.iterdir()] == ["checkpoint.msgpack"]


@pytest.mark.slow
def test_reporters_finish_when_the_run_is_interrupted(tmp_path):
    class Interrupting(RecordingReporter):
        def report(self, record, run):
            super().report(record, run)
            if record["iteration"] == 5:
                raise KeyboardInterrupt

    recorder = Interrupting()
    registry = load_registry([("recorder-plugin", throwaway("reporter", "recorder", lambda: recorder))])
    config = resolve_config(
        None, MUJOCO_TINY, {"components": {"descriptor": "hc", "reporters": ("recorder", "run-directory")}}
    )
    reporters = build_reporters(config, registry)
    with pytest.raises(KeyboardInterrupt):
        run(config, assemble(config, registry), tmp_path, reporters)
    assert recorder.calls[-1] == ("finish", 5, True)
    assert len(rundir.read_archive(tmp_path)["fitness"]) > 0  # the run directory saved on finish


@pytest.mark.slow
def test_a_component_raising_mid_run_is_named_with_its_plugin(tmp_path):
    from aurora_core.errors import ComponentFailure
    from aurora_plugins.encoders.conv_ae import ConvAutoEncoder

    @dataclass(frozen=True)
    class ExplodingEncoder(ConvAutoEncoder):
        def train(self, state, observations, valid, key):
            raise RuntimeError("out of GPU memory")

    registry = load_registry([("exploding-plugin", throwaway("encoder", "exploding", ExplodingEncoder))])
    config = resolve_config(
        None, MUJOCO_TINY, {"iterations": 12, "components": {"encoder": "exploding", "reporters": ("run-directory",)}}
    )
    with pytest.raises(
        ComponentFailure,
        match=r"during encoder training at iteration 10, in encoder "
        r"'exploding' from plugin 'exploding-plugin': RuntimeError: out of GPU memory",
    ):
        run(config, assemble(config, registry), tmp_path, build_reporters(config, registry))
    assert rundir.read_metrics(tmp_path)[-1]["iteration"] == 5  # what ran before it is kept


@pytest.mark.slow
def test_a_reporter_raising_is_named(tmp_path):
    from aurora_core.errors import ComponentFailure

    class Broken(RecordingReporter):
        def report(self, record, run):
            raise OSError("disk full")

    registry = load_registry([("broken-plugin", throwaway("reporter", "broken", Broken))])
    config = resolve_config(None, MUJOCO_TINY, {"components": {"descriptor": "hc", "reporters": ("broken",)}})
    with pytest.raises(
        ComponentFailure,
        match=r"^reporter 'broken' from plugin 'broken-plugin' failed in report: "
        r"OSError: disk full$",
    ) as raised:
        run(
            config,
            assemble(config, registry),
            tmp_path,
            build_reporters(config, registry),
            reporter_owners=reporter_owners(config, registry),
        )
    assert raised.value.resumable  # a full disk is past once space is freed


def test_only_a_failure_of_resources_is_resumable():
    from aurora_core.errors import ComponentFailure, blamed

    def failure(error):
        with pytest.raises(ComponentFailure) as raised, blamed("x", ComponentFailure):
            raise error
        return raised.value

    assert failure(OSError(28, "No space left on device")).resumable
    assert failure(MemoryError()).resumable
    assert failure(RuntimeError("RESOURCE_EXHAUSTED: out of memory allocating 2 GB")).resumable
    assert not failure(KeyError("fitness")).resumable
    assert not failure(TypeError("unsupported operand")).resumable


@pytest.mark.slow
def test_a_requested_stop_ends_the_run_at_a_chunk_with_a_checkpoint(registry, tmp_path):
    from aurora_core.runs import checkpoint

    config = resolve_config(None, MUJOCO_TINY, {"components": {"descriptor": "hc", "reporters": ("run-directory",)}})
    asked = []

    def stop_after_the_first_chunk():
        asked.append(True)
        return True

    with pytest.raises(KeyboardInterrupt):
        run(
            config,
            assemble(config, registry),
            tmp_path,
            build_reporters(config, registry),
            stop_requested=stop_after_the_first_chunk,
        )
    assert len(asked) == 1
    assert checkpoint.load(tmp_path).iteration == 5  # chunks of gcd(5, 10) = 5


def half_rolls_by_hand(yaw_roll, fitness, threshold, cells_per_axis=50):
    """The half-roll summaries, computed a second way: a loop and a set of cells."""
    count, cells = 0, set()
    for (yaw, roll), value in zip(yaw_roll, fitness, strict=False):
        if value > threshold:
            count += 1
            cell = tuple(
                min(cells_per_axis - 1, max(0, int(np.floor((a + np.pi) / (2 * np.pi) * cells_per_axis))))
                for a in (yaw, roll)
            )
            cells.add(cell)
    return count, len(cells)


@pytest.mark.slow
def test_a_tasks_summaries_are_logged_at_every_record(registry, tmp_path):
    from tests.helpers import TINY, tiny_run

    # A threshold inside the tiny run's fitness range (short episodes never reach the
    # back), so that both counts are neither zero nor everything.
    threshold = -3.1
    options = {**TINY["options"], "task": {"half_roll_fitness": threshold}}
    result = tiny_run(
        registry, tmp_path / "summaries", options=options, components={"sim": "mujoco", "descriptor": "hc"}
    )
    records = rundir.read_metrics(result.run_dir)
    assert all("summary/roll/half_rolls" in r and "summary/roll/half_roll_cells" in r for r in records)
    assert "summary/nav/half_rolls" not in records[-1]
    archive = rundir.read_archive(result.run_dir)
    count, cells = half_rolls_by_hand(archive["task_bd/roll"], archive["task_fitness/roll"], threshold)
    assert 0 < cells <= count < len(archive["fitness"])
    assert (records[-1]["summary/roll/half_rolls"], records[-1]["summary/roll/half_roll_cells"]) == (count, cells)

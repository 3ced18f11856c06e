"""The engine on a tiny configuration: determinism, the run directory, metrics."""

import json

import numpy as np
import pytest

from aurora_core import rundir
from aurora_core.assembly import assemble
from aurora_core.config import resolve_config
from aurora_core.engine import component_versions, run
from aurora_core.registry import load_registry

TINY = {
    "iterations": 10, "batch_size": 8, "log_every": 5, "target_size": 20,
    "options": {"sim": {"episode_steps": 10}, "encoder": {"max_epochs": 3}},
}


@pytest.fixture(scope="session")
def registry():
    return load_registry()


def tiny_run(registry, out, **overrides):
    config = resolve_config(None, TINY, overrides)
    return run(config, assemble(config, registry), rundir.prepare_run_directory(out),
               component_versions(config, registry))


@pytest.fixture(scope="session")
def tiny_ae_run(registry, tmp_path_factory):
    return tiny_run(registry, tmp_path_factory.mktemp("runs") / "ae")


def test_same_seed_and_config_give_the_same_archive(registry, tiny_ae_run, tmp_path):
    again = tiny_run(registry, tmp_path / "again")
    first, second = rundir.read_archive(tiny_ae_run.run_dir), rundir.read_archive(again.run_dir)
    assert first.keys() == second.keys()
    for name in first:
        np.testing.assert_array_equal(first[name], second[name], err_msg=name)


def test_a_different_seed_gives_a_different_archive(registry, tiny_ae_run, tmp_path):
    other = tiny_run(registry, tmp_path / "other", seed=1)
    assert not np.array_equal(rundir.read_archive(other.run_dir)["genotype"][:5],
                              rundir.read_archive(tiny_ae_run.run_dir)["genotype"][:5])


def test_run_directory_holds_the_contract(tiny_ae_run):
    archive = rundir.read_archive(tiny_ae_run.run_dir)
    size = len(archive["fitness"])
    assert size == int(tiny_ae_run.state.archive.size) > 0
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
    assert [r["iteration"] for r in records] == [5, 10]
    for field in ("evaluations", "archive_size", "l", "max_fitness", "coverage/nav",
                  "coverage/forw", "coverage/roll", "elapsed_s", "evals_per_s"):
        assert field in records[-1], field
    assert "encoder_loss" in records[-1] and "encoder_loss" not in records[0]
    assert records[-1]["evaluations"] == 2 * 8 + 10 * 8


def test_run_refuses_to_overwrite_a_directory(tiny_ae_run):
    from aurora_core.errors import ConfigError

    with pytest.raises(ConfigError, match="already exists"):
        rundir.prepare_run_directory(tiny_ae_run.run_dir)
    json.loads((tiny_ae_run.run_dir / "config.json").read_text())

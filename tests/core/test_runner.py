"""The runner and the built-in reporters: the run directory, TensorBoard, records."""

import json

import numpy as np
import pytest

from aurora_core import rundir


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
    for field in ("evaluations", "archive_size", "l", "max_fitness", "coverage/nav",
                  "coverage/forw", "coverage/roll", "elapsed_s", "evals_per_s", "added",
                  "replaced", "invalid"):
        assert field in records[-1], field
    assert "encoder_loss" in records[2] and "encoder_loss" not in records[1]
    assert records[2]["archive_size_before_update"] > 0
    assert records[0]["evaluations"] == 2 * 8 and records[0]["added"] > 0
    assert records[-1]["evaluations"] == 2 * 8 + 20 * 8


def test_refuses_to_overwrite_a_directory(tiny_ae_run):
    from aurora_core.errors import ConfigError

    with pytest.raises(ConfigError, match="already exists"):
        rundir.prepare_run_directory(tiny_ae_run.run_dir)
    json.loads((tiny_ae_run.run_dir / "config.json").read_text())

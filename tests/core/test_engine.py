"""The engine on a tiny configuration: determinism, the run directory, metrics."""

import json

import numpy as np
import pytest

from aurora_core import rundir
from aurora_core.assembly import assemble
from aurora_core.config import resolve_config
from aurora_core.engine import run
from aurora_core.registry import load_registry

TINY = {
    "iterations": 20, "batch_size": 8, "log_every": 5, "target_size": 20,
    "options": {"sim": {"episode_steps": 10}, "encoder": {"max_epochs": 3}},
}


@pytest.fixture(scope="session")
def registry():
    return load_registry()


def tiny_run(registry, out, **overrides):
    config = resolve_config(None, TINY, overrides)
    return run(config, assemble(config, registry), rundir.prepare_run_directory(out))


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
    assert [r["iteration"] for r in records] == [5, 10, 15, 20]
    for field in ("evaluations", "archive_size", "l", "max_fitness", "coverage/nav",
                  "coverage/forw", "coverage/roll", "elapsed_s", "evals_per_s"):
        assert field in records[-1], field
    assert "encoder_loss" in records[1] and "encoder_loss" not in records[0]
    assert records[1]["archive_size_before_update"] > 0
    assert records[-1]["evaluations"] == 2 * 8 + 20 * 8


def test_run_refuses_to_overwrite_a_directory(tiny_ae_run):
    from aurora_core.errors import ConfigError

    with pytest.raises(ConfigError, match="already exists"):
        rundir.prepare_run_directory(tiny_ae_run.run_dir)
    json.loads((tiny_ae_run.run_dir / "config.json").read_text())


def test_feature_statistics_use_only_the_masked_rows_and_leave_flat_dimensions_unscaled():
    import jax.numpy as jnp

    from aurora_core.engine import feature_statistics, standardised

    features = jnp.array([[1.0, 5.0], [3.0, 5.0], [100.0, -7.0]])
    mean, std = feature_statistics(features, jnp.array([True, True, False]))
    np.testing.assert_allclose(mean, [2.0, 5.0])
    np.testing.assert_allclose(std, [1.0, 1.0])  # the second dimension has no spread
    np.testing.assert_allclose(standardised(features, mean, std)[:2], [[-1.0, 0.0], [1.0, 0.0]])


def test_ae_archive_descriptors_are_standardised_latent_codes(tiny_ae_run):
    archive = rundir.read_archive(tiny_ae_run.run_dir)
    descriptors = archive["descriptor"]
    assert len(descriptors) >= 10
    # The last iteration rebuilt the container from codes standardised over all its
    # members; the rebuild may drop a few, so the moments are close to, not exactly, 0 and 1.
    np.testing.assert_allclose(descriptors.mean(0), 0.0, atol=0.35)
    np.testing.assert_allclose(descriptors.std(0), 1.0, atol=0.35)
    # The raw codes are cached in the stored evaluations and are not standardised.
    features = np.asarray(tiny_ae_run.state.archive.evaluation.features[: len(descriptors)])
    expected = (features - features.mean(0)) / features.std(0)
    assert not np.allclose(features.std(0), 1.0, atol=0.05)
    assert np.corrcoef(expected[:, 0], descriptors[:, 0])[0, 1] > 0.95


def test_offspring_are_standardised_with_the_statistics_of_the_container(registry, tiny_ae_run):
    import jax.numpy as jnp

    from aurora_core.engine import Engine

    config = resolve_config(None, TINY, {})
    engine = Engine(assemble(config, registry), config.batch_size, 5)
    archive = tiny_ae_run.state.archive
    evaluation = jax_tree_take(archive.evaluation, 4)
    stored = np.asarray(archive.evaluation.features[: int(archive.size)])
    described = engine.describe_offspring(evaluation.replace(features=jnp.asarray(stored[:4] + 1.0)), archive)
    np.testing.assert_allclose(described, (stored[:4] + 1.0 - stored.mean(0)) / stored.std(0), rtol=1e-4, atol=1e-4)


def jax_tree_take(tree, count):
    import jax

    return jax.tree.map(lambda x: x[:count], tree)


def test_hand_coded_descriptors_reach_the_container_unstandardised(registry, tmp_path):
    report = tiny_run(registry, tmp_path / "hc", components={"descriptor": "hc"})
    archive = rundir.read_archive(report.run_dir)
    np.testing.assert_array_equal(archive["descriptor"], archive["task_bd/roll"])

"""The engine's maths on tiny runs: determinism and standardisation."""

import numpy as np
import pytest

from aurora_core.assembly.building import assemble
from aurora_core.assembly.config import resolve_config
from aurora_core.runs import rundir
from tests.helpers import TINY, tiny_run


def test_same_seed_and_config_give_the_same_archive(registry, tiny_ae_run, tmp_path):
    again = tiny_run(registry, tmp_path / "again")
    first, second = rundir.read_archive(tiny_ae_run.run_dir), rundir.read_archive(again.run_dir)
    assert first.keys() == second.keys()
    for name in first:
        np.testing.assert_array_equal(first[name], second[name], err_msg=name)


def test_a_different_seed_gives_a_different_archive(registry, tiny_ae_run, tmp_path):
    other = tiny_run(registry, tmp_path / "other", seed=1)
    assert not np.array_equal(
        rundir.read_archive(other.run_dir)["genotype"][:5], rundir.read_archive(tiny_ae_run.run_dir)["genotype"][:5]
    )


def test_feature_statistics_use_only_the_masked_rows_and_leave_flat_dimensions_unscaled():
    import jax.numpy as jnp

    from aurora_core.algorithm.standardisation import feature_statistics, standardised

    features = jnp.array([[1.0, 5.0], [3.0, 5.0], [100.0, -7.0]])
    mean, std = feature_statistics(features, jnp.array([True, True, False]))
    np.testing.assert_allclose(mean, [2.0, 5.0])
    np.testing.assert_allclose(std, [1.0, 1.0])  # the second dimension has no spread
    np.testing.assert_allclose(standardised(features, mean, std)[:2], [[-1.0, 0.0], [1.0, 0.0]])


def test_ae_archive_descriptors_are_standardised_latent_codes(tiny_ae_run):
    archive = rundir.read_archive(tiny_ae_run.run_dir)
    descriptors = archive["descriptor"]
    assert len(descriptors) >= 10
    # The raw codes are cached in the stored evaluations and are not standardised.
    population = tiny_ae_run.population()
    features = np.asarray(population.evaluation.features)[np.asarray(population.occupied)]
    assert not np.allclose(features.std(0), 1.0, atol=0.05)
    # The last iteration rebuilt the container from the codes standardised over the
    # members before it (the rebuild drops some): per dimension the BD is the code
    # shifted and divided by a deviation of the members' order.
    for j in range(descriptors.shape[1]):
        slope, intercept = np.polyfit(features[:, j], descriptors[:, j], 1)
        np.testing.assert_allclose(descriptors[:, j], slope * features[:, j] + intercept, atol=1e-3)
        assert 0.5 < slope * features[:, j].std() < 2.0
        assert abs(intercept / slope + features[:, j].mean()) < 2 * features[:, j].std()


def test_offspring_are_standardised_with_the_statistics_of_the_container(registry, tiny_ae_run):
    import jax.numpy as jnp

    from aurora_core.algorithm.engine import Engine

    config = resolve_config(None, TINY, {})
    engine = Engine(assemble(config, registry).components, config.batch_size, 5)
    population = engine.population(tiny_ae_run.state)
    evaluation = jax_tree_take(population.evaluation, 4)
    stored = np.asarray(population.evaluation.features)[np.asarray(population.occupied)]
    described = engine.describe_offspring(evaluation.replace(features=jnp.asarray(stored[:4] + 1.0)), population)
    np.testing.assert_allclose(described, (stored[:4] + 1.0 - stored.mean(0)) / stored.std(0), rtol=1e-4, atol=1e-4)


def jax_tree_take(tree, count):
    import jax

    return jax.tree.map(lambda x: x[:count], tree)


@pytest.mark.slow
def test_hand_coded_descriptors_reach_the_container_unstandardised(registry, tmp_path):
    report = tiny_run(registry, tmp_path / "hc", components={"descriptor": "hc"})
    archive = rundir.read_archive(report.run_dir)
    np.testing.assert_array_equal(archive["descriptor"], archive["task_bd/roll"])


@pytest.mark.slow
def test_replications_run_each_seed_as_its_own_run(registry):
    """Two seeds vmapped in one program, through a chunk, an encoder update and another
    chunk, end where each seed's own run ends."""
    from aurora_core.algorithm.engine import Engine
    from aurora_core.algorithm.replications import Replications

    config = resolve_config(None, TINY, {})
    engine = Engine(assemble(config, registry).components, config.batch_size, 5)
    replications = Replications(engine)
    states, _ = replications.init([0, 1])
    alone = [engine.init(seed)[0] for seed in (0, 1)]
    for first in (True, False):
        states = replications.ensure_room(states, 5)
        states, metrics = replications.run_chunk(states, 5)
        states, _ = replications.update_encoder(states, first)
        alone = [
            engine.update_encoder(engine.run_chunk(engine.ensure_room(state, 5), 5)[0], first)[0] for state in alone
        ]
    assert metrics["added"].shape == (2, 5)
    for replicated, own in zip(Replications.unstack(states), alone, strict=True):
        assert int(replicated.iteration) == int(own.iteration) == 10
        ours, theirs = engine.population(replicated), engine.population(own)
        assert int(ours.size) == int(theirs.size)
        np.testing.assert_allclose(ours.genotypes, theirs.genotypes, atol=1e-6)
        np.testing.assert_allclose(ours.fitness, theirs.fitness, atol=1e-5)
    genotypes = [np.asarray(engine.population(state).genotypes) for state in alone]
    assert not np.array_equal(genotypes[0], genotypes[1])  # the seeds differ

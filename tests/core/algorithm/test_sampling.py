"""Search under noise (``Engine.sampling``): each policy evaluated K times under noise,
the container given the medians; checked against an independent reduction, through
the CLI, and refused where it makes no sense."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from typer.testing import CliRunner

from aurora_cli.app import app
from aurora_core.algorithm.engine import NOISE_STREAM, medians_of_samples
from aurora_core.errors import ConfigError
from aurora_core.records import Evaluation
from aurora_core.runs.reevaluation import reevaluate_run
from tests.helpers import slow_fixture, tiny_run

runner = CliRunner()
SAMPLES, NOISE = 3, {"genotype": 1e-3}


@slow_fixture(scope="session")
def sampling_run(registry, tmp_path_factory):
    return tiny_run(
        registry,
        tmp_path_factory.mktemp("runs") / "sampling",
        iterations=5,
        components={"sim": "mujoco", "descriptor": "mes"},
        samples=SAMPLES,
        noise=NOISE,
    )


def test_medians_of_samples_are_those_of_a_loop_over_policies():
    samples, policies = 3, 4
    rng = np.random.default_rng(0)
    features = rng.normal(size=(samples * policies, 2)).astype(np.float32)
    observation = rng.normal(size=(samples * policies, 5, 2)).astype(np.float32)
    fitness = rng.normal(size=samples * policies).astype(np.float32)
    descriptor = rng.normal(size=(samples * policies, 2)).astype(np.float32)
    valid = np.ones(samples * policies, bool)
    valid[1 + policies] = False  # policy 1's second sample
    evaluation = Evaluation(
        jnp.asarray(observation),
        {"t": jnp.asarray(fitness)},
        {"t": jnp.asarray(descriptor)},
        jnp.asarray(valid),
        jnp.asarray(features),
    )
    reduced = medians_of_samples(evaluation, samples)
    assert reduced.features is not None
    for policy in range(policies):
        rows = [sample * policies + policy for sample in range(samples)]  # sample-major
        median_features = np.median(features[rows], axis=0)
        medoid = rows[int(np.argmin(((features[rows] - median_features) ** 2).sum(axis=1)))]
        np.testing.assert_allclose(reduced.features[policy], median_features)
        np.testing.assert_array_equal(reduced.observation[policy], observation[medoid])
        assert float(reduced.task_fitness["t"][policy]) == pytest.approx(float(np.median(fitness[rows])))
        np.testing.assert_allclose(reduced.task_descriptor["t"][policy], np.median(descriptor[rows], axis=0))
        assert bool(reduced.valid[policy]) == (policy != 1)


def test_a_sampling_run_counts_k_evaluations_per_policy_and_stores_the_medians(sampling_run):
    engine, state = sampling_run.engine, sampling_run.current_state
    assert engine.sampling is not None and engine.sampling.samples == SAMPLES
    assert sampling_run.records[-1]["evaluations"] == (5 + 2) * 8 * SAMPLES
    # The sampled program's medians are those of the perturbed evaluations it makes.
    genotypes = jnp.asarray(sampling_run.arrays()["genotype"][:8])
    key = jax.random.PRNGKey(11)
    evaluation, fitness = engine.evaluate_own(genotypes, state.encoder, key)
    samples, _ = engine.evaluate(
        jnp.tile(genotypes, (SAMPLES, 1)), state.encoder, engine.sampling.scales, jax.random.fold_in(key, NOISE_STREAM)
    )
    for task, values in samples.task_fitness.items():
        expected = np.median(np.asarray(values).reshape(SAMPLES, 8), axis=0)
        np.testing.assert_allclose(np.asarray(evaluation.task_fitness[task]), expected, rtol=1e-6)
    np.testing.assert_array_equal(np.asarray(fitness), np.asarray(evaluation.task_fitness[engine.components.task.name]))


def test_a_sampling_run_is_refused_an_exact_replay_and_reevaluates_under_noise(sampling_run, registry):
    with pytest.raises(ConfigError, match="searched under noise"):
        reevaluate_run(sampling_run.run_dir, registry)
    summary = reevaluate_run(sampling_run.run_dir, registry, {"genotype": 1e-3}, 2, limit=4)
    assert summary["members"] == 4


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--samples", "3"], "samples = 3 needs noise"),
        (
            ["--samples", "2", "--noise", "wind=1"],
            "unknown perturbation 'wind'; this run's simulator can perturb: genotype, actions, initial_joint_angles",
        ),
        (["--samples", "0", "--noise", "genotype=1"], "samples must be a positive integer, got 0"),
    ],
)
def test_bad_sampling_settings_exit_2_before_a_run_directory_exists(tmp_path, arguments, message):
    out = tmp_path / "run"
    result = runner.invoke(
        app,
        [
            "run",
            "--sim",
            "mujoco",
            "--descriptor",
            "mes",
            "--iterations",
            "1",
            "--batch-size",
            "4",
            "--out",
            str(out),
            *arguments,
        ],
    )
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output
    assert not out.exists()

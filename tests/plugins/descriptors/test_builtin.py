import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_core.records import Evaluation
from aurora_core.testing import check_descriptor
from aurora_plugins.descriptors.builtin import (
    HandCodedDescriptor,
    LatentDescriptor,
    MeanStreamsDescriptor,
    time_average,
)
from aurora_plugins.encoders.conv_ae import ConvAutoEncoder
from aurora_tasks.nav import NavigationTask
from aurora_tasks.roll import HalfRollTask


def evaluation():
    observation = jax.random.normal(jax.random.PRNGKey(0), (5, 30, 18))
    return Evaluation(observation, {"roll": jnp.zeros(5)}, {"roll": jnp.ones((5, 2)) * 3}, jnp.ones(5, bool))


def test_mes_is_the_mean_of_each_stream():
    data = evaluation()
    descriptor = MeanStreamsDescriptor(observation_shape=(30, 18))
    expected = np.asarray(data.observation).mean(axis=1)
    np.testing.assert_allclose(np.asarray(descriptor.describe(data, None)), expected, rtol=1e-6)
    assert descriptor.dimension == 18 and descriptor.encoder is None


def test_mes_sums_the_samples_in_time_order_so_each_episode_rounds_alike_in_any_batch():
    observation = np.asarray(evaluation().observation)
    expected = observation[:, 0].copy()
    for step in range(1, observation.shape[1]):
        expected = expected + observation[:, step]  # float32, left to right
    whole = np.asarray(jax.jit(time_average)(jnp.asarray(observation)))
    np.testing.assert_array_equal(whole, expected * np.float32(1 / observation.shape[1]))
    np.testing.assert_array_equal(np.asarray(jax.jit(time_average)(jnp.asarray(observation[:2]))), whole[:2])


def test_hc_is_the_task_descriptor():
    descriptor = HandCodedDescriptor(task=HalfRollTask())
    assert descriptor.describe(evaluation(), None).tolist() == [[3.0, 3.0]] * 5
    assert descriptor.dimension == 2 and descriptor.encoder is None


def test_ae_requires_an_encoder():
    with pytest.raises(ConfigError, match="needs an encoder"):
        LatentDescriptor()


def real_evaluation(rollout):
    task = NavigationTask()
    fitness, descriptor = task.evaluate(rollout)
    return Evaluation(rollout.observation, {"nav": fitness}, {"nav": descriptor}, rollout.valid)


def test_the_three_pass_the_conformance_kit(short_rollout):
    evaluation = real_evaluation(short_rollout)
    shape = tuple(short_rollout.observation.shape[1:])
    check_descriptor(HandCodedDescriptor(task=NavigationTask()), evaluation)
    check_descriptor(MeanStreamsDescriptor(observation_shape=shape), evaluation)
    encoder = ConvAutoEncoder(latent_dim=4)
    state = encoder.init(jax.random.PRNGKey(0), shape)
    check_descriptor(LatentDescriptor(encoder=encoder), evaluation, state)

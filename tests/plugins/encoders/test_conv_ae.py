"""The paper's auto-encoder on real hexapod observations."""

import itertools

import flax.linen as nn
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_core.testing import check_encoder
from aurora_plugins.encoders.conv_ae import Conv1D, ConvAutoEncoder, ConvTranspose1D, _training_functions


def parameter_shapes(params):
    return {
        "/".join(str(k.key) for k in path): leaf.shape for path, leaf in jax.tree_util.tree_flatten_with_path(params)[0]
    }


def test_architecture_is_the_papers():
    encoder = ConvAutoEncoder(latent_dim=10)
    state = encoder.init(jax.random.PRNGKey(0), (30, 18))
    shapes = parameter_shapes(state.params)
    kernels = {name.split("/")[1]: shape for name, shape in shapes.items() if name.endswith("kernel")}
    assert kernels == {
        "encoder_layers_0": (3, 18, 128),  # Conv1d, 128 filters, kernel 3
        "encoder_layers_1": (3, 128, 128),
        "encoder_dense": (1024, 256),  # 8 steps x 128 channels -> 256
        "latent": (256, 10),
        "decoder_dense": (10, 256),
        "decoder_layers_0": (3, 128, 128),  # transposed convolutions: 128, 128, 18 filters
        "decoder_layers_1": (3, 128, 128),
        "decoder_layers_2": (3, 128, 18),
    }
    assert encoder.encode(state, jnp.zeros((4, 30, 18))).shape == (4, 10)


def test_training_lowers_the_reconstruction_loss_on_hexapod_observations(random_policy_episodes):
    observations = random_policy_episodes.observation
    valid = random_policy_episodes.valid
    encoder = ConvAutoEncoder(latent_dim=10, max_epochs=30)
    state = encoder.init(jax.random.PRNGKey(0), observations.shape[1:])
    trained, validation_loss = encoder.train(state, observations, valid, jax.random.PRNGKey(1))
    before = encoder.reconstruction_loss(state.replace(mean=trained.mean, scale=trained.scale), observations, valid)
    after = encoder.reconstruction_loss(trained, observations, valid)
    assert after < 0.7 * before, (before, after)
    assert validation_loss == pytest.approx(after, rel=1e-4)  # below 500 samples, no split


def test_standardisation_uses_only_the_stored_rows(random_policy_episodes):
    observations = random_policy_episodes.observation.at[-1].set(1e6)
    valid = jnp.ones(128, bool).at[-1].set(False)
    encoder = ConvAutoEncoder(max_epochs=1)
    trained, _ = encoder.train(
        encoder.init(jax.random.PRNGKey(0), (30, 18)), observations, valid, jax.random.PRNGKey(1)
    )
    assert float(jnp.abs(trained.mean).max()) < 1e3


def test_too_long_observations_are_rejected():
    with pytest.raises(ConfigError, match="at most 32 samples"):
        ConvAutoEncoder().init(jax.random.PRNGKey(0), (40, 18))


def test_passes_the_conformance_kit(short_rollout):
    check_encoder(ConvAutoEncoder(latent_dim=4, max_epochs=2), short_rollout.observation)


@pytest.mark.parametrize("length, width, stride", list(itertools.product([2, 15, 30], [1, 3, 4], [1, 2, 4])))
def test_layers_are_flaxs_convolutions(length, width, stride):
    """The matrix-product layers give nn.Conv's and nn.ConvTranspose's parameters, from
    the same key, and their results, for each padding case of "SAME": kernels narrower
    than, as wide as and wider than the stride, odd and even lengths."""
    x = jax.random.normal(jax.random.PRNGKey(length * 100 + width * 10 + stride), (2, length, 3))
    for ours, flaxs in [
        (Conv1D(4, width, stride), nn.Conv(4, (width,), strides=(stride,), padding="SAME")),
        (ConvTranspose1D(4, width, stride), nn.ConvTranspose(4, (width,), strides=(stride,), padding="SAME")),
    ]:
        our_params, flax_params = ours.init(jax.random.PRNGKey(0), x), flaxs.init(jax.random.PRNGKey(0), x)
        for a, b in zip(jax.tree.leaves(our_params), jax.tree.leaves(flax_params), strict=True):
            np.testing.assert_array_equal(a, b)
        params = jax.tree.map(lambda p: p + 0.1, flax_params)  # a nonzero bias too
        np.testing.assert_allclose(ours.apply(params, x), flaxs.apply(params, x), atol=1e-5, rtol=1e-5)


def stored(observations, slots, rows):
    """``observations`` kept in ``slots`` container slots at positions ``rows``."""
    container = jnp.zeros((slots, *observations.shape[1:])).at[rows].set(observations)
    return container, jnp.zeros(slots, bool).at[rows].set(True)


def test_a_runs_trainings_compile_once(random_policy_episodes):
    """The container's arrays keep their shape while it fills: no training recompiles."""
    observations = random_policy_episodes.observation
    encoder = ConvAutoEncoder(max_epochs=2, split_above=60)
    state = encoder.init(jax.random.PRNGKey(0), observations.shape[1:])
    _, loss_of, epoch = _training_functions(encoder, tuple(observations.shape[1:]))
    sizes = []
    for count in (20, 70, 128):  # below and above the split
        state, _ = encoder.train(
            state, *stored(observations[:count], 200, jnp.arange(count)), jax.random.PRNGKey(count)
        )
        # jax's jitted functions declare no _cache_size, the one count of their compilations.
        sizes.append((epoch._cache_size(), loss_of._cache_size()))  # pyright: ignore[reportAttributeAccessIssue]
    # Compiled at the first training (so these are the functions train uses), never again.
    assert sizes[0][0] >= 1 and sizes[0][1] >= 1, sizes
    assert sizes == [sizes[0]] * 3, sizes


def test_training_depends_only_on_the_stored_rows(random_policy_episodes):
    """The same stored set, in another container size and other slots, trains the same."""
    observations = random_policy_episodes.observation[:100]
    encoder = ConvAutoEncoder(max_epochs=3, split_above=50)
    state = encoder.init(jax.random.PRNGKey(0), observations.shape[1:])
    key = jax.random.PRNGKey(5)
    first, first_loss = encoder.train(state, *stored(observations, 100, jnp.arange(100)), key)
    second, second_loss = encoder.train(state, *stored(observations, 300, 3 * jnp.arange(100) + 1), key)
    assert second_loss == pytest.approx(first_loss, rel=1e-5)
    for a, b in zip(jax.tree.leaves(first), jax.tree.leaves(second), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-6)

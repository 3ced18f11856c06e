"""The paper's auto-encoder on real hexapod observations."""

import jax
import jax.numpy as jnp
import pytest

from aurora_core.errors import ConfigError
from aurora_core.testing import check_encoder
from aurora_plugins.encoders.conv_ae import ConvAutoEncoder


def parameter_shapes(params):
    return {"/".join(str(k.key) for k in path): leaf.shape
            for path, leaf in jax.tree_util.tree_flatten_with_path(params)[0]}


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


def test_training_lowers_the_reconstruction_loss_on_hexapod_observations(random_policy_rollout):
    observations = random_policy_rollout.observation
    valid = random_policy_rollout.valid
    encoder = ConvAutoEncoder(latent_dim=10, max_epochs=30)
    state = encoder.init(jax.random.PRNGKey(0), observations.shape[1:])
    trained, validation_loss = encoder.train(state, observations, valid, jax.random.PRNGKey(1))
    before = encoder.reconstruction_loss(state.replace(mean=trained.mean, scale=trained.scale), observations, valid)
    after = encoder.reconstruction_loss(trained, observations, valid)
    assert after < 0.7 * before, (before, after)
    assert validation_loss == pytest.approx(after, rel=1e-4)  # below 500 samples, no split


def test_standardisation_uses_only_the_stored_rows(random_policy_rollout):
    observations = random_policy_rollout.observation.at[-1].set(1e6)
    valid = jnp.ones(128, bool).at[-1].set(False)
    encoder = ConvAutoEncoder(max_epochs=1)
    trained, _ = encoder.train(encoder.init(jax.random.PRNGKey(0), (30, 18)), observations, valid,
                               jax.random.PRNGKey(1))
    assert float(jnp.abs(trained.mean).max()) < 1e3


def test_too_long_observations_are_rejected():
    with pytest.raises(ConfigError, match="at most 32 samples"):
        ConvAutoEncoder().init(jax.random.PRNGKey(0), (40, 18))


def test_passes_the_conformance_kit(short_rollout):
    check_encoder(ConvAutoEncoder(latent_dim=4, max_epochs=2), short_rollout.observation)

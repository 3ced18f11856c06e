"""The paper's auto-encoder: two Conv1d(128, k=3), dense 256, latent; mirrored decoder.

Strides of 2 take the 30 time steps to 15 and 8 in the encoder; the decoder's three
transposed convolutions (128, 128 and 18 filters) take 2 steps back to 4, 8 and 32,
cropped to 30. Training follows the original: per-feature standardisation over the
stored observations only, Adam (b1 0.9, b2 0.999, lr 1e-3), weights kept between
trainings with a fresh optimiser, a 75/25 split above 500 samples, and early stopping
once the validation loss has not improved for ``patience`` epochs.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, cast

import flax.linen as nn
import jax
import jax.numpy as jnp
import optax
from flax import struct

from aurora_core.plugin_api import ConfigError, masked_moments, require_positive_integers


def _correlate(x: jax.Array, kernel: jax.Array, stride: int, padding: tuple[int, int], dilation: int = 1) -> jax.Array:
    """``y[:, o] = sum_j x'[:, o * stride + j] @ kernel[j]``, where ``x'`` is ``x`` [B, L, C]
    with ``dilation - 1`` zeros between its steps and ``padding`` zeros at its ends: one
    matrix product over the kernel's shifted views. XLA's CPU convolution runs 5 to 7x
    slower than this inside a loop, and the network always runs in one (the
    training epoch's fori_loop, the run's scan)."""
    x = jax.lax.pad(x, jnp.zeros((), x.dtype), ((0, 0, 0), (*padding, dilation - 1), (0, 0, 0)))
    width = kernel.shape[0]
    length = (x.shape[1] - width) // stride + 1
    views = [x[:, j : j + stride * (length - 1) + 1 : stride] for j in range(width)]
    return jnp.concatenate(views, axis=-1) @ kernel.reshape(-1, kernel.shape[-1])


class _Correlation(nn.Module):
    features: int
    width: int
    stride: int

    def kernel_and_bias(self, x: jax.Array) -> tuple[jax.Array, jax.Array]:
        # flax's initialisers, names and shapes, so that the same key gives flax's weights.
        kernel = self.param("kernel", nn.initializers.lecun_normal(), (self.width, x.shape[-1], self.features))
        return kernel, self.param("bias", nn.initializers.zeros_init(), (self.features,))


class Conv1D(_Correlation):
    """``nn.Conv(features, (width,), strides=(stride,), padding="SAME")``: its parameters,
    initialisation and results, computed by ``_correlate``."""

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:
        kernel, bias = self.kernel_and_bias(x)
        length = -(-x.shape[1] // self.stride)
        total = max((length - 1) * self.stride + self.width - x.shape[1], 0)
        return _correlate(x, kernel, self.stride, (total // 2, total - total // 2)) + bias


class ConvTranspose1D(_Correlation):
    """``nn.ConvTranspose(features, (width,), strides=(stride,), padding="SAME")``: its
    parameters, initialisation and results (``stride`` x longer), computed by
    ``_correlate`` with the padding of ``jax.lax.conv_transpose``."""

    @nn.compact
    def __call__(self, x: jax.Array) -> jax.Array:
        kernel, bias = self.kernel_and_bias(x)
        total = self.width + self.stride - 2
        before = self.width - 1 if self.stride > self.width - 1 else -(-total // 2)
        return _correlate(x, kernel, 1, (before, total - before), dilation=self.stride) + bias


class AutoEncoderNetwork(nn.Module):
    latent_dim: int
    observation_shape: tuple[int, ...]  # (samples, streams)

    def setup(self) -> None:
        self.encoder_layers = [Conv1D(128, 3, 2), Conv1D(128, 3, 2)]
        self.encoder_dense = nn.Dense(256)
        self.latent = nn.Dense(self.latent_dim)
        self.decoder_dense = nn.Dense(256)
        self.decoder_layers = [
            ConvTranspose1D(128, 3, 2),
            ConvTranspose1D(128, 3, 2),
            ConvTranspose1D(self.observation_shape[1], 3, 4),
        ]

    def encode(self, x: jax.Array) -> jax.Array:
        for layer in self.encoder_layers:
            x = nn.relu(layer(x))
        x = nn.relu(self.encoder_dense(x.reshape(x.shape[0], -1)))
        return self.latent(x)

    def decode(self, z: jax.Array) -> jax.Array:
        x = nn.relu(self.decoder_dense(z)).reshape(z.shape[0], 2, 128)
        for layer in self.decoder_layers[:-1]:
            x = nn.relu(layer(x))
        return self.decoder_layers[-1](x)[:, : self.observation_shape[0]]

    def __call__(self, x: jax.Array) -> jax.Array:
        return self.decode(self.encode(x))


# One compiled program instead of the forward pass op by op (about 60 small programs,
# each compiled or loaded from the cache by every run); the weights are the same bits.
_initial_params = jax.jit(lambda network, key, example: network.init(key, example), static_argnums=0)


class AutoEncoderState(struct.PyTreeNode):
    params: Any  # flax's variables
    mean: jax.Array  # [T, S] feature means over the last training set
    scale: jax.Array  # [T, S] feature std + 1e-3


@dataclass(frozen=True)
class ConvAutoEncoder:
    latent_dim: int = 10
    learning_rate: float = 1e-3
    batch_size: int = 64
    max_epochs: int = 100
    patience: int = 5
    split_above: int = 500
    train_fraction: float = 0.75

    def __post_init__(self) -> None:
        require_positive_integers(self, ("latent_dim", "batch_size", "max_epochs", "patience"))

    def _network(self, observation_shape: tuple[int, ...]) -> AutoEncoderNetwork:
        return AutoEncoderNetwork(self.latent_dim, tuple(observation_shape))

    def init(self, key: jax.Array, observation_shape: tuple[int, int]) -> AutoEncoderState:
        if observation_shape[0] > 32:
            raise ConfigError(
                f"conv-ae decodes at most 32 samples per stream, got {observation_shape[0]}; "
                "sample the observation less often (observation_every)"
            )
        params = _initial_params(self._network(observation_shape), key, jnp.zeros((1, *observation_shape)))
        return AutoEncoderState(params, jnp.zeros(observation_shape), jnp.ones(observation_shape))

    def encode(self, state: AutoEncoderState, observations: jax.Array) -> jax.Array:
        network = self._network(observations.shape[1:])
        standardised = (observations - state.mean) / state.scale
        # apply returns the method's output alone: nothing is mutable.
        return cast(jax.Array, network.apply(state.params, standardised, method=AutoEncoderNetwork.encode))

    def reconstruction_loss(self, state: AutoEncoderState, observations: jax.Array, valid: jax.Array) -> float:
        """Mean squared error over the valid observations, in standardised units."""
        _, loss_of, _ = _training_functions(self, tuple(observations.shape[1:]))
        return float(loss_of(state.params, (observations - state.mean) / state.scale, valid))

    def train(
        self, state: AutoEncoderState, observations: jax.Array, valid: jax.Array, key: jax.Array
    ) -> tuple[AutoEncoderState, float]:
        """Fit the stored observations [C, T, S] where ``valid``; returns the validation loss."""
        observations, valid = _compact(observations, valid)
        mean, std = masked_moments(observations, valid)
        state = state.replace(mean=mean, scale=std + 1e-3)
        standardised = (observations - mean) / state.scale

        split_key, key = jax.random.split(key)
        n = int(valid.sum())
        if n > self.split_above:
            in_train = jax.random.uniform(split_key, valid.shape) < self.train_fraction
            train_mask, validation_mask = valid & in_train, valid & ~in_train
        else:
            train_mask = validation_mask = valid
        optimiser, loss_of, epoch = _training_functions(self, tuple(observations.shape[1:]))
        opt_state = optimiser.init(state.params)
        steps = max(1, -(-int(train_mask.sum()) // self.batch_size))

        params, best_params = state.params, state.params
        best = float(loss_of(params, standardised, validation_mask))
        since_best = 0
        for _ in range(self.max_epochs):
            key, epoch_key = jax.random.split(key)
            params, opt_state = epoch(params, opt_state, standardised, train_mask, epoch_key, steps)
            loss = float(loss_of(params, standardised, validation_mask))
            if loss < best:
                best, best_params, since_best = loss, params, 0
            else:
                since_best += 1
                if since_best >= self.patience:
                    break
        return state.replace(params=best_params), best


def _compact(observations: jax.Array, valid: jax.Array) -> tuple[jax.Array, jax.Array]:
    """The valid rows first, in their order, and the mask of them; the shape is the
    input's, so a run's trainings all share one compilation. The random split and
    shuffle then depend only on the stored rows, not on where the container keeps them."""
    order = jnp.argsort(jnp.logical_not(valid), stable=True)
    return observations[order], jnp.arange(valid.shape[0]) < valid.sum()


def _row_errors(network, params, standardised) -> jax.Array:
    reconstruction = cast(jax.Array, network.apply(params, standardised))
    return ((reconstruction - standardised) ** 2).mean(axis=(1, 2))


def _masked_loss(network, params, standardised, mask):
    return jnp.sum(jnp.where(mask, _row_errors(network, params, standardised), 0.0)) / jnp.maximum(mask.sum(), 1)


LOSS_BLOCK = 256  # rows per forward pass of the validation loss


@functools.cache
def _training_functions(encoder: ConvAutoEncoder, observation_shape: tuple[int, int]):
    """The network, optimiser and jitted loss and epoch, built once per configuration."""
    network = encoder._network(observation_shape)
    optimiser = optax.adam(encoder.learning_rate, b1=0.9, b2=0.999)
    batch_size = encoder.batch_size

    @jax.jit
    def loss(params, standardised, mask):
        # Blocks of rows up to the last masked one, so that a container's spare
        # capacity costs no time while the shape stays the container's.
        rows = jnp.arange(mask.shape[0])
        blocks = -(-(jnp.where(mask, rows, -1).max() + 1) // LOSS_BLOCK)

        def block(i, total):
            positions = i * LOSS_BLOCK + jnp.arange(LOSS_BLOCK)
            taken = jnp.minimum(positions, mask.shape[0] - 1)
            errors = _row_errors(network, params, standardised[taken])
            return total + jnp.sum(jnp.where((positions < mask.shape[0]) & mask[taken], errors, 0.0))

        return jax.lax.fori_loop(0, blocks, block, 0.0) / jnp.maximum(mask.sum(), 1)

    @jax.jit
    def epoch(params, opt_state, data, mask, key, steps):
        # Shuffle the masked-in rows to the front, then walk them in minibatches; the
        # step count is dynamic so one compiled epoch serves any number of stored rows.
        order = jnp.argsort(jnp.where(mask, jax.random.uniform(key, mask.shape), 2.0))
        count = mask.sum()

        def step(i, carry):
            params, opt_state = carry
            positions = i * batch_size + jnp.arange(batch_size)
            rows = order[jnp.minimum(positions, data.shape[0] - 1)]
            in_batch = positions < count
            grads = jax.grad(_masked_loss, argnums=1)(network, params, data[rows], in_batch)
            updates, opt_state = optimiser.update(grads, opt_state, params)
            return optax.apply_updates(params, updates), opt_state

        return jax.lax.fori_loop(0, steps, step, (params, opt_state))

    return optimiser, loss, epoch

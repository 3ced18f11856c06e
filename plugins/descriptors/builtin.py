"""HC-x, MeS and AURORA's latent descriptor.

A descriptor factory is given the part of the run's context (``task``, ``encoder``,
``observation_shape``) that its signature names, and its own options
(aurora_core.host.options.accepted_context). HC and MeS take no encoder, so their
``encoder`` is None and the engine trains none for them.
"""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp

from aurora_core.plugin_api import ConfigError, Encoder, Evaluation, Grid, Task, setting


@dataclass(frozen=True)
class HandCodedDescriptor:
    """HC-x: the task descriptor of task x (by default the run's task)."""

    task: Task
    standardised: bool = False
    encoder = None

    # The container's members are never re-described from their observations.
    needs_member_observations = False

    @property
    def dimension(self) -> int:
        return len(self.task.descriptor_low)

    @property
    def grid(self) -> Grid:
        """Task x's grid: a grid container over HC-x uses it unless told otherwise."""
        return Grid.of(self.task)

    def describe(self, evaluation: Evaluation, encoder_state) -> jax.Array:
        return evaluation.task_descriptor[self.task.name]


@dataclass(frozen=True)
class MeanStreamsDescriptor:
    """MeS: the time average of each observation stream (18-D for the hexapod)."""

    observation_shape: tuple[int, int]
    standardised: bool = False
    encoder = None

    # The offspring's observations are averaged as they arrive; the members' are never read again.
    needs_member_observations = False

    @property
    def dimension(self) -> int:
        return self.observation_shape[1]

    def describe(self, evaluation: Evaluation, encoder_state) -> jax.Array:
        return time_average(evaluation.observation)


def time_average(observation: jax.Array) -> jax.Array:
    """[B, T, D] to [B, D], summed one time step after another.

    Not ``observation.mean(axis=1)``: XLA's CPU reduction, fused into a larger program,
    adds in an order that depends on the batch's shape, so the same episode's mean
    rounded differently on one device and on two (docs/scale.md). A scan of elementwise
    adds, then a product with 1 / T, rounds each episode alike whatever the batch.
    """
    total, _ = jax.lax.scan(
        lambda total, step: (total + step, None), observation[:, 0], jnp.moveaxis(observation[:, 1:], 1, 0)
    )
    return total * (1.0 / observation.shape[1])  # as XLA would rewrite a division by T


NO_ENCODER = f"descriptor 'ae' needs an encoder; choose one with {setting('encoder')}"


@dataclass(frozen=True)
class LatentDescriptor:
    """AURORA: the encoder's latent code of the observation.

    As in the original, the codes are standardised over the container before they are
    used as BDs (``standardised``); setting it to false uses the raw codes, as the
    original's special build flag did.
    """

    encoder: Encoder | None = None
    standardised: bool = True

    def __post_init__(self) -> None:
        if self.encoder is None:
            raise ConfigError(NO_ENCODER)

    # The encoder trains on the members' observations and re-encodes them.
    needs_member_observations = True

    @property
    def _encoder(self) -> Encoder:
        if self.encoder is None:  # refused in __post_init__
            raise ConfigError(NO_ENCODER)
        return self.encoder

    @property
    def dimension(self) -> int:
        return self._encoder.latent_dim

    def describe(self, evaluation: Evaluation, encoder_state) -> jax.Array:
        return self._encoder.encode(encoder_state, evaluation.observation)

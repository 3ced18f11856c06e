"""The conformance kit catches what it promises to catch (it passing on the built-ins
is tested beside each built-in)."""

import dataclasses
from dataclasses import dataclass

import jax
import jax.numpy as jnp
import pytest

from aurora_core.errors import ContractError
from aurora_core.testing import (
    check_container,
    check_controller,
    check_encoder,
    check_selector,
    check_task,
    check_variation,
)
from aurora_plugins.containers.unstructured import UnstructuredContainer
from aurora_plugins.hexapod.model import HexapodEpisode
from aurora_plugins.mlp.controller import MLPController
from aurora_plugins.selectors.uniform import UniformSelector
from aurora_tasks.nav import NavigationTask


@dataclass(frozen=True)
class WideNavigation(NavigationTask):
    def evaluate(self, rollout):
        fitness, position = super().evaluate(rollout)
        return fitness, jnp.concatenate([position, position[:, :1]], 1)


@dataclass(frozen=True)
class IntegerFitnessNavigation(NavigationTask):
    def evaluate(self, rollout):
        fitness, position = super().evaluate(rollout)
        return fitness.astype(jnp.int32), position


def test_check_task_catches_a_descriptor_wider_than_the_bounds(short_rollout):
    with pytest.raises(ContractError, match=r"shape \(8, 3\), expected \(8, 2\)"):
        check_task(WideNavigation(), short_rollout)


def test_check_task_catches_a_non_float_fitness(short_rollout):
    with pytest.raises(ContractError, match="fitness is int32"):
        check_task(IntegerFitnessNavigation(), short_rollout)


def test_check_task_catches_a_name_mismatch(short_rollout):
    with pytest.raises(ContractError, match="registered as 'navigation'"):
        check_task(NavigationTask(), short_rollout, registered_name="navigation")


@dataclass(frozen=True)
class NarrowEncoder:
    latent_dim: int = 4

    def init(self, key, observation_shape):
        return jnp.zeros(observation_shape[1])

    def train(self, state, observations, valid, key):
        return state, 0.0

    def encode(self, state, observations):
        return (observations.mean(1) - state)[:, :3]


def test_check_encoder_catches_codes_narrower_than_latent_dim():
    with pytest.raises(ContractError, match=r"shape \(16, 3\), expected \(16, 4\).*latent_dim = 4"):
        check_encoder(NarrowEncoder(), jnp.ones((16, 5, 6)))


@dataclass(frozen=True)
class NaNLossEncoder(NarrowEncoder):
    latent_dim: int = 3

    def train(self, state, observations, valid, key):
        return state, float("nan")


def test_check_encoder_catches_a_nan_loss():
    with pytest.raises(ContractError, match="loss nan"):
        check_encoder(NaNLossEncoder(), jnp.ones((16, 5, 6)))


@dataclass(frozen=True)
class CredulousContainer(UnstructuredContainer):
    """Takes in every candidate, valid or not."""

    def add(self, state, genotypes, descriptors, fitness, evaluation):
        return super().add(
            state, genotypes, descriptors, fitness, evaluation.replace(valid=jnp.ones_like(evaluation.valid))
        )


def test_check_container_catches_a_container_that_stores_invalid_rollouts():
    with pytest.raises(ContractError, match="invalid candidate|not a valid candidate|flagged invalid|valid candidates"):
        check_container(CredulousContainer(target_size=10))


@dataclass(frozen=True)
class FirstSlotSelector:
    def select(self, key, container_state, count):
        return jnp.zeros((count, container_state.genotypes.shape[1]))


def test_check_selector_catches_parents_outside_the_container():
    container = UnstructuredContainer(target_size=10)
    population = container.population(check_container(container))
    check_selector(UniformSelector(), population)
    with pytest.raises(ContractError, match="not a member"):
        check_selector(FirstSlotSelector(), population)


@dataclass(frozen=True)
class UnboundedVariation:
    def vary(self, key, parents):
        return parents + jax.random.normal(key, parents.shape)


def test_check_variation_catches_offspring_outside_the_unit_box():
    with pytest.raises(ContractError, match=r"leave \[0, 1\]"):
        check_variation(UnboundedVariation(), jnp.full((16, 4), 0.5))


def test_check_controller_catches_missing_members():
    @dataclass(frozen=True)
    class Partial:
        genotype_size: int = 3

    with pytest.raises(ContractError, match="lacks input_size, output_size, decode, act"):
        check_controller(Partial())
    check_controller(dataclasses.replace(MLPController.sized_for(HexapodEpisode())))

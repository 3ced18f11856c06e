"""The component protocols. Every method takes and returns batched arrays or pytrees.

Components are frozen dataclasses (static, hashable under ``jit``); their mutable
state is a pytree passed in and returned. Only ``Encoder.train`` runs on the host.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    import jax

    from aurora_core.records import Evaluation, Rollout

    Array = jax.Array
    PRNGKey = jax.Array
else:
    Array = PRNGKey = Any

PyTree = Any


@runtime_checkable
class Controller(Protocol):
    """Maps genotypes in [0, 1]^G to policy parameters, and (inputs, time in s) to actions."""

    genotype_size: int
    input_size: int
    output_size: int

    def decode(self, genotypes: Array) -> PyTree: ...

    def act(self, params: PyTree, inputs: Array, time: Array) -> Array: ...


@runtime_checkable
class Simulator(Protocol):
    """Rolls a batch of policies out and returns their batched Rollout record."""

    controller_input_size: int
    action_size: int
    observation_shape: tuple[int, int]

    def rollout(self, controller: Controller, params: PyTree) -> Rollout: ...


@runtime_checkable
class Task(Protocol):
    """Scores rollouts: a fitness [B] and a task descriptor [B, k] for each policy."""

    name: str
    descriptor_low: tuple[float, ...]
    descriptor_high: tuple[float, ...]
    grid_shape: tuple[int, ...]

    def evaluate(self, rollout: Rollout) -> tuple[Array, Array]: ...


@runtime_checkable
class Encoder(Protocol):
    """Learns a latent code [B, latent_dim] of observations [B, T, S]; trains on the host."""

    latent_dim: int

    def init(self, key: PRNGKey, observation_shape: tuple[int, int]) -> PyTree: ...

    def train(
        self, state: PyTree, observations: Array, valid: Array, key: PRNGKey
    ) -> tuple[PyTree, float]: ...

    def encode(self, state: PyTree, observations: Array) -> Array: ...


@runtime_checkable
class Descriptor(Protocol):
    """Turns evaluations into features [B, dimension]; the BD, standardised if ``standardised``."""

    dimension: int
    encoder: Encoder | None
    # True: the engine centres each feature and divides it by its standard deviation
    # over the container before the container sees it (AURORA's latent codes).
    standardised: bool

    def describe(self, evaluation: Evaluation, encoder_state: PyTree | None) -> Array: ...


@runtime_checkable
class Container(Protocol):
    """Holds the population and decides, novelty-first, which offspring enter it."""

    target_size: int
    initial_capacity: int

    def init(
        self, genotype_size: int, descriptor_size: int, evaluation: Evaluation, capacity: int
    ) -> PyTree: ...

    def calibrate(self, state: PyTree, descriptors: Array, valid: Array) -> PyTree: ...

    def add(
        self,
        state: PyTree,
        genotypes: Array,
        descriptors: Array,
        fitness: Array,
        evaluation: Evaluation,
    ) -> PyTree: ...

    def rebuild(self, state: PyTree, descriptors: Array) -> PyTree: ...

    def control_size(self, state: PyTree) -> PyTree: ...

    def grow(self, state: PyTree, capacity: int) -> PyTree: ...


@runtime_checkable
class Selector(Protocol):
    """Draws ``count`` parent genotypes [count, G] from the container."""

    def select(self, key: PRNGKey, container_state: PyTree, count: int) -> Array: ...


@runtime_checkable
class Variation(Protocol):
    """Makes offspring genotypes [B, G] in [0, 1] from parent genotypes [B, G]."""

    def vary(self, key: PRNGKey, parents: Array) -> Array: ...

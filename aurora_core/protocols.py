"""The component protocols. Every method takes and returns batched arrays or pytrees.

Components are frozen dataclasses (static, hashable under ``jit``); their mutable
state is a pytree passed in and returned. ``Encoder.train``, ``Growable.grow`` and
the reporters run on the host; everything else runs inside ``jit``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

if TYPE_CHECKING:
    import jax

    from aurora_core.algorithm.metrics import Grid
    from aurora_core.records import AddInfo, EpisodeShapes, Evaluation, Population, Rollout

    Array = jax.Array
    PRNGKey = jax.Array
else:
    Array = PRNGKey = Any

PyTree = Any


@runtime_checkable
class Controller(Protocol):
    """Maps genotypes in [0, 1]^G to policy parameters, and (inputs, time in s) to actions."""

    @property
    def genotype_size(self) -> int: ...
    @property
    def input_size(self) -> int: ...
    @property
    def output_size(self) -> int: ...

    def decode(self, genotypes: Array) -> PyTree: ...

    def act(self, params: PyTree, inputs: Array, time: Array) -> Array: ...


@runtime_checkable
class Simulator(Protocol):
    """Rolls a batch of policies out and returns their Rollout, extras as declared."""

    @property
    def controller_input_size(self) -> int: ...
    @property
    def action_size(self) -> int: ...
    # The largest action magnitude it uses: one number for every action, or a tuple of
    # one per action (a different range for each). The controller is scaled to it.
    @property
    def action_scale(self) -> float | tuple[float, ...]: ...
    @property
    def observation_shape(self) -> tuple[int, int]: ...  # (samples, streams) of Rollout.observation
    @property
    def extras(self) -> Mapping[str, tuple[int, ...]]: ...  # Rollout.extras: name -> per-episode shape

    def rollout(self, controller: Controller, params: PyTree) -> Rollout: ...


# The policy every offline page carries (a Renderable's, the explorer's, `aurora show`'s):
# no network request. connect-src covers es-module-shims, which in browsers without
# import maps fetches the mapped modules itself; data: and blob: are all it may fetch.
CONTENT_SECURITY_POLICY = (
    "default-src 'none'; script-src 'unsafe-inline' 'unsafe-eval' data: blob:; "
    "connect-src data: blob:; style-src 'unsafe-inline'; img-src data: blob:; worker-src blob:"
)


@runtime_checkable
class Renderable(Protocol):
    """A simulator that renders one policy's episode as a self-contained HTML page (optional),
    which carries ``CONTENT_SECURITY_POLICY``."""

    def render_html(self, controller: Controller, params: PyTree) -> str: ...


@runtime_checkable
class Drawable(Protocol):
    """A simulator that poses its body's solid shapes along a batch of episodes, for pictures and pages (optional)."""

    def episode_shapes(self, controller: Controller, params: PyTree) -> EpisodeShapes: ...


@runtime_checkable
class Positioned(Protocol):
    """A simulator that names the Rollout extra holding the body's ground position [B, T, 2 or more] (optional)."""

    # Pages without a Drawable body draw each policy's path from it.
    @property
    def position_extra(self) -> str: ...


@runtime_checkable
class PositionObserved(Protocol):
    """A simulator whose observation holds the body's ground position, in two named columns (optional)."""

    # (x, y): the explorer draws the path the run itself recorded from a member's observation.
    @property
    def position_observation_columns(self) -> tuple[int, int]: ...


@runtime_checkable
class Perturbable(Protocol):
    """A simulator that rolls policies out from a noisy initial state, to re-evaluate under noise (optional)."""

    # Each perturbation's name and the per-episode shape of its noise.
    @property
    def initial_state_noise(self) -> Mapping[str, tuple[int, ...]]: ...

    def perturbed_rollout(self, controller: Controller, params: PyTree, noise: Mapping[str, Array]) -> Rollout: ...


@runtime_checkable
class Task(Protocol):
    """Scores rollouts: a fitness [B] and a task descriptor [B, k] for each policy."""

    @property
    def name(self) -> str: ...  # the name it is registered under
    @property
    def needs(self) -> tuple[str, ...]: ...  # the Rollout extras it reads
    @property
    def descriptor_low(self) -> tuple[float, ...]: ...  # k lower bounds
    @property
    def descriptor_high(self) -> tuple[float, ...]: ...  # k upper bounds
    @property
    def grid_shape(self) -> tuple[int, ...]: ...  # k cell counts: the grid coverage is counted in

    def evaluate(self, rollout: Rollout) -> tuple[Array, Array]: ...


@runtime_checkable
class Labelled(Protocol):
    """A task that names each axis of its task descriptor, for figures and pages (optional)."""

    @property
    def descriptor_labels(self) -> tuple[str, ...]: ...  # one per axis of the grid


@runtime_checkable
class TargetSized(Protocol):
    """A task that sets the container's target size when the run gives none (optional; 5,000 otherwise)."""

    @property
    def default_target_size(self) -> int: ...


@runtime_checkable
class FitnessBounded(Protocol):
    """A task that declares its lowest fitness, the offset of its QD-score (optional)."""

    @property
    def fitness_low(self) -> float: ...


@runtime_checkable
class Summarised(Protocol):
    """A task that declares scalar summaries of a container, logged at every record (optional)."""

    def summaries(self, descriptors: Any, fitness: Any) -> Mapping[str, float]: ...


@runtime_checkable
class Encoder(Protocol):
    """Learns a latent code [B, latent_dim] of observations [B, T, S]; trains on the host."""

    @property
    def latent_dim(self) -> int: ...

    def init(self, key: PRNGKey, observation_shape: tuple[int, int]) -> PyTree: ...

    def train(self, state: PyTree, observations: Array, valid: Array, key: PRNGKey) -> tuple[PyTree, float]: ...

    def encode(self, state: PyTree, observations: Array) -> Array: ...


@runtime_checkable
class Descriptor(Protocol):
    """Turns evaluations into features [B, dimension]; the BD, standardised if ``standardised``."""

    @property
    def dimension(self) -> int: ...
    @property
    def encoder(self) -> Encoder | None: ...
    # True: the engine centres each feature and divides it by its standard deviation
    # over the container before the container sees it (AURORA's latent codes).
    @property
    def standardised(self) -> bool: ...

    def describe(self, evaluation: Evaluation, encoder_state: PyTree | None) -> Array: ...


@runtime_checkable
class Gridded(Protocol):
    """A descriptor whose BDs come with a grid, which a grid container uses unless told otherwise (optional)."""

    @property
    def grid(self) -> Grid: ...


@runtime_checkable
class ObservationKeeping(Protocol):
    """A descriptor that says whether the container keeps its members' observations (optional)."""

    # Without it, the container keeps them when the descriptor has an encoder to train.
    @property
    def needs_member_observations(self) -> bool: ...


@runtime_checkable
class Container(Protocol):
    """Holds the population and decides which offspring enter it."""

    def init(self, genotype_size: int, descriptor_size: int, evaluation: Evaluation, capacity: int) -> PyTree: ...

    def add(
        self,
        state: PyTree,
        genotypes: Array,
        descriptors: Array,
        fitness: Array,
        evaluation: Evaluation,
    ) -> tuple[PyTree, AddInfo]: ...

    def rebuild(self, state: PyTree, descriptors: Array, evaluation: Evaluation) -> PyTree:
        """Empty the container and add every member again with ``descriptors`` (the
        members' BDs after the descriptor space moved), ``evaluation`` their records."""
        ...

    def population(self, state: PyTree) -> Population: ...


@runtime_checkable
class SizeControlled(Protocol):
    """A container whose novelty threshold is steered toward a target size (optional)."""

    @property
    def target_size(self) -> int: ...

    def calibrate(self, state: PyTree, descriptors: Array, valid: Array) -> PyTree: ...

    def control_size(self, state: PyTree) -> PyTree: ...

    def threshold(self, state: PyTree) -> Array: ...


@runtime_checkable
class Growable(Protocol):
    """A container whose capacity the engine grows on the host before it fills (optional)."""

    @property
    def initial_capacity(self) -> int: ...

    def grow(self, state: PyTree, capacity: int) -> PyTree: ...


@runtime_checkable
class Selector(Protocol):
    """Draws ``count`` parent genotypes [count, G] from the container's population."""

    def select(self, key: PRNGKey, population: Population, count: int) -> Array: ...


@runtime_checkable
class Variation(Protocol):
    """Makes offspring genotypes [B, G] in [0, 1] from parent genotypes [B, G]."""

    def vary(self, key: PRNGKey, parents: Array) -> Array: ...


class RunView(Protocol):
    """What a reporter sees of a run, read-only: its settings, components, directory and records."""

    @property
    def config(self) -> Any: ...  # the resolved RunConfig (aurora_core.assembly.config)

    @property
    def components(self) -> Any: ...  # the run's Components (aurora_core.algorithm.components)

    @property
    def run_dir(self) -> Path: ...

    @property
    def iteration(self) -> int: ...  # iterations completed

    @property
    def records(self) -> Sequence[Mapping[str, Any]]: ...  # every record so far

    @property
    def resumed_from(self) -> int | None: ...  # the checkpoint's iteration, for a resumed run

    @property
    def wall_s(self) -> float: ...

    def arrays(self) -> Mapping[str, Any]: ...  # the population's archive.npz arrays now

    def description(self) -> dict[str, Any]: ...  # config.json's content


@runtime_checkable
class Reporter(Protocol):
    """Receives a run's records and state as it goes, on the host: files, logs, progress."""

    def start(self, run: RunView) -> None: ...

    def report(self, record: dict[str, Any], run: RunView) -> None: ...

    def finish(self, run: RunView, interrupted: bool) -> None: ...

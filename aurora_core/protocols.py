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

    from aurora_core.grids import Grid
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
    def genotype_size(self) -> int:
        """G, the length of a genotype: the number of the policy's parameters."""
        ...

    @property
    def input_size(self) -> int:
        """The length of the inputs ``act`` takes (the simulator's ``controller_input_size``)."""
        ...

    @property
    def output_size(self) -> int:
        """The length of the actions ``act`` returns (the simulator's ``action_size``)."""
        ...

    def decode(self, genotypes: Array) -> PyTree:
        """Genotypes [B, G] in [0, 1] to the policies' parameters, batched along B."""
        ...

    def act(self, params: PyTree, inputs: Array, time: Array) -> Array:
        """One policy's action [output_size] from its ``params``, ``inputs`` [input_size] and the time in s."""
        ...


@runtime_checkable
class Simulator(Protocol):
    """Rolls a batch of policies out and returns their Rollout, extras as declared."""

    @property
    def controller_input_size(self) -> int:
        """The length of the inputs it gives the controller at each control step."""
        ...

    @property
    def action_size(self) -> int:
        """The length of the action it takes at each control step."""
        ...

    @property
    def action_scale(self) -> float | tuple[float, ...]:
        """The largest action magnitude, one for all actions or one per action; the controller is scaled to it."""
        ...

    @property
    def observation_shape(self) -> tuple[int, int]:
        """(samples, streams) of ``Rollout.observation``: the full-state trajectory an encoder sees."""
        ...

    @property
    def extras(self) -> Mapping[str, tuple[int, ...]]:
        """``Rollout.extras`` it fills: each name and its per-episode shape."""
        ...

    def rollout(self, controller: Controller, params: PyTree) -> Rollout:
        """The episodes of a batch of policies (``params`` batched along B), as one Rollout."""
        ...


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

    def render_html(self, controller: Controller, params: PyTree) -> str:
        """One policy's episode (``params`` unbatched) as a self-contained HTML page."""
        ...


@runtime_checkable
class Drawable(Protocol):
    """A simulator that poses its body's solid shapes along a batch of episodes, for pictures and pages (optional)."""

    def episode_shapes(self, controller: Controller, params: PyTree) -> EpisodeShapes:
        """The body's shapes posed at every control step of each episode of a batch."""
        ...


@runtime_checkable
class Positioned(Protocol):
    """A simulator that names the Rollout extra holding the body's ground position [B, T, 2 or more] (optional)."""

    @property
    def position_extra(self) -> str:
        """The extra's name; pages without a Drawable body draw each policy's path from it."""
        ...


@runtime_checkable
class PositionObserved(Protocol):
    """A simulator whose observation holds the body's ground position, in two named columns (optional)."""

    @property
    def position_observation_columns(self) -> tuple[int, int]:
        """The (x, y) columns; the explorer draws the path a member's own observation recorded."""
        ...


@runtime_checkable
class Perturbable(Protocol):
    """A simulator that rolls policies out from a noisy initial state, to re-evaluate under noise (optional)."""

    @property
    def initial_state_noise(self) -> Mapping[str, tuple[int, ...]]:
        """Each perturbation's name and the per-episode shape of its noise."""
        ...

    def perturbed_rollout(self, controller: Controller, params: PyTree, noise: Mapping[str, Array]) -> Rollout:
        """``rollout`` from start states perturbed by ``noise`` (name -> [B, *shape])."""
        ...


@runtime_checkable
class Task(Protocol):
    """Scores rollouts: a fitness [B] and a task descriptor [B, k] for each policy."""

    @property
    def name(self) -> str:
        """The name it is registered under."""
        ...

    @property
    def needs(self) -> tuple[str, ...]:
        """The Rollout extras it reads; a simulator without them does not serve it."""
        ...

    @property
    def descriptor_low(self) -> tuple[float, ...]:
        """The k lower bounds of its task descriptor."""
        ...

    @property
    def descriptor_high(self) -> tuple[float, ...]:
        """The k upper bounds of its task descriptor."""
        ...

    @property
    def grid_shape(self) -> tuple[int, ...]:
        """The k cell counts of the grid its coverage is counted in."""
        ...

    def evaluate(self, rollout: Rollout) -> tuple[Array, Array]:
        """Each policy's fitness [B] and task descriptor [B, k]."""
        ...


@runtime_checkable
class Labelled(Protocol):
    """A task that names each axis of its task descriptor, for figures and pages (optional)."""

    @property
    def descriptor_labels(self) -> tuple[str, ...]:
        """One label per axis of its grid."""
        ...


@runtime_checkable
class TargetSized(Protocol):
    """A task that sets the container's target size when the run gives none (optional; 5,000 otherwise)."""

    @property
    def default_target_size(self) -> int:
        """The container's target size for a run of this task that gives none."""
        ...


@runtime_checkable
class FitnessBounded(Protocol):
    """A task that declares its lowest fitness, the offset of its QD-score (optional)."""

    @property
    def fitness_low(self) -> float:
        """The lowest fitness it gives: the QD-score counts each member's fitness above it."""
        ...


@runtime_checkable
class Summarised(Protocol):
    """A task that declares scalar summaries of a container, logged at every record (optional)."""

    def summaries(self, descriptors: Any, fitness: Any) -> Mapping[str, float]:
        """Named scalars of a container's task descriptors [N, k] and fitness [N], on the host."""
        ...


@runtime_checkable
class SimulatorFitted(Protocol):
    """A task that sizes itself to the shapes of the simulator's extras when a run is assembled (optional)."""

    def fitted_to(self, extras: Mapping[str, tuple[int, ...]]) -> Any:
        """The task for a simulator recording ``extras`` (name: per-episode shape); a ConfigError when it cannot be."""
        ...


@runtime_checkable
class Encoder(Protocol):
    """Learns a latent code [B, latent_dim] of observations [B, T, S]; trains on the host."""

    @property
    def latent_dim(self) -> int:
        """The length of the latent code."""
        ...

    def init(self, key: PRNGKey, observation_shape: tuple[int, int]) -> PyTree:
        """A fresh encoder state for observations of ``observation_shape`` (T, S)."""
        ...

    def train(self, state: PyTree, observations: Array, valid: Array, key: PRNGKey) -> tuple[PyTree, float]:
        """The state trained on the ``valid`` rows of ``observations`` [N, T, S], and its final loss; on the host."""
        ...

    def encode(self, state: PyTree, observations: Array) -> Array:
        """The latent codes [B, latent_dim] of ``observations`` [B, T, S]."""
        ...


@runtime_checkable
class Descriptor(Protocol):
    """Turns evaluations into features [B, dimension]; the BD, standardised if ``standardised``."""

    @property
    def dimension(self) -> int:
        """The length of a feature vector, and so of the BD."""
        ...

    @property
    def encoder(self) -> Encoder | None:
        """The encoder it trains and describes with, or None."""
        ...

    @property
    def standardised(self) -> bool:
        """True: the engine centres each feature and divides it by its std over the container (AURORA)."""
        ...

    def describe(self, evaluation: Evaluation, encoder_state: PyTree | None) -> Array:
        """The features [B, dimension] of a batch of evaluations."""
        ...


@runtime_checkable
class Gridded(Protocol):
    """A descriptor whose BDs come with a grid, which a grid container uses unless told otherwise (optional)."""

    @property
    def grid(self) -> Grid:
        """The grid of its BD space: bounds and cells per axis."""
        ...


@runtime_checkable
class ObservationKeeping(Protocol):
    """A descriptor that says whether the container keeps its members' observations (optional)."""

    @property
    def needs_member_observations(self) -> bool:
        """Whether members' observations are kept; without it, kept when there is an encoder to train."""
        ...


@runtime_checkable
class Container(Protocol):
    """Holds the population and decides which offspring enter it."""

    def init(self, genotype_size: int, descriptor_size: int, evaluation: Evaluation, capacity: int) -> PyTree:
        """An empty container's state for ``capacity`` members shaped like ``evaluation``'s rows."""
        ...

    def add(
        self,
        state: PyTree,
        genotypes: Array,
        descriptors: Array,
        fitness: Array,
        evaluation: Evaluation,
    ) -> tuple[PyTree, AddInfo]:
        """Offer a batch of candidates [B, ...]; the new state, and per candidate whether it was added."""
        ...

    def rebuild(self, state: PyTree, descriptors: Array, evaluation: Evaluation) -> PyTree:
        """Empty the container and add every member again with ``descriptors`` (the
        members' BDs after the descriptor space moved), ``evaluation`` their records."""
        ...

    def population(self, state: PyTree) -> Population:
        """Every slot of the container and which are occupied: all the core reads of it."""
        ...


@runtime_checkable
class SizeControlled(Protocol):
    """A container whose novelty threshold is steered toward a target size (optional)."""

    @property
    def target_size(self) -> int:
        """The size the control steers the container toward."""
        ...

    def calibrate(self, state: PyTree, descriptors: Array, valid: Array) -> PyTree:
        """The threshold set from the extent of ``descriptors`` (at the first encoder update)."""
        ...

    def control_size(self, state: PyTree) -> PyTree:
        """The threshold moved toward the target size, once an iteration."""
        ...

    def threshold(self, state: PyTree) -> Array:
        """The novelty threshold now (l, logged at every record)."""
        ...


@runtime_checkable
class Growable(Protocol):
    """A container whose capacity the engine grows on the host before it fills (optional)."""

    @property
    def initial_capacity(self) -> int:
        """The capacity ``init`` is given."""
        ...

    def grow(self, state: PyTree, capacity: int) -> PyTree:
        """The same members with room for ``capacity``; on the host, between compiled chunks."""
        ...


@runtime_checkable
class Selector(Protocol):
    """Draws ``count`` parent genotypes [count, G] from the container's population."""

    def select(self, key: PRNGKey, population: Population, count: int) -> Array:
        """``count`` parent genotypes drawn from the occupied slots of ``population``."""
        ...


@runtime_checkable
class Variation(Protocol):
    """Makes offspring genotypes [B, G] in [0, 1] from parent genotypes [B, G]."""

    def vary(self, key: PRNGKey, parents: Array) -> Array:
        """One offspring per parent, in [0, 1]."""
        ...


class RunView(Protocol):
    """What a reporter sees of a run, read-only: its settings, components, directory and records."""

    @property
    def config(self) -> Any:
        """The resolved RunConfig (aurora_core.assembly.config)."""
        ...

    @property
    def components(self) -> Any:
        """The run's Components (aurora_core.algorithm.components)."""
        ...

    @property
    def run_dir(self) -> Path:
        """The run directory."""
        ...

    @property
    def iteration(self) -> int:
        """The iterations completed."""
        ...

    @property
    def records(self) -> Sequence[Mapping[str, Any]]:
        """Every record so far."""
        ...

    @property
    def resumed_from(self) -> int | None:
        """The checkpoint's iteration, for a resumed run; None otherwise."""
        ...

    @property
    def wall_s(self) -> float:
        """Seconds since the run (or this resumption) started."""
        ...

    def arrays(self) -> Mapping[str, Any]:
        """The population's archive.npz arrays now."""
        ...

    def description(self) -> dict[str, Any]:
        """config.json's content."""
        ...


@runtime_checkable
class Reporter(Protocol):
    """Receives a run's records and state as it goes, on the host: files, logs, progress."""

    def start(self, run: RunView) -> None:
        """Called once before the first record, also when a run resumes."""
        ...

    def report(self, record: dict[str, Any], run: RunView) -> None:
        """Called with each record as it comes."""
        ...

    def finish(self, run: RunView, interrupted: bool) -> None:
        """Called once at the end, ``interrupted`` when the run stopped early."""
        ...

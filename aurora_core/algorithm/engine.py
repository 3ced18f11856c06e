"""The AURORA algorithm: pure steps that return ``(state, metrics)``.

An iteration is three compiled programs: ``ask`` selects and varies, ``evaluate``
rolls out, scores with every task and describes, and ``tell`` adds, controls the size
(when the container is size-controlled) and every ``container_update_every``
iterations re-describes and re-adds the whole container. ``evaluate`` is one program,
the same for the run's offspring, its initial population and every replay of a
member: a policy's fitness, task descriptors and features
do not depend on where it was evaluated (docs/reevaluation.md). Encoder training (on
the host) re-encodes and rebuilds. All run state is one pytree, ``RunState``,
PRNG key included. aurora_core.algorithm.evolution.chunks decides when each runs.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, cast

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from aurora_core.algorithm.components import Components
from aurora_core.algorithm.standardisation import feature_statistics, standardised
from aurora_core.protocols import Controller, Growable, ObservationKeeping, Perturbable, SizeControlled
from aurora_core.records import AddInfo, Evaluation, Population, Rollout

CONTAINER_UPDATE_EVERY = 10  # T_C of the paper
# The fewest rows evaluated at once. XLA's CPU kernels round differently for small
# batches (measured: brax rollouts and conv-encoder features of 5 or 8 rows differ
# from those of 64, while 37, 64 and 128 rows agree), so a smaller batch is padded to
# this many rows and a policy's evaluation is the same at any batch size.
EVALUATED_ROWS = 64
# The perturbations every run can have, whatever its simulator: Gaussian noise on the
# genotype before decoding, and on every action the controller gives. A Perturbable
# simulator adds its own, on the initial state.
GENOTYPE_NOISE, ACTION_NOISE = "genotype", "actions"
# What a sampling run folds into its key to draw its evaluation noise: the key's own
# stream (selection, variation, training) stays what it is at one sample.
NOISE_STREAM = 0x5A
# Evaluation noise: each perturbation's name and its standard deviation.
Noise = tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class Sampling:
    """Search under noise, the *sampling* approach of Flageat & Cully (2023): each
    policy the run evaluates runs ``samples`` times under ``scales`` (each perturbation's
    name and standard deviation), and the container sees the medians of its fitness,
    task descriptors and features (``medians_of_samples``)."""

    samples: int
    scales: Noise


class RunState(struct.PyTreeNode):
    archive: Any  # the container's state
    encoder: Any
    key: jax.Array
    iteration: jax.Array  # int32: iterations completed
    evaluations: jax.Array  # int32: policies evaluated, the initial population included


def _step_metrics(info: AddInfo, evaluation: Evaluation) -> dict[str, jax.Array]:
    return {"added": info.added, "replaced": info.replaced, "invalid": (~evaluation.valid).sum()}


@dataclass(frozen=True)
class Engine:
    """One configured AURORA (or HC / MeS) run; hashable, so its methods jit with it static.

    ``init``, ``run_chunk`` and ``update_encoder`` return ``(state, metrics)`` and do no
    I/O; aurora_core.algorithm.evolution decides when to call them, and the runner hands
    what they return to the reporters.
    """

    components: Components
    batch_size: int
    chunk_length: int
    container_update_every: int = CONTAINER_UPDATE_EVERY
    sampling: Sampling | None = None

    @property
    def evaluations_per_policy(self) -> int:
        return 1 if self.sampling is None else self.sampling.samples

    @property
    def uses_encoder(self) -> bool:
        return self.components.encoder is not None

    @property
    def keeps_observations(self) -> bool:
        """Whether the container stores its members' observations: as the descriptor
        says (``needs_member_observations``), else when it has an encoder to train."""
        descriptor = self.components.descriptor
        if isinstance(descriptor, ObservationKeeping):
            return bool(descriptor.needs_member_observations)
        return descriptor.encoder is not None

    def population(self, state: RunState) -> Population:
        return self.components.container.population(state.archive)

    # -- the maths (jit-safe) -------------------------------------------------
    def evaluate(
        self, genotypes: jax.Array, encoder_state, noise: Noise = (), key: jax.Array | None = None
    ) -> tuple[Evaluation, jax.Array]:
        """Evaluate genotypes [B, G]: simulate each, score it with every task and
        describe it; the Evaluation ([B] rows) and the run task's fitness [B].

        Without ``noise``: the one compiled program that evaluates every policy of a run
        (its initial population and offspring) and every replay of one, so that a
        policy's evaluation does not depend on where it was made (a batch of fewer than
        EVALUATED_ROWS is padded to it, and cut back). With ``noise``, pairs of a
        perturbation's name and its standard deviation
        (aurora_core.algorithm.reevaluation names them) drawn from ``key``,
        independently per row."""
        if not noise:
            return on_rows(lambda rows: self._exact_jit(rows, encoder_state), genotypes, EVALUATED_ROWS)
        if key is None:
            raise ValueError("an evaluation under noise needs the key that draws it")
        return self._noisy_jit(genotypes, encoder_state, key, tuple(noise))

    def evaluate_own(self, genotypes: jax.Array, encoder_state, key: jax.Array) -> tuple[Evaluation, jax.Array]:
        """How the run evaluates the policies it makes: ``evaluate``, or with
        ``sampling`` the medians of noisy samples drawn from ``key``."""
        if self.sampling is None:
            return self.evaluate(genotypes, encoder_state)
        return self._sampled_jit(genotypes, encoder_state, jax.random.fold_in(key, NOISE_STREAM))

    @functools.partial(jax.jit, static_argnums=0)
    def _exact_jit(self, genotypes: jax.Array, encoder_state) -> tuple[Evaluation, jax.Array]:
        """The evaluation without noise, spread over the local devices, one shard of
        the batch each."""
        return on_rows(
            lambda rows: over_local_devices(self._evaluate_shard, rows.shape[0])(rows, encoder_state),
            genotypes,
            EVALUATED_ROWS,
        )

    def _evaluate_shard(self, genotypes: jax.Array, encoder_state) -> tuple[Evaluation, jax.Array]:
        a = self.components
        return self._scored(a.simulator.rollout(a.controller, a.controller.decode(genotypes)), encoder_state)

    def _scored(self, rollout: Rollout, encoder_state) -> tuple[Evaluation, jax.Array]:
        """A batch's rollout scored by every task and described: its Evaluation, and
        the run task's fitness."""
        a = self.components
        fitness, descriptors = {}, {}
        for task in a.tasks:
            fitness[task.name], descriptors[task.name] = task.evaluate(rollout)
        evaluation = Evaluation(rollout.observation, fitness, descriptors, rollout.valid)
        features = a.descriptor.describe(evaluation, encoder_state)
        evaluation = evaluation.replace(features=features)
        if not self.keeps_observations:
            # Only the container keeps the evaluation from here on: no time samples.
            evaluation = evaluation.replace(observation=evaluation.observation[:, :0])
        return evaluation, fitness[a.task.name]

    @functools.partial(jax.jit, static_argnums=(0, 4))
    def _noisy_jit(self, genotypes: jax.Array, encoder_state, key: jax.Array, noise: Noise):
        return on_rows(lambda rows: self._perturbed(rows, encoder_state, key, noise), genotypes, EVALUATED_ROWS)

    @functools.partial(jax.jit, static_argnums=0)
    def _sampled_jit(self, genotypes: jax.Array, encoder_state, key: jax.Array) -> tuple[Evaluation, jax.Array]:
        """A sampling run's evaluation: each genotype [B, G] run K times under the
        run's noise (``key`` draws it), reduced to one Evaluation per genotype."""
        sampling = cast(Sampling, self.sampling)
        rows = jnp.tile(genotypes, (sampling.samples, 1))  # [K * B, G], sample-major
        evaluation, _ = on_rows(lambda r: self._perturbed(r, encoder_state, key, sampling.scales), rows, EVALUATED_ROWS)
        evaluation = medians_of_samples(evaluation, sampling.samples)
        return evaluation, evaluation.task_fitness[self.components.task.name]

    def _perturbed(self, genotypes, encoder_state, key, noise: Noise) -> tuple[Evaluation, jax.Array]:
        a = self.components
        scales = dict(noise)
        genotype_key, action_key, state_key = jax.random.split(key, 3)
        if scales.get(GENOTYPE_NOISE):
            genotypes = genotypes + scales[GENOTYPE_NOISE] * jax.random.normal(genotype_key, genotypes.shape)
        params, controller = a.controller.decode(genotypes), cast(Controller, a.controller)
        if scales.get(ACTION_NOISE):
            controller = cast(Controller, NoisyActions(a.controller, float(scales[ACTION_NOISE])))
            params = (params, jax.random.split(action_key, genotypes.shape[0]))
        initial = {name: scale for name, scale in scales.items() if name not in (GENOTYPE_NOISE, ACTION_NOISE)}
        if initial and isinstance(a.simulator, Perturbable):
            shapes = a.simulator.initial_state_noise
            drawn = {
                name: scale
                * jax.random.normal(jax.random.fold_in(state_key, index), (genotypes.shape[0], *shapes[name]))
                for index, (name, scale) in enumerate(sorted(initial.items()))
            }
            rollout = a.simulator.perturbed_rollout(controller, params, drawn)
        else:
            rollout = a.simulator.rollout(controller, params)
        return self._scored(rollout, encoder_state)

    def standardise(self, features: jax.Array, reference: jax.Array, mask: jax.Array) -> jax.Array:
        """The BDs of ``features``: standardised with the statistics of ``reference[mask]``
        when the descriptor asks for it (AURORA, as the original), else unchanged."""
        if not self.components.descriptor.standardised:
            return features
        return standardised(features, *feature_statistics(reference, mask))

    def describe_offspring(self, evaluation: Evaluation, population: Population) -> jax.Array:
        """Offspring BDs, standardised over the container's current members (over the
        offspring themselves while the container holds fewer than two)."""
        if not self.components.descriptor.standardised:
            return evaluation.cached_features
        of_container = feature_statistics(population.evaluation.cached_features, population.occupied)
        of_offspring = feature_statistics(evaluation.cached_features, evaluation.valid)
        mean, std = (jnp.where(population.size >= 2, c, o) for c, o in zip(of_container, of_offspring, strict=True))
        return standardised(evaluation.cached_features, mean, std)

    def describe_members(self, population: Population) -> jax.Array:
        """Every member's BD, from its cached features."""
        features = population.evaluation.cached_features
        return self.standardise(features, features, population.occupied)

    def rebuild(self, archive):
        population = self.components.container.population(archive)
        return self.components.container.rebuild(archive, self.describe_members(population), population.evaluation)

    def ask(self, state: RunState) -> tuple[RunState, jax.Array]:
        """Select parents and vary them: the state with its key advanced, and the
        offspring genotypes [batch, G]."""
        a = self.components
        key, select_key, vary_key = jax.random.split(state.key, 3)
        parents = a.selector.select(select_key, self.population(state), self.batch_size)
        return state.replace(key=key), a.variation.vary(vary_key, parents)

    def tell(
        self, state: RunState, offspring: jax.Array, evaluation: Evaluation, fitness: jax.Array
    ) -> tuple[RunState, dict[str, jax.Array]]:
        """Add evaluated offspring; control the size; rebuild every T_C iterations."""
        a = self.components
        descriptors = self.describe_offspring(evaluation, self.population(state))
        archive, info = a.container.add(state.archive, offspring, descriptors, fitness, evaluation)
        if isinstance(a.container, SizeControlled):
            archive = a.container.control_size(archive)
        iteration = state.iteration + 1
        archive = jax.lax.cond(
            iteration % self.container_update_every == 0,
            self.rebuild,
            lambda arc: arc,
            archive,
        )
        evaluations = state.evaluations + self.batch_size * self.evaluations_per_policy
        state = state.replace(archive=archive, iteration=iteration, evaluations=evaluations)
        return state, _step_metrics(info, evaluation)

    ask_jit = jax.jit(ask, static_argnums=0)
    tell_jit = jax.jit(tell, static_argnums=0)

    def iteration_step(self, state: RunState) -> tuple[RunState, dict[str, jax.Array]]:
        """One iteration: ask, evaluate, tell, each its own compiled program."""
        state, offspring = self.ask_jit(state)
        evaluation, fitness = self.evaluate_own(offspring, state.encoder, state.key)
        return self.tell_jit(state, offspring, evaluation, fitness)

    def run_chunk(self, state: RunState, length: int) -> tuple[RunState, dict[str, jax.Array]]:
        """``length`` iterations; the metrics of each, stacked ([length] per name).

        Not one fused program: evaluation inside a fused loop compiles to another
        program than a replay's, and brax's results then differ from the replay's
        (docs/reevaluation.md). The loop's three dispatches per iteration cost little
        beside a rollout (docs/benchmarks.md)."""
        steps = []
        for _ in range(length):
            state, metrics = self.iteration_step(state)
            steps.append(metrics)
        return state, {name: jnp.stack([m[name] for m in steps]) for name in steps[0]}

    @functools.partial(jax.jit, static_argnums=0)
    def _reencode_jit(self, population: Population, encoder_state):
        """Every member's evaluation with its features recomputed, and their BDs."""
        features = self.components.descriptor.describe(population.evaluation, encoder_state)
        evaluation = population.evaluation.replace(features=features)
        return evaluation, self.describe_members(population.replace(evaluation=evaluation))

    @functools.partial(jax.jit, static_argnums=0)
    def _rebuild_jit(self, archive, descriptors, evaluation):
        return self.components.container.rebuild(archive, descriptors, evaluation)

    @functools.partial(jax.jit, static_argnums=0)
    def _add_jit(self, archive, genotypes, descriptors, fitness, evaluation):
        return self.components.container.add(archive, genotypes, descriptors, fitness, evaluation)

    # -- host-side events ---------------------------------------------------------
    def init(self, seed: int) -> tuple[RunState, dict[str, Any]]:
        """Evaluate 2 x batch random genotypes, set l from their spread, and add them."""
        a = self.components
        key = jax.random.PRNGKey(seed)
        key, encoder_key = jax.random.split(key)
        encoder_state = a.encoder.init(encoder_key, a.simulator.observation_shape) if a.encoder else None
        batches = []
        for _ in range(2):
            key, genotype_key = jax.random.split(key)
            genotypes = jax.random.uniform(genotype_key, (self.batch_size, a.controller.genotype_size))
            batches.append((genotypes, *self.evaluate_own(genotypes, encoder_state, genotype_key)))
        state, counts = self.start_jit(encoder_state, key, tuple(batches))
        return state, {name: int(count) for name, count in counts.items()}

    @functools.partial(jax.jit, static_argnums=0)
    def start_jit(
        self, encoder_state, key: jax.Array, batches: tuple[tuple[jax.Array, Evaluation, jax.Array], ...]
    ) -> tuple[RunState, dict[str, jax.Array]]:
        """``start``, compiled: one program instead of one per operation of the
        standardisation, the calibration and the first adds."""
        return self.start(encoder_state, key, batches)

    def start(
        self, encoder_state, key: jax.Array, batches: tuple[tuple[jax.Array, Evaluation, jax.Array], ...]
    ) -> tuple[RunState, dict[str, jax.Array]]:
        """The first state from the evaluated initial ``batches`` (genotypes, Evaluation,
        fitness), each ``batch_size`` rows: a new container, calibrated when it is
        size-controlled, holding them; and how many were added, replaced and invalid."""
        a = self.components
        # Room for a full chunk of accepted offspring beyond the default capacity, so
        # that ensure_room (and the recompilation a larger archive costs) stays rare.
        room = 2 * self.chunk_length * self.batch_size
        capacity = room + (a.container.initial_capacity if isinstance(a.container, Growable) else 0)
        archive = a.container.init(a.controller.genotype_size, a.descriptor.dimension, batches[0][1], capacity)
        # The container is empty: the initial population is its own reference.
        all_features = jnp.concatenate([b[1].cached_features for b in batches])
        all_valid = jnp.concatenate([b[1].valid for b in batches])
        all_descriptors = self.standardise(all_features, all_features, all_valid)
        if isinstance(a.container, SizeControlled):
            archive = a.container.calibrate(archive, all_descriptors, all_valid)
        counts = {"added": jnp.int32(0), "replaced": jnp.int32(0), "invalid": (~all_valid).sum()}
        for index, (genotypes, evaluation, fitness) in enumerate(batches):
            descriptors = all_descriptors[index * self.batch_size : (index + 1) * self.batch_size]
            archive, info = self._add_jit(archive, genotypes, descriptors, fitness, evaluation)
            counts["added"] = counts["added"] + info.added
            counts["replaced"] = counts["replaced"] + info.replaced
        state = RunState(
            archive=archive,
            encoder=encoder_state,
            key=key,
            iteration=jnp.int32(0),
            evaluations=jnp.int32(len(batches) * self.batch_size * self.evaluations_per_policy),
        )
        return state, counts

    def state_template(self) -> RunState:
        """A RunState of this run's structure, to restore a checkpoint into; its values
        are placeholders, and nothing is compiled or simulated."""
        a = self.components
        genotypes = jax.ShapeDtypeStruct((self.batch_size, a.controller.genotype_size), jnp.float32)
        encoder_state = a.encoder.init(jax.random.PRNGKey(0), a.simulator.observation_shape) if a.encoder else None
        evaluation, _ = jax.eval_shape(self.evaluate, genotypes, encoder_state)
        archive = jax.eval_shape(
            lambda e: a.container.init(a.controller.genotype_size, a.descriptor.dimension, e, 1), evaluation
        )
        return RunState(
            archive=archive,
            encoder=encoder_state,
            key=jax.random.PRNGKey(0),
            iteration=jnp.int32(0),
            evaluations=jnp.int32(0),
        )

    def update_encoder(self, state: RunState, first: bool) -> tuple[RunState, dict[str, Any]]:
        """Retrain on the stored observations, re-encode everything, rebuild the container."""
        a = self.components
        if a.encoder is None:
            raise ValueError("update_encoder needs a descriptor with an encoder")
        key, train_key = jax.random.split(state.key)
        archive, population = state.archive, self.population(state)
        size_before = int(population.size)
        encoder_state, loss = a.encoder.train(
            state.encoder, population.evaluation.observation, population.occupied, train_key
        )
        evaluation, descriptors = self._reencode_jit(population, encoder_state)
        # l is recomputed at the first update only, as the original: the standardised
        # codes keep the scale of the descriptor space from one encoder to the next.
        if first and isinstance(a.container, SizeControlled):
            archive = a.container.calibrate(archive, descriptors, population.occupied)
        archive = self._rebuild_jit(archive, descriptors, evaluation)
        state = state.replace(archive=archive, encoder=encoder_state, key=key)
        return state, {"encoder_loss": float(loss), "archive_size_before_update": size_before}

    def ensure_room(self, state: RunState, iterations: int) -> RunState:
        """Grow a growable container before a chunk could fill it: no valid individual
        is ever turned away for lack of room."""
        container = self.components.container
        if not isinstance(container, Growable):
            return state
        population = self.population(state)
        capacity = population.occupied.shape[0]
        needed = int(population.size) + iterations * self.batch_size
        if needed <= capacity:
            return state
        return self.grown(state, max(needed, 2 * capacity))

    def grown(self, state: RunState, capacity: int) -> RunState:
        """The state with its container grown to ``capacity`` slots (if it can grow)."""
        container = self.components.container
        if not isinstance(container, Growable):
            return state
        return state.replace(archive=container.grow(state.archive, capacity))


def over_local_devices(function: Callable, batch_size: int) -> Callable:
    """``function(batch, context)`` run as one shard of the batch per local device, so
    that a machine with several GPUs evaluates on all of them; ``context`` (the
    encoder state) is copied to each. The most devices that divide the batch are used;
    on one device ``function`` is returned as it is."""
    devices = jax.local_devices()
    count = max(n for n in range(1, len(devices) + 1) if batch_size % n == 0)
    if count == 1:
        return function
    from jax.sharding import Mesh, PartitionSpec

    mesh = Mesh(np.array(devices[:count]), ("batch",))
    return jax.shard_map(
        function,
        mesh=mesh,
        in_specs=(PartitionSpec("batch"), PartitionSpec()),
        out_specs=PartitionSpec("batch"),
        check_vma=False,
    )


def on_rows(function: Callable, batch: Any, rows: int) -> Any:
    """``function(batch)`` computed on at least ``rows`` rows: a smaller batch (every
    leaf's leading axis) is padded with copies of its first row, and the result cut
    back to the batch's own rows."""
    size = jax.tree.leaves(batch)[0].shape[0]
    if size >= rows:
        return function(batch)
    return _first_rows(function(_padded(batch, rows)), size)


# Compiled, so that padding a batch and cutting back its result (an Evaluation of many
# leaves) is one program each, not one small eager program per leaf and operation.
@functools.partial(jax.jit, static_argnums=1)
def _padded(batch: Any, rows: int) -> Any:
    size = jax.tree.leaves(batch)[0].shape[0]
    return jax.tree.map(
        lambda leaf: jnp.concatenate([leaf, jnp.broadcast_to(leaf[:1], (rows - size, *leaf.shape[1:]))]), batch
    )


@functools.partial(jax.jit, static_argnums=1)
def _first_rows(result: Any, size: int) -> Any:
    return jax.tree.map(lambda leaf: leaf[:size], result)


@dataclass(frozen=True)
class NoisyActions:
    """``controller`` whose every action gets Gaussian noise of ``scale``; its params
    are the controller's and one PRNG key per episode, so each episode draws its own."""

    controller: Any
    scale: float

    def __getattr__(self, name: str) -> Any:
        return getattr(self.controller, name)

    def act(self, params, inputs, t):
        own, key = params
        action = self.controller.act(own, inputs, t)
        # The control step's index, from its time: every step draws anew.
        step = jnp.round(jnp.asarray(t) * 1e4).astype(jnp.int32)
        return action + self.scale * jax.random.normal(jax.random.fold_in(key, step), jnp.shape(action))


def medians_of_samples(evaluation: Evaluation, samples: int) -> Evaluation:
    """K samples of B policies (rows sample-major, [K * B, ...]) as one Evaluation of B:
    the median fitness and task descriptor per task and the median features, valid
    when every sample is. Each policy keeps the observation of its sample whose
    features lie nearest the median features (the *medoid*): an encoder retrained
    later re-describes the policy from that sample."""

    def per_sample(leaf: jax.Array) -> jax.Array:
        return leaf.reshape(samples, leaf.shape[0] // samples, *leaf.shape[1:])

    def median(leaf: jax.Array) -> jax.Array:
        return jnp.median(per_sample(leaf), axis=0)

    features = per_sample(evaluation.cached_features)
    median_features = jnp.median(features, axis=0)
    medoid = jnp.argmin(((features - median_features) ** 2).reshape(samples, features.shape[1], -1).sum(-1), axis=0)
    observation = per_sample(evaluation.observation)
    return Evaluation(
        observation=jnp.take_along_axis(observation, medoid[None, :, None, None], axis=0)[0],
        task_fitness={name: median(value) for name, value in evaluation.task_fitness.items()},
        task_descriptor={name: median(value) for name, value in evaluation.task_descriptor.items()},
        valid=per_sample(evaluation.valid).all(axis=0),
        features=median_features,
    )


def chunk_length(log_every: int, container_update_every: int = CONTAINER_UPDATE_EVERY) -> int:
    """Iterations per jitted chunk: every host event falls on a chunk boundary."""
    return math.gcd(log_every, container_update_every)

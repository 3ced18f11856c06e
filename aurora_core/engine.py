"""The AURORA loop: jitted chunks of iterations between host events.

The jitted step owns the maths: select, vary, roll out, score with every task,
describe, add, control the size, and every ``container_update_every`` iterations
re-describe and re-add the whole container. The host loop owns time: logging,
encoder training on its schedule (then re-encoding and rebuilding), and writing the
run directory. All run state is one pytree, :class:`RunState`, PRNG key included.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from flax import struct

from aurora_core import metrics, rundir
from aurora_core.assembly import Assembly
from aurora_core.config import RunConfig
from aurora_core.records import Evaluation
from aurora_core.schedule import encoder_update_iterations
from aurora_core.watchdog import Watchdog

CONTAINER_UPDATE_EVERY = 10  # T_C of the paper


class RunState(struct.PyTreeNode):
    archive: Any
    encoder: Any
    key: jax.Array
    iteration: jax.Array  # int32: iterations completed
    evaluations: jax.Array  # int32: policies evaluated, the initial population included


@dataclass(frozen=True)
class Engine:
    """One configured AURORA (or HC / MeS) run; hashable, so its methods jit with it static."""

    assembly: Assembly
    batch_size: int
    chunk_length: int
    container_update_every: int = CONTAINER_UPDATE_EVERY

    @property
    def uses_encoder(self) -> bool:
        return self.assembly.encoder is not None

    # -- the maths (jit-safe) -------------------------------------------------
    def evaluate(self, genotypes: jax.Array, encoder_state) -> tuple[Evaluation, jax.Array]:
        """Roll out genotypes [B, G]; score them with every task; compute their features.
        Spread over the local devices, one shard of the batch each."""
        return over_local_devices(self._evaluate_shard, genotypes.shape[0])(genotypes, encoder_state)

    def _evaluate_shard(self, genotypes: jax.Array, encoder_state) -> tuple[Evaluation, jax.Array]:
        a = self.assembly
        rollout = a.simulator.rollout(a.controller, a.controller.decode(genotypes))
        fitness, descriptors = {}, {}
        for task in a.tasks:
            fitness[task.name], descriptors[task.name] = task.evaluate(rollout)
        evaluation = Evaluation(rollout.observation, fitness, descriptors, rollout.valid)
        features = a.descriptor.describe(evaluation, encoder_state)
        return evaluation.replace(features=features), fitness[a.task.name]

    def standardise(self, features: jax.Array, reference: jax.Array, mask: jax.Array) -> jax.Array:
        """The BDs of ``features``: standardised with the statistics of ``reference[mask]``
        when the descriptor asks for it (AURORA, as the original), else unchanged."""
        if not self.assembly.descriptor.standardised:
            return features
        return standardised(features, *feature_statistics(reference, mask))

    def describe_offspring(self, evaluation: Evaluation, archive) -> jax.Array:
        """Offspring BDs, standardised over the container's current members (over the
        offspring themselves while the container holds fewer than two)."""
        if not self.assembly.descriptor.standardised:
            return evaluation.features
        of_container = feature_statistics(archive.evaluation.features, archive.occupied)
        of_offspring = feature_statistics(evaluation.features, evaluation.valid)
        mean, std = (jnp.where(archive.size >= 2, c, o) for c, o in zip(of_container, of_offspring))
        return standardised(evaluation.features, mean, std)

    def describe_archive(self, archive) -> jax.Array:
        """Every stored individual's BD, from its cached features."""
        return self.standardise(archive.evaluation.features, archive.evaluation.features, archive.occupied)

    def rebuild(self, archive):
        return self.assembly.container.rebuild(archive, self.describe_archive(archive))

    def step(self, state: RunState) -> RunState:
        a = self.assembly
        key, select_key, vary_key = jax.random.split(state.key, 3)
        parents = a.selector.select(select_key, state.archive, self.batch_size)
        offspring = a.variation.vary(vary_key, parents)
        evaluation, fitness = self.evaluate(offspring, state.encoder)
        descriptors = self.describe_offspring(evaluation, state.archive)
        archive = a.container.add(state.archive, offspring, descriptors, fitness, evaluation)
        archive = a.container.control_size(archive)
        iteration = state.iteration + 1
        archive = jax.lax.cond(
            iteration % self.container_update_every == 0, self.rebuild, lambda arc: arc, archive,
        )
        return state.replace(
            archive=archive, key=key, iteration=iteration,
            evaluations=state.evaluations + self.batch_size,
        )

    @functools.partial(jax.jit, static_argnums=(0, 2))
    def run_chunk(self, state: RunState, length: int) -> RunState:
        return jax.lax.scan(lambda s, _: (self.step(s), None), state, None, length=length)[0]

    @functools.partial(jax.jit, static_argnums=0)
    def _evaluate_jit(self, genotypes, encoder_state):
        return self.evaluate(genotypes, encoder_state)

    @functools.partial(jax.jit, static_argnums=0)
    def _reencode_jit(self, archive, encoder_state):
        """The archive with every stored individual's features recomputed, and their BDs."""
        features = self.assembly.descriptor.describe(archive.evaluation, encoder_state)
        archive = archive.replace(evaluation=archive.evaluation.replace(features=features))
        return archive, self.describe_archive(archive)

    @functools.partial(jax.jit, static_argnums=0)
    def _rebuild_jit(self, archive):
        return self.rebuild(archive)

    @functools.partial(jax.jit, static_argnums=0)
    def _add_jit(self, archive, genotypes, descriptors, fitness, evaluation):
        return self.assembly.container.add(archive, genotypes, descriptors, fitness, evaluation)

    # -- host-side events ---------------------------------------------------------
    def init(self, seed: int) -> RunState:
        """Evaluate 2 x batch random genotypes, set l from their spread, and add them."""
        a = self.assembly
        key = jax.random.PRNGKey(seed)
        key, encoder_key = jax.random.split(key)
        encoder_state = (
            a.encoder.init(encoder_key, a.simulator.observation_shape) if self.uses_encoder else None
        )
        batches = []
        for _ in range(2):
            key, genotype_key = jax.random.split(key)
            genotypes = jax.random.uniform(
                genotype_key, (self.batch_size, a.controller.genotype_size)
            )
            batches.append((genotypes, *self._evaluate_jit(genotypes, encoder_state)))
        # Room for a full chunk of accepted offspring beyond the default capacity, so
        # that ensure_room (and the recompilation a larger archive costs) stays rare.
        capacity = a.container.initial_capacity + 2 * self.chunk_length * self.batch_size
        archive = a.container.init(
            a.controller.genotype_size, a.descriptor.dimension, batches[0][1], capacity
        )
        # The container is empty: the initial population is its own reference.
        all_features = jnp.concatenate([b[1].features for b in batches])
        all_valid = jnp.concatenate([b[1].valid for b in batches])
        all_descriptors = self.standardise(all_features, all_features, all_valid)
        archive = a.container.calibrate(archive, all_descriptors, all_valid)
        for index, (genotypes, evaluation, fitness) in enumerate(batches):
            descriptors = all_descriptors[index * self.batch_size : (index + 1) * self.batch_size]
            archive = self._add_jit(archive, genotypes, descriptors, fitness, evaluation)
        return RunState(
            archive=archive, encoder=encoder_state, key=key,
            iteration=jnp.int32(0), evaluations=jnp.int32(2 * self.batch_size),
        )

    def update_encoder(self, state: RunState, first: bool) -> tuple[RunState, float]:
        """Retrain on the stored observations, re-encode everything, rebuild the container."""
        a = self.assembly
        key, train_key = jax.random.split(state.key)
        archive = state.archive
        encoder_state, loss = a.encoder.train(
            state.encoder, archive.evaluation.observation, archive.occupied, train_key
        )
        archive, descriptors = self._reencode_jit(archive, encoder_state)
        # l is recomputed at the first update only, as the original: the standardised
        # codes keep the scale of the descriptor space from one encoder to the next.
        if first:
            archive = a.container.calibrate(archive, descriptors, archive.occupied)
        archive = self._rebuild_jit(archive)
        return state.replace(archive=archive, encoder=encoder_state, key=key), loss

    def ensure_room(self, state: RunState, iterations: int) -> RunState:
        """Grow the container before a chunk could fill it: no valid individual is dropped."""
        archive = state.archive
        needed = int(archive.size) + iterations * self.batch_size
        if needed <= archive.capacity:
            return state
        return state.replace(archive=self.assembly.container.grow(archive, max(needed, 2 * archive.capacity)))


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
        function, mesh=mesh, in_specs=(PartitionSpec("batch"), PartitionSpec()),
        out_specs=PartitionSpec("batch"), check_vma=False,
    )


def feature_statistics(features: jax.Array, mask: jax.Array) -> tuple[jax.Array, jax.Array]:
    """Per-dimension mean and standard deviation of ``features[mask]``.

    No epsilon, as the original; a dimension with no spread at all (one member, or
    identical codes) gets a deviation of 1, so it is centred and left unscaled.
    """
    weights = mask.astype(features.dtype)[:, None]
    count = jnp.maximum(weights.sum(), 1.0)
    mean = (features * weights).sum(0) / count
    std = jnp.sqrt((((features - mean) * weights) ** 2).sum(0) / count)
    return mean, jnp.where(std > 0, std, 1.0)


def standardised(features: jax.Array, mean: jax.Array, std: jax.Array) -> jax.Array:
    return (features - mean) / std


def archive_arrays(state: RunState) -> dict[str, np.ndarray]:
    """The archive.npz arrays of the run-directory contract, occupied slots only."""
    archive = state.archive
    size = int(archive.size)
    arrays = {
        "genotype": np.asarray(archive.genotypes[:size]),
        "fitness": np.asarray(archive.fitness[:size]),
        "descriptor": np.asarray(archive.descriptors[:size]),
        "observation": np.asarray(archive.evaluation.observation[:size]),
    }
    for name, values in archive.evaluation.task_descriptor.items():
        arrays[f"task_bd/{name}"] = np.asarray(values[:size])
    for name, values in archive.evaluation.task_fitness.items():
        arrays[f"task_fitness/{name}"] = np.asarray(values[:size])
    return arrays


def iteration_metrics(engine: Engine, state: RunState, arrays: dict[str, np.ndarray]) -> dict[str, Any]:
    record = {
        "iteration": int(state.iteration),
        "evaluations": int(state.evaluations),
        "archive_size": int(state.archive.size),
        "l": float(state.archive.threshold),
        "max_fitness": float(arrays["fitness"].max()) if len(arrays["fitness"]) else None,
    }
    for task in engine.assembly.tasks:
        record[f"coverage/{task.name}"] = metrics.coverage(
            arrays[f"task_bd/{task.name}"], arrays[f"task_fitness/{task.name}"],
            task.descriptor_low, task.descriptor_high, task.grid_shape,
        )
    return record


@dataclass
class RunReport:
    run_dir: Path
    state: RunState
    wall_s: float
    records: list[dict[str, Any]]


def chunk_length(log_every: int, container_update_every: int = CONTAINER_UPDATE_EVERY) -> int:
    """Iterations per jitted chunk: every host event falls on a chunk boundary."""
    return math.gcd(log_every, container_update_every)


def run(
    config: RunConfig,
    assembly: Assembly,
    run_dir: Path,
    on_progress: Callable[[dict[str, Any]], None] | None = None,
    watchdog: Watchdog | None = None,
) -> RunReport:
    """Run to ``config.iterations``, writing the run directory as it goes."""
    from tensorboardX import SummaryWriter

    length = chunk_length(config.log_every)
    engine = Engine(assembly, config.batch_size, length)
    rundir.write_config(run_dir, {
        **config.to_dict(),
        "target_size_resolved": assembly.container.target_size,
        "components": dict(assembly.provenance),
        "skipped": list(assembly.skipped),
        "jax": jax.__version__,
    })
    writer = SummaryWriter(str(run_dir / rundir.TENSORBOARD))
    own_watchdog = watchdog is None
    watchdog = watchdog or Watchdog()
    schedule = set(encoder_update_iterations(config.iterations)) if engine.uses_encoder else set()
    started = time.monotonic()
    records: list[dict[str, Any]] = []
    encoder_loss = None

    def wait(what, function, *args):
        with watchdog.waiting(what):
            return jax.block_until_ready(function(*args))

    def images(state, arrays):
        for task in assembly.tasks:
            picture = metrics.grid_image(
                arrays[f"task_bd/{task.name}"], arrays[f"task_fitness/{task.name}"],
                task.descriptor_low, task.descriptor_high, task.grid_shape,
            )
            writer.add_image(f"archive/{task.name}", picture, int(state.iteration), dataformats="HWC")

    state = wait("the initial population (compiles the rollout)", engine.init, config.seed)
    arrays = archive_arrays(state)
    rundir.write_archive(run_dir, arrays)
    saved_at, pictured_at = 0, None  # iterations whose archive and images are written
    try:
        while int(state.iteration) < config.iterations:
            steps = min(length, config.iterations - int(state.iteration))
            state = engine.ensure_room(state, steps)
            first, last = int(state.iteration) + 1, int(state.iteration) + steps
            state = wait(f"iterations {first}-{last}", engine.run_chunk, state, steps)
            iteration = int(state.iteration)
            trained = iteration in schedule
            if trained:
                size_before_update = int(state.archive.size)
                state, encoder_loss = wait(
                    f"encoder training at iteration {iteration}", engine.update_encoder,
                    state, iteration == min(schedule),
                )
            if iteration % config.log_every == 0 or trained or iteration == config.iterations:
                arrays = archive_arrays(state)
                record = iteration_metrics(engine, state, arrays)
                if trained:
                    record["encoder_loss"] = encoder_loss
                    record["archive_size_before_update"] = size_before_update
                elapsed = time.monotonic() - started
                record["elapsed_s"] = round(elapsed, 3)
                record["evals_per_s"] = round(record["evaluations"] / elapsed, 2)
                rundir.append_metrics(run_dir, record)
                for name, value in record.items():
                    if name != "iteration" and isinstance(value, (int, float)):
                        writer.add_scalar(name, value, iteration)
                if trained:
                    images(state, arrays)
                    pictured_at = iteration
                rundir.write_archive(run_dir, arrays)
                saved_at = iteration
                records.append(record)
                if on_progress:
                    on_progress({**record, "encoder_loss": encoder_loss})
            if int(state.archive.dropped):
                raise RuntimeError("the container dropped accepted individuals; this is a bug")
    finally:
        # At the end, or when interrupted: save whatever the last log line did not.
        if int(state.iteration) != saved_at:
            arrays = archive_arrays(state)
            rundir.write_archive(run_dir, arrays)
        if int(state.iteration) != pictured_at:
            images(state, arrays)
        writer.close()
        if own_watchdog:
            watchdog.close()
    return RunReport(run_dir, state, time.monotonic() - started, records)

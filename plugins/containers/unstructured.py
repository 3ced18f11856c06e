"""The unstructured archive of AURORA with container-size control (the original's rules, docs/original.md).

Storage is compact: slots [0, size) are occupied, in insertion order. Candidates are
added one after another inside a ``lax.scan``, each compared with every stored
descriptor, block by block up to the last occupied slot, so memory is O(capacity * d)
and time O(B * size * d): the spare capacity kept for growth costs nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp
from flax import struct

from aurora_core.plugin_api import (
    ADDED,
    REJECTED,
    REPLACED,
    AddInfo,
    ConfigError,
    Evaluation,
    Population,
    deprecated,
    masked_mean,
)


class UnstructuredState(struct.PyTreeNode):
    """The unstructured container's state: its members in slots [0, size), and l."""

    genotypes: jax.Array  # [C, G]
    descriptors: jax.Array  # [C, d]
    fitness: jax.Array  # [C]
    evaluation: Evaluation  # leaves [C, ...]
    size: jax.Array  # int32 scalar
    threshold: jax.Array  # float32 scalar: the novelty threshold l

    @property
    def capacity(self) -> int:
        return self.fitness.shape[0]

    @property
    def occupied(self) -> jax.Array:
        return jnp.arange(self.capacity) < self.size


SEARCH_BLOCK = 1024  # stored descriptors compared per step of the nearest-neighbour search


def distances_to(points: jax.Array, point: jax.Array, among: jax.Array) -> jax.Array:
    """The L2 distance from each of ``points`` [N, d] to ``point`` [d]; inf where not ``among``."""
    distance: jax.Array = jnp.linalg.norm(points - point, axis=1)
    return jnp.where(among, distance, jnp.inf)


def nearest_two(descriptors: jax.Array, size: jax.Array, point: jax.Array) -> tuple[jax.Array, jax.Array, jax.Array]:
    """(index, distance) of the stored descriptor nearest ``point`` among slots [0, size),
    and the second-nearest distance; the first index wins a tie, as ``argmin``. inf
    distances while fewer than one (two) are stored."""
    capacity = descriptors.shape[0]
    block = min(SEARCH_BLOCK, capacity)

    def search(i, found):
        best, best_index, second = found
        # The last block may start early, to end at the capacity; its slots the block
        # before already searched are masked out.
        start = jnp.minimum(i * block, capacity - block)
        slots = start + jnp.arange(block)
        rows = jax.lax.dynamic_slice_in_dim(descriptors, start, block)
        searched = (slots >= i * block) & (slots < size)
        distances = distances_to(rows, point, searched)
        index = jnp.argmin(distances)
        nearest, next_nearest = distances[index], jnp.min(distances.at[index].set(jnp.inf))
        closer = nearest < best
        return (
            jnp.where(closer, nearest, best),
            jnp.where(closer, slots[index], best_index),
            jnp.where(closer, jnp.minimum(best, next_nearest), jnp.minimum(second, nearest)),
        )

    blocks = (size + block - 1) // block
    nearest, index, second = jax.lax.fori_loop(
        0, blocks, search, (jnp.float32(jnp.inf), jnp.int32(0), jnp.float32(jnp.inf))
    )
    return index, nearest, second


def _empty_slots(tree, count: int):
    return jax.tree.map(lambda x: jnp.zeros((count, *x.shape[1:]), x.dtype), tree)


def principal_spread(descriptors: jax.Array, valid: jax.Array) -> jax.Array:
    """V^(1/d): the geometric mean of the extents along the principal axes of the valid rows."""
    weights = valid.astype(descriptors.dtype)[:, None]
    centred = (descriptors - masked_mean(descriptors, valid)) * weights
    _, _, axes = jnp.linalg.svd(centred, full_matrices=False)
    projected = centred @ axes.T
    high = jnp.where(weights > 0, projected, -jnp.inf).max(0)
    low = jnp.where(weights > 0, projected, jnp.inf).min(0)
    return jnp.exp(jnp.mean(jnp.log(jnp.clip(high - low, 1e-6, None))))


@dataclass(frozen=True)
class UnstructuredContainer:
    """Novelty threshold l, k-nearest novelty, eps-tolerant replacement, size control.

    Size control is l <- l (1 - K (N_target - |C|)) every iteration, with
    K = size_gain / N_target: the default 0.025 is the original's K = 5e-6 at
    N_target = 5,000, kept for every target.
    """

    target_size: int = 5000
    capacity: int | None = None
    k: int = 15
    eps: float = 0.1
    size_gain: float = 0.025

    def __post_init__(self) -> None:
        if not self.size_gain > 0:
            raise ConfigError(f"size_gain must be positive, got {self.size_gain!r}")
        if self.target_size < 2:
            raise ConfigError(f"target_size must be at least 2, got {self.target_size}")
        if self.capacity is not None and self.capacity <= self.target_size:
            raise ConfigError(
                f"capacity ({self.capacity}) must be above target_size ({self.target_size}); "
                "leave it unset to get twice the target"
            )

    @property
    def initial_capacity(self) -> int:
        return self.capacity if self.capacity is not None else 2 * self.target_size

    @property
    def gain(self) -> float:
        return self.size_gain / self.target_size

    def init(
        self, genotype_size: int, descriptor_size: int, evaluation: Evaluation, capacity: int
    ) -> UnstructuredState:
        """An empty archive of ``capacity`` slots; ``evaluation`` gives leaf shapes and dtypes."""
        return UnstructuredState(
            genotypes=jnp.zeros((capacity, genotype_size)),
            descriptors=jnp.zeros((capacity, descriptor_size)),
            fitness=jnp.full((capacity,), -jnp.inf),
            evaluation=_empty_slots(evaluation, capacity),
            size=jnp.int32(0),
            threshold=jnp.float32(1.0),
        )

    def grow(self, state: UnstructuredState, capacity: int) -> UnstructuredState:
        """The same archive with room for ``capacity`` individuals (host side)."""
        extra = capacity - state.capacity

        def pad(x, fill: float = 0):
            return jnp.concatenate([x, jnp.full((extra, *x.shape[1:]), fill, x.dtype)])

        return state.replace(
            genotypes=pad(state.genotypes),
            descriptors=pad(state.descriptors),
            fitness=pad(state.fitness, -jnp.inf),
            evaluation=jax.tree.map(pad, state.evaluation),
        )

    def calibrate(self, state: UnstructuredState, descriptors: jax.Array, valid: jax.Array) -> UnstructuredState:
        """l = 0.5 (V / N_target)^(1/d), V the volume of the descriptors' principal extents."""
        spread = principal_spread(descriptors, valid)
        return state.replace(threshold=0.5 * spread / self.target_size ** (1 / descriptors.shape[1]))

    def add(
        self,
        state: UnstructuredState,
        genotypes: jax.Array,
        descriptors: jax.Array,
        fitness: jax.Array,
        evaluation: Evaluation,
    ) -> tuple[UnstructuredState, AddInfo]:
        """Add a batch, one candidate after another; invalid ones never enter."""
        candidates = (genotypes, descriptors, fitness, evaluation)
        state, status = jax.lax.scan(self._add_one, state, candidates)
        return state, AddInfo(status)

    def population(self, state: UnstructuredState) -> Population:
        return Population(state.genotypes, state.descriptors, state.fitness, state.evaluation, state.occupied)

    def threshold(self, state: UnstructuredState) -> jax.Array:
        return state.threshold

    def _novelty(self, state: UnstructuredState, distances: jax.Array, skip_nearest: bool) -> jax.Array:
        """Mean distance to the k nearest stored individuals (skipping the point itself)."""
        k = min(self.k, state.capacity - 1)
        nearest = -jax.lax.top_k(-distances, k + 1)[0]
        nearest = nearest[1:] if skip_nearest else nearest[:k]
        finite = jnp.isfinite(nearest)
        return jnp.where(finite, nearest, 0.0).sum() / jnp.maximum(finite.sum(), 1)

    def _add_one(self, state: UnstructuredState, candidate):
        genotype, descriptor, fitness, evaluation = candidate
        threshold = state.threshold
        occupied = state.occupied
        nn, nearest, second = nearest_two(state.descriptors, state.size, descriptor)

        valid = evaluation.valid & jnp.all(jnp.isfinite(descriptor)) & jnp.isfinite(fitness)
        novel = (state.size == 0) | (nearest > threshold)
        crowded = second < (1 - self.eps) * threshold
        competes = valid & ~novel & ~crowded

        def beats_nearest(_):
            # Only candidates that compete pay for the two k-nearest searches.
            distances = distances_to(state.descriptors, descriptor, occupied)
            novelty = self._novelty(state, distances, skip_nearest=False)
            nn_distances = distances_to(state.descriptors, state.descriptors[nn], occupied)
            nn_novelty = self._novelty(state, nn_distances, skip_nearest=True)
            nn_fitness = state.fitness[nn]
            return (
                (fitness >= (1 - jnp.sign(nn_fitness) * self.eps) * nn_fitness)
                & (novelty >= (1 - jnp.sign(nn_novelty) * self.eps) * nn_novelty)
                & ((fitness - nn_fitness) * jnp.abs(nn_novelty) > -(novelty - nn_novelty) * jnp.abs(nn_fitness))
            )

        replace = jax.lax.cond(competes, beats_nearest, lambda _: jnp.bool_(False), None)
        insert = valid & novel
        has_room = state.size < state.capacity
        slot = jnp.where(insert, jnp.minimum(state.size, state.capacity - 1), nn)
        write = replace | (insert & has_room)

        def put(stored, value):
            return stored.at[slot].set(jnp.where(write, value, stored[slot]))

        state = state.replace(
            genotypes=put(state.genotypes, genotype),
            descriptors=put(state.descriptors, descriptor),
            fitness=put(state.fitness, fitness),
            evaluation=jax.tree.map(put, state.evaluation, evaluation),
            size=state.size + (insert & has_room).astype(jnp.int32),
        )
        status = jnp.where(insert & has_room, ADDED, jnp.where(replace, REPLACED, REJECTED))
        return state, status.astype(jnp.int32)

    def rebuild(self, state: UnstructuredState, descriptors: jax.Array, evaluation: Evaluation) -> UnstructuredState:
        """Empty the archive and re-add every stored individual under new descriptors
        (and ``evaluation``, its refreshed record), with l (1 - eps).

        Only the ``size`` occupied slots are visited (a dynamic loop), so a rebuild costs
        O(size * capacity * d), not O(capacity^2 * d).
        """
        empty = state.replace(
            size=jnp.int32(0),
            threshold=state.threshold * (1 - self.eps),
            fitness=jnp.full_like(state.fitness, -jnp.inf),
        )

        def re_add(i, archive):
            candidate = jax.tree.map(lambda x: x[i], (state.genotypes, descriptors, state.fitness, evaluation))
            return self._add_one(archive, candidate)[0]

        rebuilt = jax.lax.fori_loop(0, state.size, re_add, empty)
        return rebuilt.replace(threshold=state.threshold)

    def control_size(self, state: UnstructuredState) -> UnstructuredState:
        """l <- l (1 - K (N_target - |C|)): a container below target lowers its threshold."""
        factor = 1 - self.gain * (self.target_size - state.size.astype(jnp.float32))
        # The floor only guards a user-set size_gain against a negative threshold.
        return state.replace(threshold=state.threshold * jnp.maximum(factor, 0.5))


def __getattr__(name: str):
    # 0.2's name of the state, which named the container's kind, not this container.
    if name == "ArchiveState":
        deprecated("ArchiveState")
        return UnstructuredState
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

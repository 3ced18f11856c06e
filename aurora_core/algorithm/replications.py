"""Several seeds of one configuration in one program (docs/scale.md)."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp

from aurora_core.algorithm.engine import Engine, RunState


def _per_seed(state: RunState) -> tuple[Any, Any, jax.Array]:
    """The parts of a state that differ between seeds; the iteration and evaluation
    counts are shared, since only the seed differs between replications."""
    return state.archive, state.encoder, state.key


@dataclass(frozen=True)
class Replications:
    """``engine`` run for several seeds at once: each chunk is the engine's step
    vmapped over the seeds, so the simulator sees one batch of seeds x batch_size
    (where the components allow vmapping; a GPU is mostly idle at batch 128). Encoder
    updates and growth stay per seed, on the host. Each seed's results are those of
    its own run, up to float rounding. The stacked state has a leading seed axis on
    its archive, encoder and key, and one shared iteration and evaluation count."""

    engine: Engine

    def init(self, seeds: list[int]) -> tuple[RunState, list[dict[str, Any]]]:
        states, metrics = zip(*(self.engine.init(seed) for seed in seeds), strict=True)
        return self.stack(list(states)), list(metrics)

    @functools.partial(jax.jit, static_argnums=(0, 2))
    def run_chunk(self, states: RunState, length: int) -> tuple[RunState, dict[str, jax.Array]]:
        """``length`` iterations of every seed; the metrics stacked [seeds, length] per name."""
        def chunk(archive, encoder, key):
            state = RunState(archive=archive, encoder=encoder, key=key, iteration=states.iteration,
                             evaluations=states.evaluations)
            final, metrics = jax.lax.scan(lambda s, _: self.engine.step(s), state, None, length=length)
            return _per_seed(final), metrics

        (archive, encoder, key), metrics = jax.vmap(chunk)(*_per_seed(states))
        return states.replace(
            archive=archive, encoder=encoder, key=key, iteration=states.iteration + length,
            evaluations=states.evaluations + length * self.engine.batch_size,
        ), metrics

    def update_encoder(self, states: RunState, first: bool) -> tuple[RunState, list[dict[str, Any]]]:
        updated = [self.engine.update_encoder(state, first) for state in self.unstack(states)]
        return self.stack([state for state, _ in updated]), [metrics for _, metrics in updated]

    def ensure_room(self, states: RunState, iterations: int) -> RunState:
        """Room for ``iterations`` more in every seed's container, all of one capacity."""
        grown = [self.engine.ensure_room(state, iterations) for state in self.unstack(states)]
        capacities = [self.engine.population(state).occupied.shape[0] for state in grown]
        return self.stack([
            state if capacity == max(capacities) else self.engine.grown(state, max(capacities))
            for state, capacity in zip(grown, capacities, strict=True)
        ])

    @staticmethod
    def stack(states: list[RunState]) -> RunState:
        iterations = {int(state.iteration) for state in states}
        if len(iterations) != 1:
            raise ValueError(f"replications must be at the same iteration, got {sorted(iterations)}")
        archive, encoder, key = jax.tree.map(lambda *leaves: jnp.stack(leaves), *map(_per_seed, states))
        return states[0].replace(archive=archive, encoder=encoder, key=key)

    @staticmethod
    def unstack(states: RunState) -> list[RunState]:
        count = jax.tree.leaves(states.key)[0].shape[0]
        return [
            states.replace(**dict(zip(("archive", "encoder", "key"),
                                      jax.tree.map(lambda leaf, i=index: leaf[i], _per_seed(states)), strict=True)))
            for index in range(count)
        ]

"""Several seeds of one configuration in one program (docs/scale.md)."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp

from aurora_core.algorithm.engine import Engine, RunState
from aurora_core.errors import ConfigError


def _per_seed(state: RunState) -> tuple[Any, Any, jax.Array]:
    """The parts of a state that differ between seeds; the iteration and evaluation
    counts are shared, since only the seed differs between replications."""
    return state.archive, state.encoder, state.key


@dataclass(frozen=True)
class Replications:
    """``engine`` run for several seeds at once: selection, variation and adding are
    vmapped over the seeds; evaluation is the engine's own program, per seed, so each
    seed's members replay exactly. Encoder updates and growth stay per seed, on the
    host. Each seed's results are those of its own run, up to float rounding. The
    stacked state has a leading seed axis on its archive, encoder and key, and one
    shared iteration and evaluation count."""

    engine: Engine

    def init(self, seeds: list[int]) -> tuple[RunState, list[dict[str, Any]]]:
        """Each seed's initial population, stacked; a ConfigError names a seed that is
        not an integer >= 0, and an empty or repeated list, before anything compiles."""
        seeds = list(seeds)
        bad = [seed for seed in seeds if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0]
        if bad or not seeds or len(set(seeds)) != len(seeds):
            raise ConfigError(f"Replications.init: seeds must be distinct integers >= 0, got {seeds!r}")
        states, metrics = zip(*(self.engine.init(seed) for seed in seeds), strict=True)
        return self.stack(list(states)), list(metrics)

    def run_chunk(self, states: RunState, length: int) -> tuple[RunState, dict[str, jax.Array]]:
        """``length`` iterations of every seed; the metrics stacked [seeds, length] per name.

        Selection, variation and adding run vmapped over the seeds; each seed's
        offspring are evaluated by the engine's one evaluation program
        (``Engine.evaluate``), so that every member replays exactly, as in a run
        of its own."""
        steps = []
        for _ in range(length):
            states, offspring = self._ask(states)
            evaluated = [
                self.engine.evaluate(genotypes, encoder)
                for genotypes, encoder in zip(offspring, self._encoders(states), strict=True)
            ]
            evaluation, fitness = jax.tree.map(lambda *leaves: jnp.stack(leaves), *evaluated)
            states, metrics = self._tell(states, offspring, evaluation, fitness)
            steps.append(metrics)
        return states, {name: jnp.stack([m[name] for m in steps], axis=1) for name in steps[0]}

    def _encoders(self, states: RunState) -> list[Any]:
        count = jax.tree.leaves(states.key)[0].shape[0]
        return [jax.tree.map(lambda leaf, i=index: leaf[i], states.encoder) for index in range(count)]

    @functools.partial(jax.jit, static_argnums=0)
    def _ask(self, states: RunState) -> tuple[RunState, jax.Array]:
        def ask(archive, encoder, key):
            state, offspring = self.engine.ask(self._seed_state(states, archive, encoder, key))
            return state.key, offspring

        key, offspring = jax.vmap(ask)(*_per_seed(states))
        return states.replace(key=key), offspring

    @functools.partial(jax.jit, static_argnums=0)
    def _tell(self, states: RunState, offspring, evaluation, fitness) -> tuple[RunState, dict[str, jax.Array]]:
        def tell(archive, encoder, key, offspring, evaluation, fitness):
            state, metrics = self.engine.tell(
                self._seed_state(states, archive, encoder, key), offspring, evaluation, fitness
            )
            return state.archive, metrics

        archive, metrics = jax.vmap(tell)(*_per_seed(states), offspring, evaluation, fitness)
        return states.replace(
            archive=archive, iteration=states.iteration + 1, evaluations=states.evaluations + self.engine.batch_size
        ), metrics

    @staticmethod
    def _seed_state(states: RunState, archive, encoder, key) -> RunState:
        return RunState(
            archive=archive, encoder=encoder, key=key, iteration=states.iteration, evaluations=states.evaluations
        )

    def update_encoder(self, states: RunState, first: bool) -> tuple[RunState, list[dict[str, Any]]]:
        updated = [self.engine.update_encoder(state, first) for state in self.unstack(states)]
        return self.stack([state for state, _ in updated]), [metrics for _, metrics in updated]

    def ensure_room(self, states: RunState, iterations: int) -> RunState:
        """Room for ``iterations`` more in every seed's container, all of one capacity."""
        grown = [self.engine.ensure_room(state, iterations) for state in self.unstack(states)]
        capacities = [self.engine.population(state).occupied.shape[0] for state in grown]
        return self.stack(
            [
                state if capacity == max(capacities) else self.engine.grown(state, max(capacities))
                for state, capacity in zip(grown, capacities, strict=True)
            ]
        )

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
            states.replace(
                **dict(
                    zip(
                        ("archive", "encoder", "key"),
                        jax.tree.map(lambda leaf, i=index: leaf[i], _per_seed(states)),
                        strict=True,
                    )
                )
            )
            for index in range(count)
        ]

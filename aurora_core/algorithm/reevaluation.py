"""Re-evaluating a container's members: exactly, and under perturbation.

Exactly, every member runs again through the run's own evaluation program
(``Engine.evaluate`` without noise) and must give back its fitness, task descriptors and
features bit for bit. Under perturbation, each member runs K times with noise, and
the container is read as Flageat & Cully's *Uncertain Quality-Diversity* (IEEE TEVC
2023) reads an uncertain repertoire: its *corrected* form places each member at its
median task descriptor with its median fitness; a member's *stay* is the fraction of
its samples that land in its archived cell. docs/reevaluation.md has the formulas.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import jax
import jax.numpy as jnp
import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.algorithm.engine import ACTION_NOISE, GENOTYPE_NOISE, Engine, Sampling
from aurora_core.errors import ConfigError, require_positive_integer, setting
from aurora_core.grids import Grid
from aurora_core.protocols import Perturbable


@dataclass(frozen=True)
class Perturbation:
    """Noise on a re-evaluation: each named perturbation's standard deviation, and
    how many samples each member runs. No scales and one sample: an exact replay."""

    scales: Mapping[str, float] = field(default_factory=dict)
    samples: int = 1

    @property
    def exact(self) -> bool:
        return not any(self.scales.values())

    @property
    def label(self) -> str:
        """A file name's stem: ``exact``, or each scale and the sample count."""
        if self.exact:
            return "exact"
        return "-".join(f"{name}={scale:g}" for name, scale in sorted(self.scales.items())) + f"-k{self.samples}"

    def static(self) -> tuple[tuple[str, float], ...]:
        return tuple(sorted((name, float(scale)) for name, scale in self.scales.items()))


def perturbation_names(simulator) -> tuple[str, ...]:
    """Every perturbation a run with ``simulator`` can have."""
    own = tuple(simulator.initial_state_noise) if isinstance(simulator, Perturbable) else ()
    return (GENOTYPE_NOISE, ACTION_NOISE, *own)


def checked_perturbation(scales: Mapping[str, float], samples: int, simulator) -> Perturbation:
    """A Perturbation, or a ConfigError naming the bad name or value and the valid ones."""
    valid = perturbation_names(simulator)
    for name, scale in scales.items():
        if name not in valid:
            raise ConfigError(f"unknown perturbation {name!r}; this run's simulator can perturb: {', '.join(valid)}")
        if not (isinstance(scale, int | float) and np.isfinite(scale) and scale >= 0):
            raise ConfigError(f"perturbation {name}={scale!r} must be a finite number >= 0")
    require_positive_integer(setting("samples"), samples)
    return Perturbation(dict(scales), samples)


def search_sampling(scales: Mapping[str, float], samples: int, simulator) -> Sampling | None:
    """A run's search under noise (``Engine.sampling``), or None for one noiseless
    evaluation per policy; ConfigError for a perturbation ``simulator`` cannot make."""
    if samples == 1 and not any(scales.values()):
        return None
    perturbation = checked_perturbation(scales, samples, simulator)
    if perturbation.exact:
        raise ConfigError(f"samples = {samples} needs noise (NAME=SCALE): noiseless samples are all the same")
    return Sampling(perturbation.samples, perturbation.static())


@dataclass(frozen=True)
class Sampled:
    """What K re-evaluations of N members gave, per task: fitness [K, N] and task
    descriptors [K, N, k]; and features [K, N, d]."""

    fitness: dict[str, np.ndarray]
    task_descriptor: dict[str, np.ndarray]
    features: np.ndarray


def reevaluated(
    engine: Engine, genotypes: np.ndarray, encoder_state, perturbation: Perturbation, batch_size: int, seed: int = 0
) -> Sampled:
    """Every genotype [N, G] run ``perturbation.samples`` times, ``batch_size`` at a
    time (the last batch padded with copies of its first row, so that one compiled
    program serves every batch of a re-evaluation; the engine pads further to
    EVALUATED_ROWS, and the exact replay of any batch up to 64 is the run's own program)."""
    genotypes = np.asarray(genotypes, np.float32)
    count = len(genotypes)
    samples: list[tuple[dict, dict, np.ndarray]] = []
    for sample in range(perturbation.samples):
        fitness: dict[str, list] = {}
        descriptors: dict[str, list] = {}
        features: list[np.ndarray] = []
        for start in range(0, count, batch_size):
            rows = genotypes[start : start + batch_size]
            padded = np.concatenate([rows, np.repeat(rows[:1], batch_size - len(rows), axis=0)])
            if perturbation.exact:
                evaluation, _ = engine.evaluate(jnp.asarray(padded), encoder_state)
            else:
                key = jax.random.fold_in(jax.random.fold_in(jax.random.PRNGKey(seed), sample), start)
                evaluation, _ = engine.evaluate(jnp.asarray(padded), encoder_state, perturbation.static(), key)
            for name in evaluation.task_fitness:
                fitness.setdefault(name, []).append(np.asarray(evaluation.task_fitness[name])[: len(rows)])
                descriptors.setdefault(name, []).append(np.asarray(evaluation.task_descriptor[name])[: len(rows)])
            features.append(np.asarray(evaluation.cached_features)[: len(rows)])
        samples.append(
            (
                {k: np.concatenate(v) for k, v in fitness.items()},
                {k: np.concatenate(v) for k, v in descriptors.items()},
                np.concatenate(features),
            )
        )
    names = samples[0][0]
    return Sampled(
        {n: np.stack([s[0][n] for s in samples]) for n in names},
        {n: np.stack([s[1][n] for s in samples]) for n in names},
        np.stack([s[2] for s in samples]),
    )


def exact_agreement(recorded: np.ndarray, replayed: np.ndarray) -> dict[str, float | int]:
    """How many of N members' values (rows) replay bit for bit, and the largest
    absolute difference of the rest (0.0 when all agree; NaNs equal NaNs)."""
    recorded, replayed = np.asarray(recorded), np.asarray(replayed)
    rows = recorded.reshape(len(recorded), -1), replayed.reshape(len(replayed), -1)
    same = np.all((rows[0] == rows[1]) | (np.isnan(rows[0]) & np.isnan(rows[1])), axis=1)
    difference = np.abs(rows[0].astype(float) - rows[1].astype(float))
    finite = difference[np.isfinite(difference)]
    return {
        "members": int(len(same)),
        "identical": int(same.sum()),
        "largest_difference": float(finite.max()) if finite.size else 0.0,
    }


def grid_summary(
    grid: Grid,
    descriptors: np.ndarray,
    fitness: np.ndarray,
    sampled_descriptors: np.ndarray,
    sampled_fitness: np.ndarray,
    thresholds: np.ndarray,
) -> tuple[dict, dict[str, np.ndarray]]:
    """One task grid's reading of K samples of N members: per member, its stay (the
    fraction of samples in its archived cell) and its fitness median and quartiles;
    for the container, its raw and corrected coverage at each minimum performance
    (``thresholds``), and the coverage of the members that stay in at least half of
    their samples (the reproducible cells)."""
    bounds = (grid.low, grid.high, grid.shape)
    own_cell = np.asarray(np.ravel_multi_index(tuple(metrics.grid_cells(descriptors, *bounds).T), grid.shape))
    k, n = sampled_fitness.shape
    sample_cells = metrics.grid_cells(sampled_descriptors.reshape(k * n, -1), *bounds)
    sample_cell = np.asarray(np.ravel_multi_index(tuple(sample_cells.T), grid.shape)).reshape(k, n)
    finite = np.isfinite(sampled_fitness) & np.isfinite(sampled_descriptors).all(axis=-1)
    stay = ((sample_cell == own_cell[None]) & finite).mean(axis=0)
    quartiles = np.percentile(sampled_fitness, [25, 50, 75], axis=0)
    median_descriptor = np.median(sampled_descriptors, axis=0)
    reproducible = stay >= 0.5
    summary = {
        "members": int(n),
        "samples": int(k),
        "mean_stay": float(stay.mean()) if n else 0.0,
        "thresholds": [float(t) for t in thresholds],
        "coverage": metrics.coverage_curve(descriptors, fitness, *bounds, thresholds),
        "corrected_coverage": metrics.coverage_curve(median_descriptor, quartiles[1], *bounds, thresholds),
        "reproducible_coverage": metrics.coverage_curve(
            descriptors[reproducible], fitness[reproducible], *bounds, thresholds
        ),
        # At every fitness (the curves' first point is just below the raw container's
        # lowest, which a member's median can fall under).
        "total": metrics.coverage(descriptors, fitness, *bounds),
        "corrected_total": metrics.coverage(median_descriptor, quartiles[1], *bounds),
        "reproducible_total": metrics.coverage(descriptors[reproducible], fitness[reproducible], *bounds),
    }
    members = {
        "stay": stay,
        "fitness_q1": quartiles[0],
        "fitness_median": quartiles[1],
        "fitness_q3": quartiles[2],
        "descriptor_median": median_descriptor,
    }
    return summary, members

"""``aurora reevaluate``: a run directory's members run again, with the run's own
components, exactly or under perturbation (aurora_core.algorithm.reevaluation), and
what they gave written beside the run, in ``reevaluations/``."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.algorithm.engine import Engine, RunState
from aurora_core.algorithm.reevaluation import (
    Perturbation,
    checked_perturbation,
    exact_agreement,
    grid_summary,
    reevaluated,
)
from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.assembly.building import Assembly, assemble
from aurora_core.assembly.config import config_from_dict
from aurora_core.errors import ConfigError, require_positive_integer, setting
from aurora_core.grids import Grid
from aurora_core.host.registry import Registry
from aurora_core.protocols import Summarised
from aurora_core.runs import checkpoint, rundir
from aurora_core.runs.runner import engine_for

FOLDER = "reevaluations"


@dataclass(frozen=True)
class RunSetup:
    """What re-evaluating a run needs: its components assembled from its checkpoint's
    configuration, an engine at the run's batch size, and its final state."""

    assembly: Assembly
    engine: Engine
    state: RunState
    archive: Mapping[str, np.ndarray]


def run_setup(run_dir: Path, registry: Registry) -> RunSetup:
    """The run's components, engine and final state, from its checkpoint (which holds
    the configuration it ran with and the encoder it ended with)."""
    run_dir = Path(run_dir)
    if not (run_dir / rundir.ARCHIVE).exists():
        raise ConfigError(f"{str(run_dir)!r} is not a run directory: it has no {rundir.ARCHIVE}")
    saved = checkpoint.load(run_dir)
    config = config_from_dict(saved.config, f"checkpoint {str(saved.path)!r}")
    assembly = assemble(config, registry)
    engine = engine_for(config, assembly)
    state = saved.restore(engine.state_template())
    return RunSetup(assembly, engine, state, rundir.read_archive(run_dir))


def reevaluation(
    engine: Engine,
    state: RunState,
    archive: Mapping[str, np.ndarray],
    scales: dict[str, float] | None = None,
    samples: int = 1,
    batch_size: int | None = None,
    limit: int | None = None,
    seed: int = 0,
) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """Re-evaluate the first ``limit`` members of ``archive`` (all by default; the
    archive.npz arrays of ``state``'s container), ``batch_size`` at a time (the run's
    own by default): the summary, and under perturbation each member's stay and
    fitness quartiles per task."""
    perturbation = checked_perturbation(scales or {}, samples, engine.components.simulator)
    if perturbation.exact and samples != 1:
        raise ConfigError(
            f"{setting('samples')} needs a perturbation ({setting('noise')} NAME=SCALE): an exact replay repeats itself"
        )
    if perturbation.exact and engine.sampling is not None:
        searched = ", ".join(f"{name}={scale:g}" for name, scale in engine.sampling.scales)
        raise ConfigError(
            f"this run searched under noise ({engine.sampling.samples} samples, {searched}): its members hold "
            "medians of noisy samples, which no exact replay gives back; re-evaluate it with "
            + f"{setting('noise')} and {setting('samples')}"
        )
    batch = engine.batch_size if batch_size is None else batch_size
    require_positive_integer(setting("batch_size"), batch)
    count = len(archive["genotype"])
    if limit is not None:
        require_positive_integer(setting("limit"), limit)
        count = min(count, limit)
    if count == 0:
        raise ConfigError("the container holds no members to re-evaluate")
    sampled = reevaluated(engine, archive["genotype"][:count], state.encoder, perturbation, batch, seed)
    summary: dict[str, Any] = {
        "perturbation": dict(perturbation.scales),
        "samples": perturbation.samples,
        "batch_size": batch,
        "members": count,
        "seed": seed,
        "tasks": {},
    }
    per_member: dict[str, np.ndarray] = {}
    for task in engine.components.tasks:
        fitness = archive[task_fitness_key(task.name)][:count]
        descriptors = archive[task_bd_key(task.name)][:count]
        if perturbation.exact:
            summary["tasks"][task.name] = {
                "fitness": exact_agreement(fitness, sampled.fitness[task.name][0]),
                "task_descriptor": exact_agreement(descriptors, sampled.task_descriptor[task.name][0]),
            }
            continue
        thresholds = metrics.minimum_performances(fitness)
        summary["tasks"][task.name], members = grid_summary(
            Grid.of(task),
            descriptors,
            fitness,
            sampled.task_descriptor[task.name],
            sampled.fitness[task.name],
            thresholds,
        )
        if isinstance(task, Summarised):  # its declared summaries, raw and corrected
            summary["tasks"][task.name]["summaries"] = dict(task.summaries(descriptors, fitness))
            summary["tasks"][task.name]["corrected_summaries"] = dict(
                task.summaries(members["descriptor_median"], members["fitness_median"])
            )
        per_member.update({f"{name}/{task.name}": values for name, values in members.items()})
    if perturbation.exact:
        population = engine.population(state)
        features = np.asarray(population.evaluation.cached_features)[np.asarray(population.occupied)]
        summary["features"] = exact_agreement(features[:count], sampled.features[0])
        summary["exact"] = (
            all(part["identical"] == part["members"] for task in summary["tasks"].values() for part in task.values())
            and summary["features"]["identical"] == count
        )
    return summary, per_member


def file_stem(summary: dict[str, Any]) -> str:
    """The name a re-evaluation's files share in ``reevaluations/``."""
    perturbation = Perturbation(summary["perturbation"], summary["samples"])
    return f"{perturbation.label}-b{summary['batch_size']}"


def reevaluate_run(
    run_dir: Path,
    registry: Registry,
    scales: dict[str, float] | None = None,
    samples: int = 1,
    batch_size: int | None = None,
    limit: int | None = None,
    seed: int = 0,
) -> dict[str, Any]:
    """``reevaluation`` of a run directory's members with the run's own components;
    writes ``reevaluations/<label>-b<batch>.json`` (the summary, returned) and, under
    perturbation, ``.npz`` (per member)."""
    setup = run_setup(run_dir, registry)
    summary, per_member = reevaluation(
        setup.engine, setup.state, setup.archive, scales, samples, batch_size, limit, seed
    )
    summary = {"run": str(run_dir), **summary}
    out = Path(run_dir) / FOLDER
    out.mkdir(exist_ok=True)
    stem = file_stem(summary)
    rundir.replace_atomically(out / f"{stem}.json", lambda handle: handle.write(json.dumps(summary, indent=2).encode()))
    if per_member:

        def write(handle):
            np.savez_compressed(handle, allow_pickle=False, **per_member)

        rundir.replace_atomically(out / f"{stem}.npz", write)
    return summary


def read_summaries(run_dir: Path) -> list[dict[str, Any]]:
    """Every re-evaluation summary written beside a run, oldest name first."""
    folder = Path(run_dir) / FOLDER
    return [json.loads(path.read_text()) for path in sorted(folder.glob("*.json"))] if folder.is_dir() else []

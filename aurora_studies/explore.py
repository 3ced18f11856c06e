"""``aurora explore``: one offline page from which a reader goes from a cell of a
container to the behaviour behind it (docs/explore.md).

The page holds every container of a run or a sweep in every task's grid (the
projection of figure 1), coloured by fitness or, where the run was re-evaluated under
noise, by how often each cell's member stays in it; and the episodes of the policies it keeps, simulated again
when the page is built and drawn by the page's own small renderer from the
simulator's posed shapes (``Drawable``). For a simulator that cannot pose its body
the page keeps each policy's path over the ground instead (``position_extra``).

Replays can part from the run's own simulation (docs/explore.md). Where the run's
archive holds its members' observations (AURORA) and the run's simulator names the
observation's position columns (``position_observation_columns``), the page also
keeps each episode's path as the run recorded it, and how far from its end the
replay ended.

Size: each kept episode is float16 frames, compressed once and base64-encoded, about
18 KB for a 3 s episode of 25 shapes at 25 frames per second. A container of more than
``limit`` policies keeps the best policy of each filled cell of every task's grid
(its union), the fittest first, up to ``limit``; the page says so above the grids.
"""

from __future__ import annotations

import base64
import json
import zlib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.errors import ConfigError, setting
from aurora_core.grids import Grid, nested_grid_position
from aurora_core.host.registry import Registry
from aurora_core.protocols import CONTENT_SECURITY_POLICY, Drawable, PositionObserved
from aurora_core.runs import rundir
from aurora_studies import figures, model, show

DEFAULT_LIMIT = 1500  # episodes kept per container: a quick run (about 1,000 policies) keeps all
FRAME_INTERVAL = 0.04  # s between kept frames, at least: 25 frames per second
PATH_POINTS = 200  # the most points a path keeps
REPLAY_TOLERANCE = 0.01  # a replay whose run-task fitness is this close to the archive's reproduces it


@dataclass(frozen=True)
class Kept:
    """The policies of one container whose episodes the page holds, and why those."""

    indices: np.ndarray  # into the container's archive
    rule: str  # said on the page


def kept_policies(run: model.RunResult, grids: dict[str, Grid], limit: int) -> Kept:
    """Every policy of a container of at most ``limit``; otherwise the best of each
    filled cell of every task's grid, the fittest (in the run's task) first, up to ``limit``."""
    fitness = np.asarray(run.arrays[task_fitness_key(run.task)], float)
    size = len(fitness)
    if size <= limit:
        return Kept(np.arange(size), f"all {size:,} policies")
    best: set[int] = set()
    for task, grid in grids.items():
        cells = grid_positions(run, task, grid)
        task_fitness = np.where(cells >= 0, np.asarray(run.arrays[task_fitness_key(task)], float), -np.inf)
        order = np.lexsort((-task_fitness, cells))  # by cell, the fittest first
        firsts = order[np.r_[True, cells[order][1:] != cells[order][:-1]]]
        best.update(int(i) for i in firsts if cells[i] >= 0)
    union = np.array(sorted(best, key=lambda i: (-fitness[i], i)), int)
    chosen = np.sort(union[:limit])
    rule = f"{len(chosen):,} of {size:,} policies: the best of each filled cell of every task's grid" + (
        f", the fittest {limit:,} of those {len(union):,}" if len(union) > limit else ""
    )
    return Kept(chosen, rule)


def grid_positions(run: model.RunResult, task: str, grid: Grid) -> np.ndarray:
    """Each policy's cell of ``task``'s grid as one index of the grid drawn flat
    (row * width + column, nested_grid_position); -1 where its descriptor or
    fitness is not finite, so that it covers nothing, as in metrics.coverage."""
    bd = np.asarray(run.arrays[task_bd_key(task)], float)
    fitness = np.asarray(run.arrays[task_fitness_key(task)], float)
    finite = np.isfinite(fitness) & np.isfinite(bd).reshape(len(bd), -1).all(axis=1)
    if not len(bd):
        return np.zeros(0, int)
    column, row, width, _ = nested_grid_position(np.where(finite[:, None], bd, 0.0), grid.low, grid.high, grid.shape)
    return np.where(finite, row * width + column, -1)


def member_spread(run: model.RunResult, tasks: list[str]) -> dict[str, Any]:
    """Each of the run's noisy re-evaluations (``aurora reevaluate --noise``), by label:
    its sample count and, per task, each member's stay and fitness quartiles (None for
    the members past a ``--limit``), so the page can colour cells by reproducibility
    and show a member's spread."""
    from aurora_core.runs.reevaluation import FOLDER, file_stem, read_summaries

    size, spread = len(run.arrays["fitness"]), {}
    for summary in read_summaries(run.run_dir):
        label = file_stem(summary)
        path = Path(run.run_dir) / FOLDER / f"{label}.npz"
        if not summary.get("perturbation") or not path.exists():
            continue
        with np.load(path) as members:
            arrays = {key: members[key] for key in members.files}
        count = summary["members"]
        spread[label] = {
            "samples": summary["samples"],
            "members": count,
            **{
                name: {task: _padded(arrays[f"{name}/{task}"], size) for task in tasks if f"stay/{task}" in arrays}
                for name in ("stay", "fitness_q1", "fitness_median", "fitness_q3")
            },
        }
    return spread


def _padded(values: np.ndarray, size: int) -> list:
    """``values`` of the first members, to 3 digits, with None for the rest of ``size``."""
    full = np.full(size, np.nan)
    full[: len(values)] = values
    return _rounded(full, 3)


def _encoded(values: np.ndarray) -> str:
    """float16, compressed (zlib, which the browser's DecompressionStream('deflate') reads), base64."""
    return base64.b64encode(zlib.compress(np.asarray(values, np.float16).tobytes(), 9)).decode("ascii")


def _rounded(values: np.ndarray, digits: int = 4) -> list:
    """Numbers for JSON, to ``digits`` significant digits; None for what is not finite."""
    values = np.asarray(values, float)
    return [None if not np.isfinite(v) else float(f"{v:.{digits}g}") for v in values.ravel()]


def _single(values: np.ndarray) -> list:
    """float32 numbers for JSON, each the shortest decimal that reads back as the same
    float32 (the archive's precision), so the page compares what the archive holds."""
    return [
        None if not np.isfinite(v) else float(np.format_float_positional(v, unique=True, trim="-"))
        for v in np.asarray(values, np.float32).ravel()
    ]


class Episodes:
    """Simulates the kept policies' episodes again with one simulator (show.replay_batches),
    encodes them for the page, and scores each replay with every task."""

    def __init__(self, components: show.EpisodeComponents, tasks: dict[str, Any]):
        self.components, self.tasks = components, tasks
        self.kind = "shapes" if isinstance(components.simulator, Drawable) else "path"

    def render(self, genotypes: np.ndarray) -> tuple[list[str], dict[str, list], dict[str, Any], np.ndarray]:
        """Each episode encoded for the page, each task's fitness of each replay (None
        where the simulator gave no rollout), what the page needs to decode them, and
        where each replay ended [G, 2]."""
        payloads: list[str] = []
        replayed: dict[str, list] = {task: [] for task in self.tasks}
        layout: dict[str, Any] = {"kind": self.kind}
        ends: list[np.ndarray] = []
        for episodes in show.replay_batches(self.components, genotypes):
            count = len(episodes.paths)
            ends.append(np.asarray(episodes.paths, float)[:, -1, :2])
            if episodes.shapes is not None:
                step = max(1, int(FRAME_INTERVAL / episodes.shapes.frame_dt + 1e-6))
                kept = episodes.shapes.every(step)
                values = np.concatenate([kept.path, kept.frame_values()], axis=-1)
                layout.update(
                    frame_dt=kept.frame_dt,
                    frames=kept.frames,
                    capsules=len(kept.capsule_radius),
                    spheres=len(kept.sphere_radius),
                    boxes=int(kept.boxes.shape[2]),
                    cylinders=len(kept.cylinder_radius),
                    ellipsoids=int(kept.ellipsoids.shape[2]),
                    meshes=int(kept.mesh_boxes.sum()),
                    capsule_radius=_rounded(kept.capsule_radius),
                    sphere_radius=_rounded(kept.sphere_radius),
                    cylinder_radius=_rounded(kept.cylinder_radius),
                )
            else:
                step = max(1, -(-episodes.paths.shape[1] // PATH_POINTS))
                values = episodes.paths[:, ::step]
                layout.update(frames=values.shape[1])
            payloads += [_encoded(values[i]) for i in range(count)]
            for task, built in self.tasks.items():
                scored = episodes.rollout is not None
                fitness = np.asarray(show.scored(built, episodes.rollout), float)[:count] if scored else None
                replayed[task] += _single(fitness) if fitness is not None else [None] * count
        return payloads, replayed, layout, np.concatenate(ends) if ends else np.zeros((0, 2))


def recorded_paths(run: model.RunResult, run_simulator: Any, indices: np.ndarray) -> np.ndarray | None:
    """The policies' paths over the ground [K, T, 2] as the run's own simulation recorded
    them: the archive's observations, at the columns the run's simulator names in
    ``position_observation_columns``. None where it names none or the archive holds no
    observations (HC and MeS runs keep none)."""
    columns = run_simulator.position_observation_columns if isinstance(run_simulator, PositionObserved) else None
    observation = run.arrays.get("observation")
    if columns is None or observation is None or observation.ndim != 3 or observation.shape[1] == 0:
        return None
    return np.asarray(observation, float)[indices][:, :, list(columns)]


def _run_simulator(config: rundir.StoredConfig, registry: Registry) -> Any:
    """The simulator a run was evolved with, which recorded its observations; None where
    it is not installed (its episodes are then replayed by ``--sim`` alone)."""
    try:
        return show.episode_components(config, registry, None).simulator
    except ConfigError:
        return None


def replay_agreement(containers: list[dict[str, Any]], tolerance: float = REPLAY_TOLERANCE) -> tuple[int, int, int]:
    """How many kept episodes replayed their run task's fitness bit for bit (as float32),
    how many to within ``tolerance``, and how many were scored."""
    identical = agreeing = scored = 0
    for container in containers:
        task, kept = container["task"], [i for i, e in enumerate(container["episode"]) if e >= 0]
        for member in kept:
            again = container["replayed"][task][container["episode"][member]]
            stored = container["fitness"][task][member]
            if again is None or stored is None:
                continue
            scored += 1
            agreeing += abs(again - stored) <= tolerance
            identical += bool(np.float32(again) == np.float32(stored))
    return identical, agreeing, scored


@dataclass(frozen=True)
class Replays:
    """A container's kept episodes as the page holds them: their encoded frames, each
    task's fitness of each replay, and the paths the run recorded (None without) with
    where each replay ended."""

    payloads: list[str]
    fitness: dict[str, list]
    recorded: np.ndarray | None
    ends: np.ndarray


def container_entry(
    run: model.RunResult, grids: dict[str, Grid], kept: Kept, sim_name: str, sim: str | None, replays: Replays
) -> dict[str, Any]:
    """One container's part of the page data: what it is, each member's cell, fitness
    and descriptor in every grid, its kept episodes, the paths the run recorded, and
    each member's spread under noisy re-evaluations."""
    episode = np.full(len(run.arrays["genotype"]), -1)
    episode[kept.indices] = np.arange(len(kept.indices))
    recorded = replays.recorded
    return {
        "label": figures.label(run.container),
        "container": run.container,
        "seed": run.seed,
        "task": run.task,
        "run_dir": str(run.run_dir),
        "size": int(len(episode)),
        "kept": kept.rule,
        "sim": sim_name,
        "command": f"aurora show {run.run_dir} --index INDEX --out episode.html" + (f" --sim {sim}" if sim else ""),
        "cells": {task: grid_positions(run, task, grid).tolist() for task, grid in grids.items()},
        "fitness": {task: _single(run.arrays[task_fitness_key(task)]) for task in grids},
        "descriptor": [_rounded(row) for row in np.asarray(run.arrays["descriptor"], float)],
        "episode": episode.tolist(),
        "episodes": replays.payloads,
        "replayed": replays.fitness,
        "recorded": [] if recorded is None else [_encoded(path) for path in recorded],
        "recorded_points": 0 if recorded is None else int(recorded.shape[1]),
        "apart": [] if recorded is None else _rounded(np.linalg.norm(replays.ends - recorded[:, -1], axis=1)),
        "spread": member_spread(run, list(grids)),
    }


def page_data(
    runs: list[model.RunResult], grids: dict[str, Grid], registry: Registry, sim: str | None, limit: int, source: Path
) -> dict[str, Any]:
    """Everything the page shows, as JSON-ready data."""
    tasks = {}
    for task, grid in grids.items():
        _, _, width, height = nested_grid_position(np.zeros((1, len(grid.shape))), grid.low, grid.high, grid.shape)
        x_label, y_label = figures.axis_labels(grid)
        tasks[task] = {
            "width": width,
            "height": height,
            "x_label": x_label.replace("\n", " "),
            "y_label": y_label.replace("\n", " "),
            "low": list(grid.low),
            "high": list(grid.high),
            "nested": len(grid.shape) > 2,
        }
    built_tasks = model.built_tasks(runs, registry)
    # One renderer per simulator and controller (equal components, equal settings): runs
    # of one sweep share it, runs with other options (amplitudes, say) get their own.
    renderers: dict[tuple[Any, Any], Episodes] = {}
    containers: list[dict[str, Any]] = []
    layout = None
    for run in runs:
        config = rundir.read_stored_config(run.run_dir)
        components = show.episode_components(config, registry, sim)
        key = (components.simulator, components.controller)
        if key not in renderers:
            renderers[key] = Episodes(components, built_tasks)
        renderer = renderers[key]
        kept = kept_policies(run, grids, limit)
        genotypes = np.asarray(run.arrays["genotype"], np.float32)[kept.indices]
        payloads, replayed, run_layout, ends = (
            renderer.render(genotypes) if len(genotypes) else ([], {task: [] for task in grids}, None, np.zeros((0, 2)))
        )
        recorded = recorded_paths(
            run, components.simulator if sim is None else _run_simulator(config, registry), kept.indices
        )
        if run_layout is not None:
            if layout is not None and run_layout["kind"] != layout["kind"]:
                raise ConfigError(
                    "the runs' simulators draw episodes in different ways (shapes and paths); "
                    f"give {setting('sim')} to render them all with one simulator"
                )
            layout = run_layout
        containers.append(
            container_entry(run, grids, kept, components.sim_name, sim, Replays(payloads, replayed, recorded, ends))
        )
    identical, agreeing, scored = replay_agreement(containers)
    return {
        "source": str(source),
        "tasks": tasks,
        "containers": containers,
        "layout": layout or {"kind": "none"},
        "limit": limit,
        "sim": sim,
        "replay": {
            "identical": identical,
            "agreeing": agreeing,
            "scored": scored,
            "tolerance": REPLAY_TOLERANCE,
            "own_simulator": sim is None,
        },
    }


def _bundled(name: str) -> str:
    return (resources.files("aurora_studies") / "explorer" / name).read_text()


def explorer_page(data: dict[str, Any], title: str) -> str:
    """The self-contained page: its style, its script and its data, inline."""
    import html

    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return (
        _bundled("page.html")
        .replace("{{CSP}}", CONTENT_SECURITY_POLICY)
        .replace("{{TITLE}}", html.escape(title))
        .replace("{{SCRIPT}}", _bundled("explorer.js"))
        .replace("{{DATA}}", payload)
    )


def write_explorer(
    source: Path, out: Path, registry: Registry, sim: str | None = None, limit: int = DEFAULT_LIMIT
) -> dict[str, Any]:
    """Build the page of the finished runs at ``source`` and write it to ``out``; what
    it holds (the page data) is returned."""
    if limit < 1:
        raise ConfigError(f"{setting('limit')} must be at least 1, not {limit}")
    runs, _ = model.survey(source, registry)
    grids = model.task_grids(runs)
    data = page_data(runs, grids, registry, sim, limit, source)
    page = explorer_page(data, f"aurora explore {source}")
    rundir.replace_atomically(out, lambda handle: handle.write(page.encode()))
    return data

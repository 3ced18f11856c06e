"""Pick one policy from a run directory (or a genotype file) and render its episode."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any, NamedTuple

import jax
import numpy as np

from aurora_core.archive import Archive, task_fitness_key
from aurora_core.assembly.building import build, controller_context
from aurora_core.assembly.config import resolve_config
from aurora_core.errors import ConfigError, setting
from aurora_core.grids import Grid
from aurora_core.host.registry import Registry
from aurora_core.protocols import Drawable, Positioned, Renderable, Simulator
from aurora_core.records import EpisodeShapes
from aurora_core.runs import rundir


def choose_genotypes(
    source: Path, indices: list[int], best: bool, task: str | None
) -> tuple[np.ndarray, list[int], rundir.StoredConfig]:
    """The genotypes to show [k, G], their indices in the archive, and the stored
    configuration they ran under (an empty one for a file): those at ``indices``, then the
    fittest for ``task`` if ``best``; the first policy when neither is given."""
    if source.is_dir():
        if not (source / rundir.ARCHIVE).exists():
            raise ConfigError(f"{str(source)!r} is not a run directory: it has no {rundir.ARCHIVE}")
        archive, config = rundir.read_archive(source), rundir.read_stored_config(source)
        genotypes = archive["genotype"]
    elif source.suffix == ".npy" and source.exists():
        genotypes, config, archive = np.atleast_2d(np.load(source)), rundir.StoredConfig({}), None
    else:
        raise ConfigError(f"{str(source)!r} is neither a run directory nor a genotype .npy file")
    if len(genotypes) == 0:
        raise ConfigError(f"{str(source)!r} holds no policies")
    chosen = list(indices)
    for index in chosen:
        if not -len(genotypes) <= index < len(genotypes):
            raise ConfigError(
                f"{setting('index')} {index} is out of range: the archive holds {len(genotypes)} "
                f"policies (0-{len(genotypes) - 1})"
            )
    if best:
        if archive is None:
            raise ConfigError(f"{setting('best')} needs a run directory, whose archive has the task fitness")
        task = task or config.task
        key = task_fitness_key(str(task))
        if key not in archive:
            known = sorted(Archive(archive).tasks)
            raise ConfigError(f"unknown task {task!r} for {setting('best')}; tasks in this archive: {', '.join(known)}")
        chosen.append(int(np.argmax(archive[key])))
    chosen = [index % len(genotypes) for index in chosen or [0]]
    return genotypes[chosen], chosen, config


class EpisodeComponents(NamedTuple):
    simulator: Simulator
    controller: Any
    sim_name: str
    controller_name: str


def episode_components(stored: rundir.StoredConfig, registry: Registry, sim: str | None = None) -> EpisodeComponents:
    """The simulator (and its name) and controller a policy was evolved with, or
    simulator ``sim`` of the same model (with its default options) and the same controller."""
    components = {key: name for key in ("sim", "controller") if (name := stored.component(key)) is not None}
    kept = ("controller",) if sim is not None else ("sim", "controller")
    if sim is not None:
        components["sim"] = sim
    config = resolve_config(
        None,
        {"components": components, "options": {key: stored.options_of(key) for key in kept if stored.options_of(key)}},
    )
    simulator = build(registry.get("simulator", config.components.sim), config.component_options("sim"))
    controller = build(
        registry.get("controller", config.components.controller),
        config.component_options("controller"),
        controller_context(simulator),
    )
    return EpisodeComponents(simulator, controller, config.components.sim, config.components.controller)


def decoded(components: EpisodeComponents, genotypes: np.ndarray) -> Any:
    """Controller parameters of genotypes [B, G] (or [G]), after checking their size."""
    controller = components.controller
    genotypes = np.asarray(genotypes, np.float32)
    if genotypes.shape[-1:] != (controller.genotype_size,):
        raise ConfigError(
            f"the genotype has shape {genotypes.shape[-1:]}, but controller {components.controller_name!r} "
            f"takes ({controller.genotype_size},)"
        )
    import jax.numpy as jnp

    # Compiled, as the run decodes: an eager decode rounds its multiply-adds apart, and
    # about a third of the first-layer weights then differ from the run's by one step.
    return jax.jit(controller.decode)(jnp.asarray(genotypes))


def render_policy(genotype: np.ndarray, stored: rundir.StoredConfig, registry: Registry, sim: str | None = None) -> str:
    """HTML of the policy's episode, with the simulator and controller it was evolved
    with, or with simulator ``sim`` of the same model (with its default options)."""
    components = episode_components(stored, registry, sim)
    simulator, controller, sim_name, _ = components
    if not isinstance(simulator, Renderable):
        raise ConfigError(
            f"simulator {sim_name!r} cannot render episodes (it is not Renderable: no render_html); "
            f"draw the episode with {setting('png')} PATH, or give {setting('sim')} with a simulator of the same "
            "model that can"
        )
    return simulator.render_html(controller, decoded(components, genotype))


# Episodes are simulated again this many at a time, the last batch padded. A replay can
# depend on the batch it was compiled for (docs/explore.md), so one batch size means a
# policy replays the same way on an explorer page, in a filmstrip and in a path picture,
# and every one of them shares one compilation.
REPLAY_BATCH = 64


class Replay(NamedTuple):
    """Episodes simulated again: their shapes (a Drawable simulator's; else None), where
    the body went [B, T, 2], and their Rollout from the same simulation (or None)."""

    shapes: EpisodeShapes | None
    paths: np.ndarray
    rollout: Any


def _require_drawable(components: EpisodeComponents) -> None:
    if not isinstance(components.simulator, Drawable):
        raise ConfigError(
            f"simulator {components.sim_name!r} cannot draw its body (it is not Drawable: no episode_shapes); "
            f"give {setting('sim')} with a simulator of the same model that can"
        )


def _position_extra(components: EpisodeComponents) -> str:
    extra = components.simulator.position_extra if isinstance(components.simulator, Positioned) else None
    if extra is None or extra not in components.simulator.extras:
        raise ConfigError(
            f"simulator {components.sim_name!r} records no position to draw a path from (it is not Drawable "
            f"and names no position_extra); give {setting('sim')} with a simulator of the same model that is"
        )
    return extra


def replay_batches(components: EpisodeComponents, genotypes: np.ndarray) -> Iterator[Replay]:
    """The genotypes' episodes [B, G] again, REPLAY_BATCH at a time: drawn when the
    simulator is Drawable, or else their paths from the rollout extra it names in
    ``position_extra``."""
    simulator, controller = components.simulator, components.controller
    drawable = isinstance(simulator, Drawable)
    extra = None if drawable else _position_extra(components)
    for start in range(0, len(genotypes), REPLAY_BATCH):
        chunk = np.asarray(genotypes[start : start + REPLAY_BATCH])
        count = len(chunk)
        padded = decoded(components, np.concatenate([chunk, np.repeat(chunk[-1:], REPLAY_BATCH - count, axis=0)]))
        if drawable:
            shapes = simulator.episode_shapes(controller, padded).take(slice(0, count))
            yield Replay(shapes, shapes.path, shapes.rollout)
        else:
            rollout = jax.tree.map(lambda leaf, count=count: leaf[:count], simulator.rollout(controller, padded))
            yield Replay(None, np.asarray(rollout.extras[extra], float)[..., :2], rollout)


def episode_shapes(components: EpisodeComponents, genotype: np.ndarray) -> EpisodeShapes:
    """The posed shapes of one genotype's episode [G] (a batch of one), from a Drawable simulator."""
    _require_drawable(components)
    shapes = next(replay_batches(components, np.asarray(genotype)[None])).shapes
    assert shapes is not None
    return shapes


def episode_paths(components: EpisodeComponents, genotypes: np.ndarray) -> np.ndarray:
    """[B, T, 2] where each of the genotypes' [B, G] bodies went over the ground."""
    return np.concatenate([replay.paths for replay in replay_batches(components, genotypes)])


def path_grid(stored: rundir.StoredConfig, registry: Registry, task: str | None) -> Grid | None:
    """The grid paths are drawn over: ``task``'s, or the run's task's (with the run's
    task options); none for a genotype file with no --task."""
    from aurora_core.runs.results import task_grid

    name = task or stored.task
    if name is None:
        return None
    return task_grid(registry, name, stored.task_options(name))


def scored(task: Any, rollout: Any) -> np.ndarray:
    """``task``'s fitness of a replay's rollout, computed inside a compiled function as
    the run computes it (an eager one rounds apart in the last bit)."""
    return np.asarray(jax.jit(lambda r: task.evaluate(r)[0])(rollout))


def replay_fitness_lines(
    shapes: EpisodeShapes, stored: rundir.StoredConfig, index: int, source: Path, registry: Registry
) -> list[str]:
    """What the drawn episode scores in the run's task beside what the archive holds: a
    simulation run again can diverge from the run's own (docs/explore.md)."""
    task = stored.task
    if task is None or shapes.rollout is None or not source.is_dir():
        return []
    fitness = rundir.read_archive(source).get(task_fitness_key(task))
    if fitness is None:  # an archive written without its task's fitness: nothing to compare
        return []
    built = build(registry.get("task", task), stored.task_options(task))
    again = float(np.asarray(scored(built, shapes.rollout))[0])
    archived = float(fitness[index])
    if again == archived:
        return [f"{task} fitness of the episode drawn: {again!r}, the archive's, bit for bit"]
    return [
        f"{task} fitness of the episode drawn: {again!r}; the archive holds {archived!r} "
        f"(apart by {abs(again - archived):.3g}: this replay is not the run's own simulation, docs/explore.md)"
    ]

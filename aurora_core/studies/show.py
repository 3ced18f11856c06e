"""Pick one policy from a run directory (or a genotype file) and render its episode."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aurora_core.assembly import build, controller_context
from aurora_core.assembly.config import resolve_config
from aurora_core.errors import ConfigError
from aurora_core.host.registry import Registry
from aurora_core.protocols import Renderable
from aurora_core.runs import rundir


def choose_genotype(source: Path, index: int | None, best: bool, task: str | None) -> tuple[np.ndarray, dict]:
    """The genotype to show and the stored configuration it ran under ({} for a file)."""
    if source.is_dir():
        if not (source / rundir.ARCHIVE).exists():
            raise ConfigError(f"{str(source)!r} is not a run directory: it has no {rundir.ARCHIVE}")
        archive, config = rundir.read_archive(source), rundir.read_config(source)
        genotypes = archive["genotype"]
    elif source.suffix == ".npy" and source.exists():
        genotypes, config, archive = np.atleast_2d(np.load(source)), {}, None
    else:
        raise ConfigError(f"{str(source)!r} is neither a run directory nor a genotype .npy file")
    if len(genotypes) == 0:
        raise ConfigError(f"{str(source)!r} holds no policies")
    if best:
        if archive is None:
            raise ConfigError("--best needs a run directory, whose archive has the task fitness")
        task = task or config.get("components", {}).get("task", {}).get("name")
        key = f"task_fitness/{task}"
        if key not in archive:
            known = sorted(k.split("/", 1)[1] for k in archive if k.startswith("task_fitness/"))
            raise ConfigError(f"unknown task {task!r} for --best; tasks in this archive: {', '.join(known)}")
        index = int(np.argmax(archive[key]))
    index = 0 if index is None else index
    if not -len(genotypes) <= index < len(genotypes):
        raise ConfigError(
            f"--index {index} is out of range: the archive holds {len(genotypes)} policies (0-{len(genotypes) - 1})"
        )
    return genotypes[index], config


def render_policy(genotype: np.ndarray, stored: dict, registry: Registry, sim: str | None = None) -> str:
    """HTML of the policy's episode, with the simulator and controller it was evolved
    with, or with simulator ``sim`` of the same model (with its default options)."""
    stored_components, options = stored.get("components", {}), stored.get("options", {})
    components = {k: stored_components[k]["name"] for k in ("sim", "controller") if stored_components.get(k)}
    kept = ("controller",) if sim is not None else ("sim", "controller")
    if sim is not None:
        components["sim"] = sim
    config = resolve_config(None, {"components": components,
                                   "options": {k: options[k] for k in kept if k in options}})
    simulator = build(registry.get("simulator", config.components.sim), config.component_options("sim"))
    controller = build(registry.get("controller", config.components.controller),
                       config.component_options("controller"), controller_context(simulator))
    if not isinstance(simulator, Renderable):
        raise ConfigError(
            f"simulator {config.components.sim!r} cannot render episodes (it is not Renderable: no render_html); "
            "give --sim with a simulator of the same model that can"
        )
    if genotype.shape != (controller.genotype_size,):
        raise ConfigError(
            f"the genotype has shape {genotype.shape}, but controller {config.components.controller!r} "
            f"takes ({controller.genotype_size},)"
        )
    import jax.numpy as jnp

    return simulator.render_html(controller, controller.decode(jnp.asarray(genotype, jnp.float32)))

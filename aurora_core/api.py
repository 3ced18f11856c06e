"""The Python API: components by name or by hand, a whole run in memory, its result.

    import aurora_core as aurora

    components = aurora.build_components(sim="mujoco", descriptor="ae")
    result = aurora.evolve(components, iterations=100, batch_size=64, seed=0)
    result.coverage(), result.size  # in the run task's grid

`aurora run` drives the same loop (aurora_core.algorithm.evolution) with the same
engine, so the same settings and seed give the same archive (docs/python-api.md).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from aurora_core.algorithm.components import Components
from aurora_core.algorithm.engine import Engine, chunk_length
from aurora_core.algorithm.evolution import evolution, population_arrays
from aurora_core.algorithm.metrics import Grid
from aurora_core.algorithm.result import Result
from aurora_core.assembly import assemble, check_qualified_options, contracts
from aurora_core.assembly.config import resolve_config
from aurora_core.errors import ConfigError, did_you_mean
from aurora_core.host.kinds import BY_KEY, BY_NAME
from aurora_core.host.registry import Registry, load_registry

# The run settings build_components takes besides the component names.
SETTINGS = ("latent_dim", "target_size", "batch_size")
# Components fields by the kind whose protocol each follows.
COMPONENT_KINDS = {"simulator": "simulator", "controller": "controller", "task": "task",
                   "descriptor": "descriptor", "container": "container", "selector": "selector",
                   "variation": "variation"}


def build_components(preset: str = "quick", *, options: Mapping[str, Mapping[str, Any]] | None = None,
                     registry: Registry | None = None, **names_and_settings: Any) -> Components:
    """Components by registered name, built and checked as `aurora run` builds them:
    ``sim``, ``controller``, ``task``, ``descriptor``, ``encoder``, ``container``,
    ``selector``, ``variation`` (the defaults are `aurora run`'s), the run settings
    ``latent_dim``, ``target_size`` and ``batch_size`` (the batch the checks trace),
    the ``preset`` whose component options apply, and ``options`` by kind
    (``{"sim": {"episode_steps": 50}}``)."""
    names = {key: value for key, value in names_and_settings.items() if key in BY_KEY and key != "reporters"}
    settings = {key: value for key, value in names_and_settings.items() if key in SETTINGS}
    unknown = sorted(set(names_and_settings) - set(names) - set(settings))
    if unknown:
        valid = [key for key in BY_KEY if key != "reporters"] + list(SETTINGS)
        raise ConfigError(f"unknown setting {unknown[0]!r}{did_you_mean(unknown[0], valid)}; "
                          f"valid: {', '.join(valid)}")
    registry = registry or load_registry()
    sections = {key: dict(value) for key, value in (options or {}).items()}
    check_qualified_options(sections, registry)
    config = resolve_config(preset, None, {"components": names, "options": sections, **settings})
    return assemble(config, registry).components


def _owner(key: str, component: Any) -> str:
    return f"{key} {type(component).__name__} ({type(component).__module__})"


def check_components(components: Components, batch_size: int) -> None:
    """The checks `aurora run` makes before compiling, on components built by hand:
    every protocol member present, the controller sized for the simulator, and one
    iteration traced with every shape checked. Raises a ContractError that names the
    component."""
    owners = {BY_NAME[kind].key: _owner(kind, getattr(components, field))
              for field, kind in COMPONENT_KINDS.items()}
    for field, kind in COMPONENT_KINDS.items():
        contracts.check_members(getattr(components, field), kind, owners[BY_NAME[kind].key])
    for task in components.tasks:
        contracts.check_members(task, "task", _owner("task", task))
        contracts.check_task_declaration(task, task.name, _owner("task", task))
    if components.encoder is not None:
        owners["encoder"] = _owner("encoder", components.encoder)
        contracts.check_members(components.encoder, "encoder", owners["encoder"])
    contracts.check_action_scale(components.simulator, owners["sim"])
    contracts.check_controller_fits(components.controller, components.simulator, owners)
    task_owners = {task.name: _owner("task", task) for task in components.tasks}
    failures = contracts.trace_evaluation(components, owners, batch_size, task_owners)
    if failures:
        raise next(iter(failures.values()))


def evolve(components: Components, *, iterations: int, batch_size: int, seed: int = 0, log_every: int = 10,
           callback: Callable[[dict[str, Any]], None] | None = None, check: bool = True) -> Result:
    """Run AURORA (or a baseline: the descriptor decides) in memory: the initial
    population, ``iterations`` iterations of ``batch_size`` offspring, the encoder
    trained on its schedule, the container grown and size-controlled. A record after
    the initial population, every ``log_every`` iterations, after each encoder update
    and at the end goes to ``callback`` as it comes, and into the result. ``check``
    runs `aurora run`'s checks first (check_components). Nothing is written."""
    for name, value in (("iterations", iterations), ("batch_size", batch_size), ("log_every", log_every)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(f"{name} must be a positive integer, got {value!r}")
    if check:
        check_components(components, batch_size)
    engine = Engine(components, batch_size, chunk_length(log_every))
    state, records = evolution(engine, seed, iterations, log_every, callback)
    grids = {task.name: Grid.of(task) for task in components.tasks}
    return Result(population_arrays(engine.population(state)), records, grids, components.task.name, state=state,
                  engine=engine)


def reevaluate(result: Result, *, noise: Mapping[str, float] | None = None, samples: int = 1,
               batch_size: int | None = None, limit: int | None = None, seed: int = 0,
               registry: Registry | None = None) -> dict[str, Any]:
    """Run a result's members again with the components that made it, as `aurora
    reevaluate` does: exactly (no ``noise``), or ``samples`` times each under ``noise``
    (name -> standard deviation: ``genotype``, ``actions``, or the simulator's own).
    The summary per task (docs/reevaluation.md); a result read by ``load_run`` also
    gets it written into its run directory."""
    from aurora_core.runs.reevaluation import reevaluate_run, reevaluation

    if result.engine is not None and result.state is not None:
        return reevaluation(result.engine, result.state, dict(result.population), dict(noise or {}), samples,
                            batch_size, limit, seed)[0]
    if result.run_dir is not None:
        return reevaluate_run(result.run_dir, registry or load_registry(), dict(noise or {}), samples,
                              batch_size, limit, seed)
    raise ConfigError("this Result has neither the engine that made it nor a run directory to rebuild it from")

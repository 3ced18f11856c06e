"""The Python API: components by name or by hand, a whole run in memory, its result.

    import aurora_core as aurora

    components = aurora.build_components(sim="mujoco", descriptor="ae")
    result = aurora.evolve(components, iterations=100, batch_size=64, seed=0)
    result.coverage(), result.size  # in the run task's grid

`aurora run` drives the same loop (aurora_core.algorithm.evolution) with the same
engine, so the same settings and seed give the same archive (docs/python-api.md).
"""

from __future__ import annotations

import collections
import dataclasses
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from aurora_core.algorithm.components import Components
from aurora_core.algorithm.engine import Engine, chunk_length
from aurora_core.algorithm.evolution import evolving, population_arrays
from aurora_core.algorithm.reevaluation import search_sampling
from aurora_core.algorithm.result import Result
from aurora_core.assembly import contracts
from aurora_core.assembly.building import assemble, check_qualified_options
from aurora_core.assembly.config import resolve_config
from aurora_core.errors import ConfigError, did_you_mean, require_positive_integer
from aurora_core.grids import Grid
from aurora_core.host.kinds import BY_KEY, BY_NAME
from aurora_core.host.registry import Registry, load_registry

# The run settings build_components takes besides the component names.
SETTINGS = ("latent_dim", "target_size", "batch_size")
# Components fields by the kind whose protocol each follows.
COMPONENT_KINDS = {
    "simulator": "simulator",
    "controller": "controller",
    "task": "task",
    "descriptor": "descriptor",
    "container": "container",
    "selector": "selector",
    "variation": "variation",
}


def build_components(
    preset: str = "quick",
    *,
    options: Mapping[str, Mapping[str, Any]] | None = None,
    registry: Registry | None = None,
    **names_and_settings: Any,
) -> Components:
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
        raise ConfigError(
            f"unknown argument {unknown[0]!r} of build_components{suggestion(unknown[0], valid)}; "
            f"valid: {', '.join(valid)}"
        )
    for key, value in names.items():
        if not isinstance(value, str) and not (BY_KEY[key].multiple and isinstance(value, list | tuple)):
            raise ConfigError(
                f"build_components({key}=...) takes a registered name, got {value!r}; "
                "put a component you built yourself into aurora.Components(...)"
            )
    require_positive_integers_of("build_components", {k: v for k, v in settings.items() if v is not None})
    registry = registry or load_registry()
    sections = {key: dict(value) for key, value in (options or {}).items()}
    check_qualified_options(sections, registry)
    config = resolve_config(preset, None, {"components": names, "options": sections, **settings})
    return assemble(config, registry).components


def suggestion(given: str, valid: list[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest valid name, a prefix counting as close
    (``simulator`` -> ``sim``); or nothing."""
    close = did_you_mean(given, valid)
    if close:
        return close
    prefixed = [name for name in valid if given.startswith(name) or name.startswith(given)]
    return f" (did you mean {prefixed[0]!r}?)" if prefixed else ""


def require_positive_integers_of(function: str, values: Mapping[str, Any]) -> None:
    """A ConfigError naming the first of ``values`` that is not a positive integer."""
    for name, value in values.items():
        require_positive_integer(f"{function}: {name}", value)


def require_seed(function: str, seed: Any) -> None:
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(
            f"{function}: seed must be an integer >= 0, got {seed!r}"
            + (f"; pass seed={int(seed)}" if isinstance(seed, str) and seed.isdigit() else "")
        )


def check_slots(components: Components) -> None:
    """Each slot of hand-built Components holds a component: not a class (pass an
    instance), not a name (build_components takes names)."""
    slots = [(field, getattr(components, field)) for field in COMPONENT_KINDS]
    slots += [(f"tasks[{index}]", task) for index, task in enumerate(components.tasks)]
    for field, value in slots:
        if isinstance(value, type):
            raise ConfigError(f"{field}={value.__name__} is a class; pass an instance, {value.__name__}(...)")
        if isinstance(value, str):
            key = "sim" if field == "simulator" else field
            raise ConfigError(
                f"{field}={value!r} is a name, not a component; build components by name with "
                f"aurora.build_components({key}={value!r})"
            )


def _owner(key: str, component: Any) -> str:
    return f"{key} {type(component).__name__} ({type(component).__module__})"


def check_components(components: Components, batch_size: int) -> None:
    """The checks `aurora run` makes before compiling, on components built by hand:
    every protocol member present, the controller sized for the simulator, and one
    iteration traced with every shape checked, and the encoder's training rehearsed on
    a small batch. Raises a ContractError (or a ConfigError) that names the component."""
    require_positive_integers_of("check_components", {"batch_size": batch_size})
    _check_components(components, batch_size)


def _check_components(components: Components, batch_size: int, log_every: int = 1, sampling: Any = None) -> None:
    """``check_components``, tracing the programs of a run that logs every ``log_every``
    iterations with ``sampling``: that run then calls the programs traced here."""
    check_slots(components)
    owners = {BY_NAME[kind].key: _owner(kind, getattr(components, field)) for field, kind in COMPONENT_KINDS.items()}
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
    failures = contracts.trace_iteration(
        components, owners, batch_size, task_owners, chunk_length=chunk_length(log_every), sampling=sampling
    )
    if failures:
        raise next(iter(failures.values()))
    if components.encoder is not None:
        contracts.check_training(components.encoder, components.simulator.observation_shape, owners["encoder"])


def evolve(
    components: Components,
    *,
    iterations: int,
    batch_size: int,
    seed: int = 0,
    log_every: int = 10,
    callback: Callable[[dict[str, Any]], None] | None = None,
    check: bool = True,
    init: Result | None = None,
    samples: int = 1,
    noise: Mapping[str, float] | None = None,
) -> Result:
    """Run AURORA (or a baseline: the descriptor decides) in memory: the initial
    population, ``iterations`` iterations of ``batch_size`` offspring, the encoder
    trained on its schedule, the container grown and size-controlled. A record after
    the initial population, every ``log_every`` iterations, after each encoder update
    and at the end goes to ``callback`` as it comes, and into the result. ``check``
    runs `aurora run`'s checks first (check_components). Nothing is written.

    ``init`` continues a Result (of ``evolve``, or of ``load_run`` on a run with a
    checkpoint) made with these components and batch size, up to ``iterations`` in
    all, as `aurora run --resume --iterations` does: 6 iterations then ``evolve(...,
    iterations=12, init=result)`` give the 12-iteration run's arrays.

    ``samples`` and ``noise`` search under noise, as `aurora run --samples K --noise
    NAME=SCALE`: each policy is evaluated K times, and the container sees the medians
    (docs/reevaluation.md)."""
    # Only the last step is kept: each holds a whole container.
    [last] = collections.deque(
        iterate(
            components,
            iterations=iterations,
            batch_size=batch_size,
            seed=seed,
            log_every=log_every,
            check=check,
            init=init,
            callback=callback,
            samples=samples,
            noise=noise,
        ),
        maxlen=1,
    )
    return last.result()


@dataclass(frozen=True)
class Step:
    """One record of a run driven step by step (``iterate``), with the state it was
    taken from and every record so far (a continued Result's own first);
    ``result()`` is the Result as it stands then."""

    record: dict[str, Any]
    state: Any
    engine: Engine = dataclasses.field(repr=False)
    history: tuple[dict[str, Any], ...] = dataclasses.field(default=(), repr=False)

    def result(self) -> Result:
        components = self.engine.components
        grids = {task.name: Grid.of(task) for task in components.tasks}
        return Result(
            population_arrays(self.engine.population(self.state)),
            list(self.history) or [self.record],
            grids,
            components.task.name,
            state=self.state,
            engine=self.engine,
        )


def iterate(
    components: Components,
    *,
    iterations: int,
    batch_size: int,
    seed: int = 0,
    log_every: int = 10,
    check: bool = True,
    init: Result | None = None,
    callback: Callable[[dict[str, Any]], None] | None = None,
    samples: int = 1,
    noise: Mapping[str, float] | None = None,
) -> Iterator[Step]:
    """``evolve`` one record at a time: a Step after the initial population (unless
    continuing ``init``), every ``log_every`` iterations, after each encoder update
    and at the end. Stop whenever you like (``break``); continue later with
    ``evolve(..., init=step.result())``. Each step's ``result()`` holds every record
    so far."""
    require_positive_integers_of(
        "evolve", {"iterations": iterations, "batch_size": batch_size, "log_every": log_every, "samples": samples}
    )
    require_seed("evolve", seed)
    if init is not None:
        require_more_iterations(init, iterations)
    sampling = search_sampling(dict(noise or {}), samples, components.simulator)
    if check:
        _check_components(components, batch_size, log_every, sampling)
    engine = Engine(components, batch_size, chunk_length(log_every), sampling=sampling)
    state = None if init is None else continued_state(engine, init)
    history = list(init.records) if init is not None else []
    for reached, record in evolving(engine, seed, iterations, log_every, state=state):
        if callback is not None:
            callback(record)
        history.append(record)
        yield Step(record, reached, engine, tuple(history))


def require_more_iterations(init: Result, iterations: int) -> None:
    """``iterations`` is the total, as for `aurora run --resume --iterations`: one at or
    below what ``init`` ran would do nothing, and is refused with the total to pass."""
    if init.records:
        done = int(init.records[-1]["iteration"])
    else:
        done = None if init.state is None else int(init.state.iteration)
    if done is not None and iterations <= done:
        raise ConfigError(
            f"iterations={iterations} is not more than the {done} that init= already ran: iterations is the "
            f"total, as for `aurora run --resume --iterations`; pass iterations={done + iterations} for "
            f"{iterations} more"
        )


def continued_state(engine: Engine, init: Result) -> Any:
    """The state to continue ``init`` from: its own, or its run directory's checkpoint."""
    if init.engine is not None and init.engine.components != engine.components:
        raise ConfigError("init= was made with other components; continue a Result with the components that made it")
    if init.engine is not None and init.engine.batch_size != engine.batch_size:
        raise ConfigError(f"init= was made at batch_size={init.engine.batch_size}; continue it at that batch size")
    if init.engine is not None and init.engine.sampling != engine.sampling:
        raise ConfigError("init= was made with other samples or noise; continue a Result with its own")
    if init.state is not None:
        return init.state
    if init.run_dir is None:
        raise ConfigError("init= holds no state to continue: give a Result of evolve, or load_run of a run directory")
    from aurora_core.runs import checkpoint

    return checkpoint.load(init.run_dir).restore(engine.state_template())


def reevaluate(
    result: Result,
    *,
    noise: Mapping[str, float] | None = None,
    samples: int = 1,
    batch_size: int | None = None,
    limit: int | None = None,
    seed: int = 0,
    registry: Registry | None = None,
) -> dict[str, Any]:
    """Run a result's members again with the components that made it, as `aurora
    reevaluate` does: exactly (no ``noise``), or ``samples`` times each under ``noise``
    (name -> standard deviation: ``genotype``, ``actions``, or the simulator's own).
    The summary per task (docs/reevaluation.md); a result read by ``load_run`` also
    gets it written into its run directory."""
    from aurora_core.runs.reevaluation import reevaluate_run, reevaluation

    if result.engine is not None and result.state is not None:
        return reevaluation(
            result.engine, result.state, dict(result.arrays), dict(noise or {}), samples, batch_size, limit, seed
        )[0]
    if result.run_dir is not None:
        return reevaluate_run(
            result.run_dir, registry or load_registry(), dict(noise or {}), samples, batch_size, limit, seed
        )
    raise ConfigError("this Result has neither the engine that made it nor a run directory to rebuild it from")

"""The checks every assembled component passes before anything is compiled.

Declarations are read from the components; shapes come from tracing the whole
evaluation with ``jax.eval_shape``, which runs no physics and compiles nothing. Each
failure is a ``ContractError`` whose message names the component and its
plugin, so the author of that plugin knows what to fix.
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import inspect
from collections.abc import Mapping
from typing import Any

from aurora_core import protocols
from aurora_core.errors import ContractError, blamed
from aurora_core.host.kinds import BY_NAME


def protocol_members(protocol: type) -> list[str]:
    """The attributes and methods a protocol requires, in declaration order: its
    attributes are read-only properties, so a frozen dataclass field satisfies one."""
    return [
        name
        for name, value in vars(protocol).items()
        if not name.startswith("_") and (inspect.isfunction(value) or isinstance(value, property))
    ]


# Protocols a component of a kind may implement as a whole, or not at all.
OPTIONAL_PROTOCOLS = {
    "container": (protocols.SizeControlled, protocols.Growable),
    "simulator": (
        protocols.Renderable,
        protocols.Drawable,
        protocols.Perturbable,
        protocols.Positioned,
        protocols.PositionObserved,
    ),
    "task": (
        protocols.Summarised,
        protocols.FitnessBounded,
        protocols.Labelled,
        protocols.TargetSized,
        protocols.SimulatorFitted,
    ),
    "descriptor": (protocols.Gridded, protocols.ObservationKeeping),
}


def check_members(component: Any, kind: str, owner: str) -> None:
    """Every attribute and method of ``kind``'s protocol is present on ``component``, and
    each optional protocol it starts to implement is implemented whole."""
    protocol = getattr(protocols, BY_NAME[kind].protocol)
    missing = [name for name in protocol_members(protocol) if not hasattr(component, name)]
    if missing:
        raise ContractError(
            f"{owner} lacks {', '.join(missing)}, required by the {protocol.__name__} protocol (docs/plugins.md)"
        )
    for optional in OPTIONAL_PROTOCOLS.get(kind, ()):
        members = protocol_members(optional)
        present = [name for name in members if hasattr(component, name)]
        if present and len(present) < len(members):
            absent = [name for name in members if name not in present]
            raise ContractError(
                f"{owner} has {', '.join(present)} of the optional {optional.__name__} protocol "
                f"but lacks {', '.join(absent)}; implement all of it or none (docs/plugins.md)"
            )


def check_task_declaration(task: Any, registered_name: str, owner: str) -> None:
    """The task's name is the one it is registered under, and its bounds and grid agree."""
    if task.name != registered_name:
        raise ContractError(
            f"{owner} is registered as {registered_name!r} but its Task.name is {task.name!r}; "
            "the two must be the same (the name keys its fitness and descriptor in every record)"
        )
    low, high, grid = task.descriptor_low, task.descriptor_high, task.grid_shape
    if not all(isinstance(v, tuple) for v in (low, high, grid)):
        raise ContractError(f"{owner}: descriptor_low, descriptor_high and grid_shape must be tuples")
    if not (len(low) == len(high) == len(grid) >= 1):
        raise ContractError(
            f"{owner} declares {len(low)} lower bounds, {len(high)} upper bounds and a "
            f"{len(grid)}-D grid; all three must have the task descriptor's width"
        )
    if not all(isinstance(n, int) and n >= 1 for n in grid):
        raise ContractError(f"{owner}: grid_shape must hold positive integers, got {grid}")
    if not all(lo < hi for lo, hi in zip(low, high, strict=True)):
        raise ContractError(f"{owner}: every descriptor_low must be below its descriptor_high, got {low} and {high}")


def check_action_scale(simulator: Any, owner: str) -> tuple[float, ...]:
    """``action_scale`` is one positive number, or one per action: returned per action."""
    scale, count = simulator.action_scale, simulator.action_size
    values = scale if isinstance(scale, tuple) else (scale,) * count
    if len(values) != count or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and 0 < v < float("inf") for v in values
    ):
        raise ContractError(
            f"{owner}: action_scale must be a positive number or a tuple of {count} positive numbers "
            f"(one per action), got {scale!r}"
        )
    return tuple(float(v) for v in values)


def check_training(encoder: Any, observation_shape: tuple[int, ...], owner: str, batch: int = 8) -> None:
    """``encoder.train`` on a small batch of random observations returns ``(state, loss)``:
    a state of init's structure and a finite scalar loss. Train runs on the host, not
    traced, so only a call shows what it returns; a small one costs seconds where a
    wrong return found at the first update costs the iterations before it."""
    import jax
    import jax.numpy as jnp
    import numpy as np

    key = jax.random.PRNGKey(0)
    with blamed_on(owner, "to initialise"):
        state = encoder.init(key, tuple(observation_shape))
    observations = jax.random.normal(key, (batch, *observation_shape))
    with blamed_on(owner, "to train on a batch of observations"):
        returned = encoder.train(state, observations, jnp.ones(batch, bool), key)
    expected = "Encoder.train must return (state, loss): the new state, of init's structure, and a finite scalar loss"
    if not (isinstance(returned, tuple) and len(returned) == 2):
        raise ContractError(
            f"{owner}'s train returned a {type(returned).__name__}, not a (state, loss) pair. {expected}"
        )
    trained, loss = returned
    if jax.tree.structure(trained) != jax.tree.structure(state):
        raise ContractError(f"{owner}'s train returned a state of another structure than init's. {expected}")
    loss_value = np.asarray(loss)
    if loss_value.size != 1 or not np.isfinite(loss_value.astype(float)).all():
        raise ContractError(f"{owner}'s train returned the loss {loss!r}. {expected}")


def check_controller_fits(controller: Any, simulator: Any, owners: Mapping[str, str]) -> None:
    """The controller maps the simulator's inputs to the simulator's actions."""
    if (controller.input_size, controller.output_size) != (simulator.controller_input_size, simulator.action_size):
        raise ContractError(
            f"{owners['controller']} maps {controller.input_size} inputs to {controller.output_size} actions, "
            f"but {owners['sim']} provides {simulator.controller_input_size} inputs and takes "
            f"{simulator.action_size} actions; size it from the simulator (MLPController.sized_for(simulator))"
        )


def blamed_on(owner: str, doing: str) -> contextlib.AbstractContextManager[None]:
    """Turn any error raised by a plugin's code into one line that names the plugin."""
    return blamed(f"{owner} failed {doing}", ContractError)


def expect_shape(value: Any, shape: tuple[int, ...], owner: str, what: str, why: str = "") -> None:
    actual = tuple(getattr(value, "shape", ()))
    if actual != tuple(shape):
        raise ContractError(f"{owner} returns {what} of shape {actual}, expected {tuple(shape)}{why}")


def check_task_output(task: Any, fitness: Any, descriptor: Any, batch: int, owner: str) -> None:
    expect_shape(fitness, (batch,), owner, "a fitness")
    width = len(task.descriptor_low)
    expect_shape(descriptor, (batch, width), owner, "a task descriptor", f": its bounds and grid are {width}-D")


def check_population(population: Any, genotype_size: int, descriptor_size: int, owner: str) -> None:
    """``Container.population`` returns a core Population of consistent shapes."""
    from aurora_core.records import Population

    if not isinstance(population, Population):
        raise ContractError(
            f"{owner}: population(state) returns {type(population).__name__}, not an aurora_core.records.Population"
        )
    slots = population.occupied.shape[:1]
    expect_shape(population.occupied, slots, owner, "an occupancy mask", " from population(state)")
    expect_shape(population.genotypes, (*slots, genotype_size), owner, "genotypes", " from population(state)")
    expect_shape(population.descriptors, (*slots, descriptor_size), owner, "descriptors", " from population(state)")
    expect_shape(population.fitness, slots, owner, "a fitness", " from population(state)")


def check_add_info(info: Any, batch: int, owner: str) -> None:
    from aurora_core.records import AddInfo

    if not isinstance(info, AddInfo):
        raise ContractError(
            f"{owner}: add returns ({type(info).__name__}) as its second value, not an "
            "aurora_core.records.AddInfo; add returns (state, AddInfo)"
        )
    expect_shape(info.status, (batch,), owner, "an add status", ": one per candidate")


def check_extras(rollout: Any, declared: Mapping[str, tuple[int, ...]], batch: int, owner: str) -> None:
    """The rollout's extras are exactly the declared names, each [B, *declared shape]."""
    recorded = set(rollout.extras)
    if recorded != set(declared):
        raise ContractError(f"{owner} declares the extras {sorted(declared)} but its rollout holds {sorted(recorded)}")
    for name, shape in declared.items():
        expect_shape(rollout.extras[name], (batch, *shape), owner, f"the extra {name!r}")


def trace_iteration(
    components: Any,
    owners: Mapping[str, str],
    batch: int,
    task_owners: Mapping[str, str],
    *,
    chunk_length: int = 1,
    sampling: Any = None,
) -> dict[str, ContractError]:
    """Trace a run's first state and one iteration of ``components`` with
    ``jax.eval_shape``, through the engine's own steps (``Engine.evaluate``, ``start``,
    ``ask`` and ``tell``), and check every shape; ``owners`` names each component (by
    config key) in the errors.

    Each plugin call inside those steps runs under its blame (``checked_components``),
    so the trace cannot drift from the step it checks. The checked components equal
    the components, so with the run's ``chunk_length`` and ``sampling`` the checked
    engine equals the run's, and the evaluation program traced here is the one the run
    calls: the run does not trace it again (a brax rollout traces for 7 s or more).
    Returns the error of each task other than the run's whose traced output does not
    fit, by task name; the caller skips those. Any other misfit raises.
    """
    from aurora_core.algorithm.engine import Engine

    def engine_of(checked: Any) -> Engine:
        return Engine(checked, batch_size=batch, chunk_length=chunk_length, sampling=sampling)

    log = TraceLog()
    engine = engine_of(checked_components(components, owners, batch, task_owners, log))
    try:
        hash(engine)
    except TypeError as error:
        raise ContractError(
            "every component must be hashable, as a frozen dataclass is: the engine's compiled steps "
            f"take them as a static argument ({error})"
        ) from None
    if engine in PASSED:  # equal components passed in this process: the same checks, the same outcome
        return dict(PASSED[engine])
    if not trace_steps(engine, components.task.name, log):
        # An equal engine's evaluation was traced before in this process and served this
        # one, so its plugin calls were not checked now: trace again with unequal copies.
        log = TraceLog()
        unequal = engine_of(checked_components(components, owners, batch, task_owners, log, equal=False))
        trace_steps(unequal, components.task.name, log)
    elif log.failures:
        # That evaluation program holds zeros for the failing tasks: no engine of these
        # components may reuse it (the run skips those tasks, so its engine differs).
        Engine._exact_jit.clear_cache()  # pyright: ignore[reportAttributeAccessIssue]: jax's jit declares no clear_cache
    PASSED[engine] = dict(log.failures)
    return log.failures


# The checked engines that passed in this process, with the errors of the other tasks
# that did not fit: a later check of equal components (a re-evaluation after its run,
# in one process) returns those without tracing.
PASSED: dict[Any, dict[str, ContractError]] = {}


@dataclasses.dataclass
class TraceLog:
    """What the checks saw during one trace: how many plugin calls they checked, and
    the error of each task other than the run's whose output did not fit."""

    calls: int = 0
    failures: dict[str, ContractError] = dataclasses.field(default_factory=dict)


def trace_steps(engine: Any, task_name: str, log: TraceLog) -> bool:
    """Trace ``engine``'s evaluation, first state, ask and tell; whether the evaluation
    was traced now (its plugin calls checked), not served by a program traced before."""
    import jax
    import jax.numpy as jnp

    checked = engine.components
    key = jax.ShapeDtypeStruct((2,), jnp.uint32)
    genotypes = jax.ShapeDtypeStruct((engine.batch_size, checked.controller.genotype_size), jnp.float32)
    encoder_state = None
    if checked.encoder is not None:
        encoder = checked.encoder
        encoder_state = jax.eval_shape(lambda k: encoder.init(k, checked.simulator.observation_shape), key)
    before = log.calls
    evaluation, fitness = jax.eval_shape(engine.evaluate, genotypes, encoder_state)
    if log.calls == before:
        return False
    if task_name in log.failures:
        raise log.failures[task_name]
    initial = (genotypes, evaluation, fitness)
    state, _ = jax.eval_shape(engine.start, encoder_state, key, (initial, initial))
    state, offspring = jax.eval_shape(engine.ask, state)
    state, _ = jax.eval_shape(engine.tell, state, offspring, evaluation, fitness)
    if isinstance(checked.container, protocols.SizeControlled):
        jax.eval_shape(checked.container.threshold, state.archive)
    return True


def checked_components(
    components: Any,
    owners: Mapping[str, str],
    batch: int,
    task_owners: Mapping[str, str],
    log: TraceLog,
    equal: bool = True,
) -> Any:
    """``components`` with each plugin call the engine makes wrapped: it runs under its
    plugin's blame, its output's shapes are checked, and ``log`` counts it. A task other
    than the run's whose output does not fit is recorded in ``log.failures`` and gives
    zeros of its declared shapes instead, so that tracing goes on without it. Each
    wrapped component equals (and hashes as) its original, or, with ``equal`` off,
    equals nothing else (``with_methods``)."""
    from aurora_core.records import Evaluation

    a = components
    failures = log.failures
    genotype_size, dimension = a.controller.genotype_size, a.descriptor.dimension

    # The engine evaluates at least EVALUATED_ROWS rows at once (a smaller batch is
    # padded), so a rollout's and a description's rows are those it was given.
    def rollout_fits(rollout: Any, _controller: Any, params: Any) -> None:
        rows = rows_of(params)
        observation_shape = (rows, *a.simulator.observation_shape)
        expect_shape(rollout.observation, observation_shape, owners["sim"], "observations", ": [B, *observation_shape]")
        expect_shape(rollout.valid, (rows,), owners["sim"], "a valid flag")
        check_extras(rollout, a.simulator.extras, rows, owners["sim"])

    def features_fit(features: Any, evaluation: Evaluation, encoder_state: Any) -> None:
        rows = rows_of(evaluation.valid)
        if a.encoder is not None:
            with blamed_on(owners["encoder"], "to encode observations"):
                codes = a.encoder.encode(encoder_state, evaluation.observation)
            width = a.encoder.latent_dim
            why = f": [B, latent_dim] with latent_dim = {width}"
            expect_shape(codes, (rows, width), owners["encoder"], "latent codes", why)
        why = f": [B, dimension] with dimension = {dimension}"
        expect_shape(features, (rows, dimension), owners["descriptor"], "features", why)

    def task_checked(task: Any) -> Any:
        owner = task_owners[task.name]

        def evaluate(rollout: Any) -> Any:
            log.calls += 1
            try:
                with blamed_on(owner, "to evaluate a rollout"):
                    fitness, descriptor = task.evaluate(rollout)
                check_task_output(task, fitness, descriptor, rows_of(rollout.valid), owner)
            except ContractError as error:
                if task.name == a.task.name:
                    raise
                failures[task.name] = error
                rows = rows_of(rollout.valid)
                return jnp_zeros((rows,)), jnp_zeros((rows, len(task.descriptor_low)))
            return fitness, descriptor

        return with_methods(task, {"evaluate": evaluate}, equal=equal)

    def genotypes_fit(owner: str, what: str) -> Any:
        return lambda genotypes, *_: expect_shape(genotypes, (batch, genotype_size), owner, what)

    def wrap(component: Any, owner: str, methods: Mapping[str, tuple[str, Any]]) -> Any:
        return checked(component, owner, methods, log, equal)

    container, selector, variation = owners["container"], owners["selector"], owners["variation"]
    tasks = tuple(task_checked(task) for task in a.tasks)
    descriptor = wrap(a.descriptor, owners["descriptor"], {"describe": ("to describe an evaluation", features_fit)})
    if a.encoder is not None:
        encoder = wrap(a.encoder, owners["encoder"], {"init": ("to initialise", None)})
        descriptor = with_methods(descriptor, {"encoder": encoder}, attribute=True, equal=equal)
    return dataclasses.replace(
        a,
        simulator=wrap(a.simulator, owners["sim"], {"rollout": ("to roll out a batch", rollout_fits)}),
        controller=wrap(
            a.controller, owners["controller"], {"decode": ("to decode genotypes [B, genotype_size]", None)}
        ),
        task=next(t for t in tasks if t.name == a.task.name),
        tasks=tasks,
        descriptor=descriptor,
        container=wrap(
            a.container,
            container,
            {
                "init": ("to initialise", None),
                "calibrate": ("to calibrate its size control", None),
                "add": ("to add a batch", lambda result, *_: check_add_info(result[1], batch, container)),
                "control_size": ("to control its size", None),
                "rebuild": ("to rebuild", None),
                "threshold": ("to give its threshold", None),
                "population": (
                    "to give its population",
                    lambda population, *_: check_population(population, genotype_size, dimension, container),
                ),
            },
        ),
        selector=wrap(a.selector, selector, {"select": ("to select parents", genotypes_fit(selector, "parents"))}),
        variation=wrap(a.variation, variation, {"vary": ("to vary parents", genotypes_fit(variation, "offspring"))}),
    )


def rows_of(batch: Any) -> int:
    """The rows of a batch: the leading axis of its first array."""
    import jax

    return int(jax.tree.leaves(batch)[0].shape[0])


def jnp_zeros(shape: tuple[int, ...]) -> Any:
    import jax.numpy as jnp

    return jnp.zeros(shape, jnp.float32)


def checked(
    component: Any, owner: str, methods: Mapping[str, tuple[str, Any]], log: TraceLog, equal: bool = True
) -> Any:
    """``component`` with each of ``methods`` (name: what it is doing, and a check of
    its output given its arguments, or None) run under ``owner``'s blame and counted in
    ``log``. Methods the component does not have are left out: the protocols' checks
    have named them. ``equal``: as ``with_methods``."""

    def wrapped(name: str, doing: str, check: Any) -> Any:
        original = getattr(component, name)

        def method(*args: Any, **kwargs: Any) -> Any:
            log.calls += 1
            with blamed_on(owner, doing):
                result = original(*args, **kwargs)
            if check is not None:
                check(result, *args)
            return result

        return method

    present = {name: spec for name, spec in methods.items() if callable(getattr(component, name, None))}
    return with_methods(component, {name: wrapped(name, *spec) for name, spec in present.items()}, equal=equal)


def with_methods(component: Any, replacements: Mapping[str, Any], attribute: bool = False, equal: bool = True) -> Any:
    """A shallow copy of ``component`` whose class is a subclass of its own with
    ``replacements`` as its methods (or, with ``attribute``, its attributes): it still
    passes every isinstance check. With ``equal`` it equals and hashes as the original,
    so that an engine of such copies is the engine of the originals under ``jit`` and
    shares its traced programs; without, it equals nothing else, so that no program
    traced for the original is reused for it."""
    cls = type(component)
    members: dict[str, Any] = (
        {name: property(lambda _self, value=value: value) for name, value in replacements.items()}
        if attribute
        else {name: staticmethod(function) for name, function in replacements.items()}
    )
    if equal:
        members["__eq__"] = lambda _self, other: component == original_of(other)
        members["__hash__"] = lambda _self: hash(component)
        members["_checked_original"] = component
    subclass = type(f"Checked{cls.__name__}", (cls,), {"__slots__": (), "__module__": cls.__module__, **members})
    clone = copy.copy(component)
    object.__setattr__(clone, "__class__", subclass)
    return clone


def original_of(component: Any) -> Any:
    """The component an equal checked copy (``with_methods``) was made from; any other
    object as it is."""
    return vars(type(component)).get("_checked_original", component)


def trace_evaluation(components: Any, owners: Mapping[str, str], batch: int, task_owners: Mapping[str, str]):
    """``trace_iteration``, by its 0.2 name (it traces a whole iteration, not only the
    evaluation), with a warning (aurora_core.deprecation.OLD_FORMS)."""
    from aurora_core.deprecation import deprecated

    deprecated("trace_evaluation")
    return trace_iteration(components, owners, batch, task_owners)

"""The checks every assembled component passes before anything is compiled.

Declarations are read from the components; shapes come from tracing the whole
evaluation with ``jax.eval_shape``, which runs no physics and compiles nothing. Each
failure is a ``ContractError`` whose message names the component and its
plugin, so the author of that plugin knows what to fix.
"""

from __future__ import annotations

import contextlib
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


def trace_iteration(components: Any, owners: Mapping[str, str], batch: int, task_owners: Mapping[str, str]):
    """Trace one iteration of ``components`` with ``jax.eval_shape`` and check every
    shape; ``owners`` names each component (by config key) in the errors.

    Returns the error of each task other than the run's whose traced output does not
    fit, by task name; the caller skips those. Any other misfit raises.
    """
    import jax
    import jax.numpy as jnp

    from aurora_core.records import Evaluation

    a = components
    genotype_size = a.controller.genotype_size
    key = jax.ShapeDtypeStruct((2,), jnp.uint32)
    genotypes = jax.ShapeDtypeStruct((batch, genotype_size), jnp.float32)
    with blamed_on(owners["controller"], "to decode genotypes [B, genotype_size]"):
        params = jax.eval_shape(a.controller.decode, genotypes)
    with blamed_on(owners["sim"], "to roll out a batch"):
        rollout = jax.eval_shape(lambda p: a.simulator.rollout(a.controller, p), params)
    expect_shape(
        rollout.observation,
        (batch, *a.simulator.observation_shape),
        owners["sim"],
        "observations",
        ": [B, *observation_shape]",
    )
    expect_shape(rollout.valid, (batch,), owners["sim"], "a valid flag")
    check_extras(rollout, a.simulator.extras, batch, owners["sim"])

    fitness, task_descriptors, failures = {}, {}, {}
    for task in a.tasks:
        try:
            with blamed_on(task_owners[task.name], "to evaluate a rollout"):
                task_fitness, task_descriptor = jax.eval_shape(task.evaluate, rollout)
            check_task_output(task, task_fitness, task_descriptor, batch, task_owners[task.name])
        except ContractError as error:
            failures[task.name] = error
            continue
        fitness[task.name], task_descriptors[task.name] = task_fitness, task_descriptor
    if a.task.name in failures:
        raise failures[a.task.name]

    encoder_state = None
    if a.encoder is not None:
        with blamed_on(owners["encoder"], "to initialise"):
            encoder_state = jax.eval_shape(lambda k: a.encoder.init(k, a.simulator.observation_shape), key)
        with blamed_on(owners["encoder"], "to encode observations"):
            codes = jax.eval_shape(a.encoder.encode, encoder_state, rollout.observation)
        expect_shape(
            codes,
            (batch, a.encoder.latent_dim),
            owners["encoder"],
            "latent codes",
            f": [B, latent_dim] with latent_dim = {a.encoder.latent_dim}",
        )

    evaluation = Evaluation(rollout.observation, fitness, task_descriptors, rollout.valid)
    with blamed_on(owners["descriptor"], "to describe an evaluation"):
        features = jax.eval_shape(a.descriptor.describe, evaluation, encoder_state)
    expect_shape(
        features,
        (batch, a.descriptor.dimension),
        owners["descriptor"],
        "features",
        f": [B, dimension] with dimension = {a.descriptor.dimension}",
    )

    stored = evaluation.replace(features=features)
    size_controlled = isinstance(a.container, protocols.SizeControlled)
    with blamed_on(owners["container"], "to initialise"):
        state = jax.eval_shape(lambda e: a.container.init(genotype_size, a.descriptor.dimension, e, 2 * batch), stored)
    with blamed_on(owners["container"], "to add a batch and rebuild"):

        def one_iteration(s, g, d, f, e, valid):
            if size_controlled:
                s = a.container.calibrate(s, d, valid)
            s, info = a.container.add(s, g, d, f, e)
            if size_controlled:
                s = a.container.control_size(s)
                a.container.threshold(s)
            members = a.container.population(s)
            s = a.container.rebuild(s, members.descriptors, members.evaluation)
            return info, a.container.population(s)

        info, population = jax.eval_shape(
            one_iteration, state, genotypes, features, fitness[a.task.name], stored, rollout.valid
        )
    check_add_info(info, batch, owners["container"])
    check_population(population, genotype_size, a.descriptor.dimension, owners["container"])
    with blamed_on(owners["selector"], "to select parents"):
        parents = jax.eval_shape(lambda k, p: a.selector.select(k, p, batch), key, population)
    expect_shape(parents, (batch, genotype_size), owners["selector"], "parents")
    with blamed_on(owners["variation"], "to vary parents"):
        offspring = jax.eval_shape(a.variation.vary, key, parents)
    expect_shape(offspring, (batch, genotype_size), owners["variation"], "offspring")
    return failures


def trace_evaluation(components: Any, owners: Mapping[str, str], batch: int, task_owners: Mapping[str, str]):
    """``trace_iteration``, by its 0.2 name (it traces a whole iteration, not only the
    evaluation), with a warning (aurora_core.deprecation.OLD_FORMS)."""
    from aurora_core.deprecation import deprecated

    deprecated("trace_evaluation")
    return trace_iteration(components, owners, batch, task_owners)

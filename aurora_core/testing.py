"""The conformance kit: checks a plugin's own tests call on its components.

Each ``check_<kind>`` runs the component on small real arrays, jitted as the engine
runs it, and raises ``ContractError`` with what is wrong.
They check what the engine relies on: the protocol's members, shapes and dtypes,
finite values, determinism, and for a container the bookkeeping the selector and the
run directory read. The built-in plugins' tests use them too:

    from aurora_core.testing import check_task

    def test_my_task_conforms(rollout):
        check_task(MyTask(), rollout)
"""

from __future__ import annotations

from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from aurora_core.assembly import contracts
from aurora_core.errors import ContractError
from aurora_core.protocols import Growable, SizeControlled, Summarised
from aurora_core.records import REJECTED, Evaluation, Population, Rollout

__all__ = [
    "check_container",
    "check_controller",
    "check_descriptor",
    "check_encoder",
    "check_selector",
    "check_simulator",
    "check_task",
    "check_variation",
    "example_evaluation",
]


def _name(component: Any) -> str:
    return f"{type(component).__name__}"


def _require(condition: Any, owner: str, message: str) -> None:
    if not bool(condition):
        raise ContractError(f"{owner}: {message}")


def _finite_where(values: jax.Array, valid: jax.Array) -> bool:
    rows = np.asarray(valid).astype(bool)
    return bool(np.isfinite(np.asarray(values)[rows]).all())


def _same(first: Any, second: Any) -> bool:
    pairs = zip(jax.tree.leaves(first), jax.tree.leaves(second), strict=True)
    return jax.tree.structure(first) == jax.tree.structure(second) and all(
        np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True) for a, b in pairs
    )


def check_controller(controller: Any, batch: int = 4, seed: int = 0) -> None:
    """Genotypes [B, G] in [0, 1] decode to parameters whose actions are finite [output_size]."""
    owner = f"controller {_name(controller)}"
    contracts.check_members(controller, "controller", owner)
    genotypes = jax.random.uniform(jax.random.PRNGKey(seed), (batch, controller.genotype_size))
    params = jax.jit(controller.decode)(genotypes)
    inputs = jnp.zeros((batch, controller.input_size))
    actions = jax.jit(jax.vmap(controller.act, in_axes=(0, 0, None)))(params, inputs, jnp.float32(0.0))
    contracts.expect_shape(actions, (batch, controller.output_size), owner, "actions")
    _require(np.isfinite(np.asarray(actions)).all(), owner, "actions are not finite")
    _require(_same(params, jax.jit(controller.decode)(genotypes)), owner, "decode is not deterministic")


def check_simulator(simulator: Any, controller: Any, genotypes: jax.Array) -> Rollout:
    """A jitted rollout of ``genotypes`` [B, G]: record shapes, finite valid rows, and the
    same record twice. Returns the rollout, for ``check_task``."""
    owner = f"simulator {_name(simulator)}"
    contracts.check_members(simulator, "simulator", owner)
    _require(
        (controller.input_size, controller.output_size) == (simulator.controller_input_size, simulator.action_size),
        owner,
        f"takes {simulator.controller_input_size} inputs and {simulator.action_size} actions, "
        f"the controller gives {controller.input_size} and {controller.output_size}",
    )
    scale = np.asarray(contracts.check_action_scale(simulator, owner))
    batch = genotypes.shape[0]
    inputs = jax.random.normal(jax.random.PRNGKey(1), (batch, controller.input_size))
    actions = jax.jit(jax.vmap(controller.act, in_axes=(0, 0, None)))(
        controller.decode(genotypes), inputs, jnp.float32(0.0)
    )
    _require(
        np.all(np.abs(np.asarray(actions)) <= scale * (1 + 1e-6)),
        owner,
        f"the controller's actions exceed action_scale {simulator.action_scale}; size the "
        "controller from the simulator (its output_scale is the simulator's action_scale)",
    )
    roll_out = jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))
    rollout = jax.block_until_ready(roll_out(genotypes))
    _require(isinstance(rollout, Rollout), owner, f"returns {type(rollout).__name__}, not a Rollout")
    contracts.expect_shape(
        rollout.observation, (batch, *simulator.observation_shape), owner, "observations", ": [B, *observation_shape]"
    )
    contracts.expect_shape(rollout.valid, (batch,), owner, "a valid flag")
    _require(rollout.valid.dtype == jnp.bool_, owner, f"valid is {rollout.valid.dtype}, not bool")
    contracts.check_extras(rollout, simulator.extras, batch, owner)
    _require(
        _finite_where(rollout.observation, rollout.valid), owner, "observation is not finite on a rollout flagged valid"
    )
    for name, values in rollout.extras.items():
        if jnp.issubdtype(values.dtype, jnp.floating):
            _require(
                _finite_where(values, rollout.valid),
                owner,
                f"the extra {name!r} is not finite on a rollout flagged valid",
            )
    _require(_same(rollout, roll_out(genotypes)), owner, "the same genotypes gave another record")
    return rollout


def check_task(task: Any, rollout: Rollout, registered_name: str | None = None) -> tuple[jax.Array, jax.Array]:
    """Declarations, then ``evaluate`` on a real rollout: fitness [B] and descriptor
    [B, k] (k = len(descriptor_low)), finite on valid rows, jitted equal to eager."""
    owner = f"task {getattr(task, 'name', _name(task))!r}"
    contracts.check_members(task, "task", owner)
    contracts.check_task_declaration(task, registered_name or task.name, owner)
    batch = rollout.valid.shape[0]
    fitness, descriptor = jax.jit(task.evaluate)(rollout)
    contracts.check_task_output(task, fitness, descriptor, batch, owner)
    for what, values in (("fitness", fitness), ("task descriptor", descriptor)):
        _require(jnp.issubdtype(values.dtype, jnp.floating), owner, f"its {what} is {values.dtype}, not a float")
        _require(_finite_where(values, rollout.valid), owner, f"its {what} is not finite on a valid rollout")
    eager = task.evaluate(rollout)
    _require(
        all(np.allclose(a, b, atol=1e-5, equal_nan=True) for a, b in zip(eager, (fitness, descriptor), strict=True)),
        owner,
        "evaluate gives other values under jit than eagerly",
    )
    if isinstance(task, Summarised):
        summaries = task.summaries(np.asarray(descriptor), np.asarray(fitness))
        _require(
            all(
                isinstance(k, str) and isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v)
                for k, v in summaries.items()
            ),
            owner,
            f"summaries must map names to finite numbers, got {summaries!r}",
        )
    return fitness, descriptor


def check_encoder(encoder: Any, observations: jax.Array, valid: jax.Array | None = None, seed: int = 0) -> None:
    """init, encode [B, latent_dim], train (a finite loss, a state of the same
    structure) and encode again; ``observations`` is [B, T, S]."""
    owner = f"encoder {_name(encoder)}"
    contracts.check_members(encoder, "encoder", owner)
    batch = observations.shape[0]
    valid = jnp.ones(batch, bool) if valid is None else valid
    init_key, train_key = jax.random.split(jax.random.PRNGKey(seed))
    state = encoder.init(init_key, tuple(observations.shape[1:]))
    encode = jax.jit(encoder.encode)
    codes = encode(state, observations)
    shape_note = f": [B, latent_dim] with latent_dim = {encoder.latent_dim}"
    contracts.expect_shape(codes, (batch, encoder.latent_dim), owner, "latent codes", shape_note)
    _require(np.isfinite(np.asarray(codes)).all(), owner, "latent codes are not finite")
    contracts.check_training(encoder, tuple(observations.shape[1:]), owner, batch)
    trained, loss = encoder.train(state, observations, valid, train_key)
    codes = encode(trained, observations)
    contracts.expect_shape(codes, (batch, encoder.latent_dim), owner, "latent codes after training", shape_note)
    _require(np.isfinite(np.asarray(codes)).all(), owner, "latent codes after training are not finite")
    _require(_same(codes, encode(trained, observations)), owner, "encode is not deterministic")


def example_evaluation(
    batch: int = 32, samples: int = 5, streams: int = 3, seed: int = 0, descriptor_size: int = 2
) -> Evaluation:
    """A random Evaluation of one task ``"example"`` whose descriptors (and features)
    are uniform in [0, 1]^descriptor_size, a quarter of it invalid."""
    keys = jax.random.split(jax.random.PRNGKey(seed), 3)
    descriptor = jax.random.uniform(keys[0], (batch, descriptor_size))
    return Evaluation(
        observation=jax.random.normal(keys[1], (batch, samples, streams)),
        task_fitness={"example": jax.random.normal(keys[2], (batch,))},
        task_descriptor={"example": descriptor},
        valid=jnp.arange(batch) % 4 != 3,
        features=descriptor,
    )


def check_descriptor(descriptor: Any, evaluation: Evaluation, encoder_state: Any = None) -> jax.Array:
    """``describe`` gives finite features [B, dimension] on the valid rows."""
    owner = f"descriptor {_name(descriptor)}"
    contracts.check_members(descriptor, "descriptor", owner)
    _require(isinstance(descriptor.standardised, bool), owner, "standardised must be a bool")
    features = jax.jit(descriptor.describe)(evaluation, encoder_state)
    batch = evaluation.valid.shape[0]
    contracts.expect_shape(
        features,
        (batch, descriptor.dimension),
        owner,
        "features",
        f": [B, dimension] with dimension = {descriptor.dimension}",
    )
    _require(_finite_where(features, evaluation.valid), owner, "features are not finite on valid rows")
    return features


def check_container(
    container: Any, genotype_size: int = 6, batch: int = 32, seed: int = 0, descriptor_size: int = 2
) -> Any:
    """init and add (only valid candidates enter; AddInfo and the population agree),
    rebuild (no new members), then the optional protocols: size control (calibrate,
    control_size, threshold) and growth (members kept), on descriptors uniform in
    [0, 1]^descriptor_size. Returns the state."""
    owner = f"container {_name(container)}"
    contracts.check_members(container, "container", owner)
    # A plugin's own error (a grid laid for another dimension) is a contract failure naming it.
    with contracts.blamed_on(owner, "in the container check"):
        evaluation = example_evaluation(batch, seed=seed, descriptor_size=descriptor_size)
        descriptors = evaluation.cached_features
        genotypes = jax.random.uniform(jax.random.PRNGKey(seed + 1), (batch, genotype_size))
        fitness = evaluation.task_fitness["example"]
        state = container.init(genotype_size, descriptors.shape[1], evaluation, 4 * batch)
        population_of, add_to, rebuild = container.population, container.add, container.rebuild
        population = population_of(state)
        contracts.check_population(population, genotype_size, descriptors.shape[1], owner)
        _require(int(population.size) == 0, owner, f"starts with {int(population.size)} members")
        controlled = container if isinstance(container, SizeControlled) else None
        if controlled is not None:
            state = jax.jit(controlled.calibrate)(state, descriptors, evaluation.valid)
            threshold = float(controlled.threshold(state))
            _require(np.isfinite(threshold) and threshold > 0, owner, f"calibrate set the threshold to {threshold}")
        add = jax.jit(add_to)
        state, info = add(state, genotypes, descriptors, fitness, evaluation)
        contracts.check_add_info(info, batch, owner)
        population = population_of(state)
        size = int(population.size)
        _require(
            1 <= size <= int(evaluation.valid.sum()),
            owner,
            f"holds {size} members after adding {int(evaluation.valid.sum())} valid candidates",
        )
        _require(int(info.added) == size, owner, f"reports {int(info.added)} added but holds {size}")
        status = np.asarray(info.status)
        _require(
            (status[~np.asarray(evaluation.valid)] == REJECTED).all(),
            owner,
            "reports an invalid candidate as added or replacing",
        )
        members = np.asarray(population.genotypes)[np.asarray(population.occupied)]
        valid_genotypes = np.asarray(genotypes)[np.asarray(evaluation.valid)]
        _require(
            all((valid_genotypes == row).all(1).any() for row in members),
            owner,
            "holds a genotype that was not a valid candidate",
        )
        invalid = evaluation.replace(valid=jnp.zeros_like(evaluation.valid))
        _, refused = add(state, genotypes, descriptors + 100.0, fitness, invalid)
        _require(int(refused.added) + int(refused.replaced) == 0, owner, "took in candidates flagged invalid")
        rebuilt = population_of(jax.jit(rebuild)(state, population.descriptors, population.evaluation))
        _require(1 <= int(rebuilt.size) <= size, owner, f"rebuild turned {size} members into {int(rebuilt.size)}")
        if controlled is not None:
            after = jax.jit(controlled.control_size)(state)
            _require(
                jax.tree.structure(after) == jax.tree.structure(state),
                owner,
                "control_size changed the state's structure",
            )
        if isinstance(container, Growable):
            capacity = population.occupied.shape[0]
            grown = population_of(container.grow(state, 2 * capacity))
            _require(
                grown.occupied.shape[0] == 2 * capacity,
                owner,
                f"grow to {2 * capacity} slots gave {grown.occupied.shape[0]}",
            )
            _require(
                int(grown.size) == size
                and np.array_equal(np.asarray(grown.genotypes)[np.asarray(grown.occupied)], members),
                owner,
                "grow lost members",
            )
    return state


def check_selector(selector: Any, population: Population, count: int = 16, seed: int = 0) -> jax.Array:
    """``count`` parents [count, G], each a member of the population, the same for one key."""
    owner = f"selector {_name(selector)}"
    contracts.check_members(selector, "selector", owner)
    select = jax.jit(selector.select, static_argnums=2)
    key = jax.random.PRNGKey(seed)
    parents = select(key, population, count)
    contracts.expect_shape(parents, (count, population.genotypes.shape[1]), owner, "parents")
    members = np.asarray(population.genotypes)[np.asarray(population.occupied)]
    _require(
        all((members == row).all(1).any() for row in np.asarray(parents)),
        owner,
        "drew a parent that is not a member of the container",
    )
    _require(_same(parents, select(key, population, count)), owner, "the same key drew other parents")
    return parents


def check_variation(variation: Any, parents: jax.Array, seed: int = 0) -> jax.Array:
    """Offspring of the parents' shape, in [0, 1], the same for one key."""
    owner = f"variation {_name(variation)}"
    contracts.check_members(variation, "variation", owner)
    vary = jax.jit(variation.vary)
    key = jax.random.PRNGKey(seed)
    offspring = vary(key, parents)
    contracts.expect_shape(offspring, parents.shape, owner, "offspring")
    values = np.asarray(offspring)
    _require(((values >= 0) & (values <= 1)).all(), owner, "offspring leave [0, 1]")
    _require(_same(offspring, vary(key, parents)), owner, "the same key gave other offspring")
    return offspring

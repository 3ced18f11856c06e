"""Where an AURORA iteration's time goes, at a container of 5,000, batch 128, latent 10.

    python benchmarks/iteration.py --out benchmarks/results/iteration.json
    python benchmarks/iteration.py --simulators mujoco --container 1000 --fill-with mujoco   # smaller

Per simulator, each stage jitted alone (median of --repeats after the compiling call):
evaluation (rollout, every task, the AE features); selection and mutation; the add
(offspring BDs standardised over the container, then the add); size control; the
container update (a full rebuild, every 10 iterations); each alone also pays for
copying the container in and out, which a run does not. Then the stages fused as the
engine runs them: one chunk of 10 iterations, and the same chunk with the evaluation
replaced by a stored batch (EvaluationFree), whose time is the rest of an iteration
as a run pays it.

Once, since they do not depend on the simulator: an encoder update (retrain,
re-encode, rebuild) from fresh weights, as a run's first, and one after the container
has moved on for --moved iterations, as a later one; the record a run writes every
``log_every`` iterations (coverage, metrics line, archive.npz, TensorBoard,
checkpoint) and the host read between chunks.

The shares of a paper run (15,000 iterations, log every 50) are extrapolated from
these figures: the encoder updates of the run's schedule at the measured update
times, the first at the first one's.

The container is filled with --container random policies evaluated on --fill-with
(their BDs from the fresh encoder), so that filling does not cost a brax run.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
from common import RESULTS, header, peak_rss_mb, timed, write

from aurora_core.algorithm.engine import CONTAINER_UPDATE_EVERY, Engine, RunState  # noqa: E402
from aurora_core.algorithm.evolution import make_record  # noqa: E402
from aurora_core.algorithm.schedule import encoder_update_iterations  # noqa: E402
from aurora_core.assembly.building import Assembly, assemble  # noqa: E402
from aurora_core.assembly.config import RunConfig, resolve_config  # noqa: E402
from aurora_core.host.registry import load_registry  # noqa: E402
from aurora_core.protocols import SizeControlled  # noqa: E402
from aurora_core.runs import checkpoint  # noqa: E402
from aurora_core.runs.runner import Run  # noqa: E402

PAPER_ITERATIONS, PAPER_LOG_EVERY = 15_000, 50


_STORED_BATCH = {}  # the batch EvaluationFree returns, as constants of its program


@dataclass(frozen=True)
class EvaluationFree(Engine):
    """The engine with its evaluation replaced by one stored batch whose features each
    offspring's genes move (so that the add sees new points): a chunk of it costs
    everything an iteration does but the evaluation, fused as in a run."""

    def _evaluate_shard(self, genotypes, encoder_state):
        # The engine may pad a small batch to EVALUATED_ROWS: the stored rows repeat to fit.
        rows = genotypes.shape[0]
        repeated = jax.tree.map(lambda leaf: jnp.resize(leaf, (rows, *leaf.shape[1:])), _STORED_BATCH["batch"])
        evaluation, fitness = repeated
        moved = evaluation.features + genotypes[:, : evaluation.features.shape[1]] - 0.5
        return evaluation.replace(features=moved), fitness


def engine_for(simulator: str, batch: int, container: int, latent: int, registry) -> tuple[Engine, Assembly, RunConfig]:
    config = resolve_config(
        "paper",
        {"components": {"sim": simulator, "descriptor": "ae", "task": "roll"}},
        {"batch_size": batch, "target_size": container, "latent_dim": latent},
    )
    assembly = assemble(config, registry)
    return Engine(assembly.components, batch, CONTAINER_UPDATE_EVERY), assembly, config


def filled(engine: Engine, filler: Engine, size: int) -> RunState:
    """The engine's initial state with ``size`` members: random policies evaluated by
    ``filler`` and added under a near-zero l, which is then restored."""
    state, _ = engine.init(0)
    container = engine.components.container
    threshold = state.archive.threshold
    archive = state.archive.replace(threshold=jnp.float32(1e-6))
    add = jax.jit(
        lambda archive, genotypes, evaluation, fitness: container.add(
            archive,
            genotypes,
            engine.describe_offspring(evaluation, container.population(archive)),
            fitness,
            evaluation,
        )[0]
    )
    key = jax.random.PRNGKey(1)
    while int(archive.size) < size:
        key, genotype_key = jax.random.split(key)
        genotypes = jax.random.uniform(genotype_key, (engine.batch_size, engine.components.controller.genotype_size))
        evaluation, fitness = filler.evaluate(genotypes, state.encoder)
        archive = add(archive, genotypes, evaluation, fitness)
    return state.replace(archive=archive.replace(threshold=threshold))


def stage_times(engine: Engine, state: RunState, repeats: int) -> dict:
    a, population = engine.components, engine.population(state)
    key = jax.random.PRNGKey(2)
    select_vary = jax.jit(
        lambda key, population: a.variation.vary(
            jax.random.split(key)[1], a.selector.select(key, population, engine.batch_size)
        )
    )
    _, select_vary_s, offspring = timed(select_vary, key, population, repeats=repeats)
    _, evaluation_s, (evaluation, fitness) = timed(engine.evaluate, offspring, state.encoder, repeats=repeats)
    add = jax.jit(
        lambda archive, offspring, evaluation, fitness: a.container.add(
            archive,
            offspring,
            engine.describe_offspring(evaluation, a.container.population(archive)),
            fitness,
            evaluation,
        )
    )
    _, add_s, _ = timed(add, state.archive, offspring, evaluation, fitness, repeats=repeats)
    assert isinstance(a.container, SizeControlled)  # the unstructured container, AURORA's
    _, size_control_s, _ = timed(jax.jit(a.container.control_size), state.archive, repeats=repeats)
    _, rebuild_s, _ = timed(jax.jit(engine.rebuild), state.archive, repeats=repeats)
    chunk_compile_s, chunk_s, _ = timed(engine.run_chunk, state, CONTAINER_UPDATE_EVERY, repeats=repeats)
    _STORED_BATCH["batch"] = (evaluation, fitness)
    free = EvaluationFree(engine.components, engine.batch_size, engine.chunk_length)
    _, free_chunk_s, _ = timed(free.run_chunk, state, CONTAINER_UPDATE_EVERY, repeats=repeats)
    return {
        "evaluation_s": round(evaluation_s, 4),
        "selection_mutation_s": round(select_vary_s, 5),
        "add_s": round(add_s, 5),
        "size_control_s": round(size_control_s, 6),
        "rebuild_s": round(rebuild_s, 4),
        "chunk_compile_s": round(chunk_compile_s - chunk_s, 2),
        "chunk_s": round(chunk_s, 3),
        "rest_of_iteration_in_chunk_s": round(free_chunk_s / CONTAINER_UPDATE_EVERY, 5),
    }


def encoder_times(engine: Engine, state: RunState, moved: int) -> tuple[dict, RunState]:
    start = time.perf_counter()
    state, first = engine.update_encoder(state, first=True)
    first_s = time.perf_counter() - start
    for _ in range(moved // CONTAINER_UPDATE_EVERY):
        state, _ = engine.run_chunk(state, CONTAINER_UPDATE_EVERY)
    jax.block_until_ready(state)
    start = time.perf_counter()
    state, later = engine.update_encoder(state, first=False)
    later_s = time.perf_counter() - start
    return {
        "first_update_s": round(first_s, 2),
        "later_update_s": round(later_s, 2),
        "moved_iterations": moved,
        "container_at_later_update": later["archive_size_before_update"],
    }, state


def record_times(
    engine: Engine, assembly: Assembly, config: RunConfig, state: RunState, registry, repeats: int
) -> dict:
    """One record as the runner writes it, with the built-in file reporters, and the
    host read every chunk does."""
    reporters = [registry.create("reporter", name) for name in ("run-directory", "tensorboard")]
    with tempfile.TemporaryDirectory() as directory:
        run = Run(config, assembly, engine, Path(directory), state=state)
        for reporter in reporters:
            reporter.start(run)
        times = []
        for _ in range(repeats + 1):
            run._arrays = None  # each record reads a new population
            start = time.perf_counter()
            record = make_record(
                run.engine, run.current_state, run.arrays(), {"added": 0, "replaced": 0, "invalid": 0}, {}, run.wall_s
            )
            for reporter in reporters:
                reporter.report(record, run)
            checkpoint.save(run.run_dir, state, {"added": 0}, config.to_dict())
            times.append(time.perf_counter() - start)
        for reporter in reporters:
            reporter.finish(run, False)
    chunk_read = timed(lambda s: int(engine.population(s).size), state, repeats=repeats)[1]
    return {"record_s": round(float(np.median(times[1:])), 3), "chunk_host_read_s": round(chunk_read, 5)}


def paper_shares(stages: dict, encoder: dict, records: dict) -> dict:
    updates = len(encoder_update_iterations(PAPER_ITERATIONS))
    parts = {
        "evaluation": PAPER_ITERATIONS * stages["evaluation_s"],
        "rest_of_the_iteration (selection, mutation, add, size control, container update)": PAPER_ITERATIONS
        * stages["rest_of_iteration_in_chunk_s"],
        "encoder updates": encoder["first_update_s"] + (updates - 1) * encoder["later_update_s"],
        "logging, checkpoints and host reads": PAPER_ITERATIONS / PAPER_LOG_EVERY * records["record_s"]
        + PAPER_ITERATIONS / CONTAINER_UPDATE_EVERY * records["chunk_host_read_s"],
    }
    total = sum(parts.values())
    return {
        "encoder_updates": updates,
        "projected_run_h": round(total / 3600, 2),
        "parts_s": {name: round(value) for name, value in parts.items()},
        "shares": {name: round(value / total, 4) for name, value in parts.items()},
        "non_evaluation_share": round(1 - parts["evaluation"] / total, 4),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--simulators", nargs="+", default=["mujoco", "brax"])
    parser.add_argument("--container", type=int, default=5000)
    parser.add_argument("--batch", type=int, default=128)
    parser.add_argument("--latent", type=int, default=10)
    parser.add_argument("--fill-with", default="mujoco")
    parser.add_argument("--moved", type=int, default=50, help="iterations between the two encoder updates")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, default=RESULTS / "iteration.json")
    args = parser.parse_args()
    registry = load_registry()
    results = {**header(), "container": args.container, "batch": args.batch, "latent": args.latent, "simulators": {}}
    filler = engine_for(args.fill_with, args.batch, args.container, args.latent, registry)[0]
    shared: dict | None = None
    for name in args.simulators:
        engine, assembly, config = engine_for(name, args.batch, args.container, args.latent, registry)
        state = filled(engine, filler, args.container)
        stages = stage_times(engine, state, args.repeats)
        stages["container_size"] = int(engine.population(state).size)
        print(name, stages, flush=True)
        if shared is None:  # the encoder and the records cost the same on any simulator
            encoder, moved_state = encoder_times(engine, state, args.moved)
            shared = {
                "encoder": encoder,
                "records": record_times(engine, assembly, config, moved_state, registry, args.repeats),
            }
            print(shared, flush=True)
        results["simulators"][name] = {"stages": stages, "paper_run": paper_shares(stages, **shared)}
        print(name, results["simulators"][name]["paper_run"], flush=True)
    results.update(shared or {}, peak_rss_mb=peak_rss_mb())
    write(args.out, results)


if __name__ == "__main__":
    main()

"""The brax (mjx) and mujoco simulators side by side, in one run: speed and parity.

    python benchmarks/simulators.py --out benchmarks/results/simulators.json

Speed, per simulator and batch: rollouts/s of the raw rollout (controller, physics,
record), of the full evaluation the engine runs (rollout, every task, the AE
descriptor), and of raw stepping of the same MJCF with constant actions; the
evaluation efficiency is full evaluation / raw stepping. Medians of --repeats after
the first (compiling) call.

Parity: one batch of random genotypes on both simulators; the distributions of final
position, height and duty factor, and how far apart each policy ends.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
from common import RESULTS, header, timed, write

from aurora_core.algorithm.engine import Engine  # noqa: E402
from aurora_core.assembly.building import assemble  # noqa: E402
from aurora_core.assembly.config import resolve_config  # noqa: E402
from aurora_core.host.registry import load_registry  # noqa: E402
from aurora_plugins.brax_hexapod.simulator import BraxHexapod, load_system  # noqa: E402
from aurora_plugins.mlp.controller import MLPController  # noqa: E402
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod, load_model, thread_pool  # noqa: E402

SIMULATORS = {"brax": BraxHexapod, "mujoco": MujocoHexapod}


def raw_stepping(name: str, batch: int, repeats: int) -> float:
    """Seconds for a batch of full episodes of physics steps with constant (zero) actions."""
    simulator = SIMULATORS[name]()
    steps = simulator.episode_steps * simulator.substeps
    if name == "mujoco":
        pool = thread_pool(simulator.thread_count)
        model = load_model()
        state = np.tile(simulator.initial_state(), (batch, 1))
        control = np.zeros((batch, steps, model.nu))

        def run(_):
            return pool.runner.rollout([model] * batch, pool.datas, state, control, nstep=steps)[0]

        return timed(run, None, repeats=repeats)[1]
    import importlib

    pipeline = importlib.import_module("brax.mjx.pipeline")
    system = load_system("mjx")
    zeros = jnp.zeros(system.act_size())

    def episode(offset):
        # Each episode starts a micrometre higher than the last: a computation that
        # ignored its batched input would run once and be broadcast by vmap.
        start = system.init_q.at[2].set(simulator.start_height + offset)
        initial = pipeline.init(system, start, jnp.zeros(system.qd_size()))
        return jax.lax.scan(lambda s, _: (pipeline.step(system, s, zeros), None), initial, None, length=steps)[0].q

    run = jax.jit(jax.vmap(episode))
    return timed(run, 1e-6 * jnp.arange(batch), repeats=repeats)[1]


def speed(name: str, batch: int, repeats: int, registry) -> dict:
    controller, simulator = MLPController.sized_for(MujocoHexapod()), SIMULATORS[name]()
    genotypes = jax.random.uniform(jax.random.PRNGKey(batch), (batch, controller.genotype_size))
    rollout = jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))
    compile_s, rollout_s, result = timed(rollout, genotypes, repeats=repeats)

    config = resolve_config(None, {"components": {"sim": name, "descriptor": "ae"}}, {"batch_size": batch})
    assembly = assemble(config, registry)
    engine = Engine(assembly.components, batch, 5)
    encoder = assembly.components.encoder
    assert encoder is not None  # the AE descriptor has one
    encoder_state = encoder.init(jax.random.PRNGKey(0), simulator.observation_shape)
    _, evaluation_s, _ = timed(engine.evaluate, genotypes, encoder_state, repeats=repeats)
    stepping_s = raw_stepping(name, batch, repeats)
    return {
        "simulator": name,
        "batch": batch,
        "compile_s": round(compile_s, 2),
        "rollouts_per_s": round(batch / rollout_s, 1),
        "evaluations_per_s": round(batch / evaluation_s, 1),
        "raw_stepping_rollouts_per_s": round(batch / stepping_s, 1),
        "evaluation_efficiency": round(stepping_s / evaluation_s, 3),
        "valid_fraction": float(np.asarray(result.valid).mean()),
    }


def percentiles(values) -> list[float]:
    return [round(float(v), 4) for v in np.percentile(np.asarray(values), [10, 50, 90])]


def parity(batch: int) -> dict:
    controller = MLPController.sized_for(MujocoHexapod())
    genotypes = jax.random.uniform(jax.random.PRNGKey(7), (batch, controller.genotype_size))
    rollouts, summary = {}, {}
    for name, simulator_class in SIMULATORS.items():
        simulator = simulator_class()
        rollout = jax.jit(lambda g, s=simulator: s.rollout(controller, controller.decode(g)))(genotypes)
        rollouts[name] = rollout
        final = np.asarray(rollout.extras["torso_position"][:, -1])
        summary[name] = {
            "final_x_p10_p50_p90": percentiles(final[:, 0]),
            "final_y_p10_p50_p90": percentiles(final[:, 1]),
            "distance_p10_p50_p90": percentiles(np.linalg.norm(final[:, :2], axis=1)),
            "final_height_p10_p50_p90": percentiles(final[:, 2]),
            "duty_factor_p10_p50_p90": percentiles(np.asarray(rollout.extras["foot_contact"]).mean(1)),
            "valid_fraction": float(np.asarray(rollouts[name].valid).mean()),
        }
    a, b = (np.asarray(rollouts[n].extras["torso_position"][:, -1]) for n in SIMULATORS)
    summary["per_policy_final_xy_gap_p50_p90"] = percentiles(np.linalg.norm(a[:, :2] - b[:, :2], axis=1))
    summary["per_policy_final_height_gap_p50_p90"] = percentiles(np.abs(a[:, 2] - b[:, 2]))
    summary["batch"] = batch
    return summary


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--simulators", nargs="+", choices=list(SIMULATORS), default=list(SIMULATORS))
    parser.add_argument("--batches", nargs="+", type=int, default=[128, 512])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--parity-batch", type=int, default=128, help="random genotypes on both simulators")
    parser.add_argument("--out", type=Path, default=RESULTS / "simulators.json")
    args = parser.parse_args()
    registry = load_registry()
    results = {**header(), "speed": []}
    for batch in args.batches:
        for name in args.simulators:
            results["speed"].append(speed(name, batch, args.repeats, registry))
            print(json.dumps(results["speed"][-1]), flush=True)
    if set(args.simulators) == set(SIMULATORS):
        results["parity"] = parity(args.parity_batch)
        print(json.dumps(results["parity"]), flush=True)
    write(args.out, results)


if __name__ == "__main__":
    main()

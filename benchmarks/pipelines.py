"""Compare the Brax pipelines on the pexod hexapod: speed and fidelity, JSON out.

    python benchmarks/pipelines.py --out benchmarks/results/pipelines.json

Speed: random MLP policies, full 3 s episodes, rollouts per second after compilation
(median of --repeats), and the compile time of the first call, per batch size.
Fidelity: does a hand-written tripod gait walk forward, does the standing robot stay
up on six feet, and does the torso sink into the floor.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aurora_plugins.brax_hexapod.simulator import PIPELINES, BraxHexapod  # noqa: E402
from aurora_plugins.mlp.controller import MLPController  # noqa: E402
from tests.plugins.hexapod.gaits import StandStill, TripodGait  # noqa: E402


def speed(pipeline: str, batch: int, repeats: int) -> dict:
    simulator, controller = BraxHexapod(pipeline=pipeline), MLPController.sized_for(BraxHexapod())
    rollout = jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))
    genotypes = jax.random.uniform(jax.random.PRNGKey(batch), (batch, controller.genotype_size))
    start = time.perf_counter()
    result = jax.block_until_ready(rollout(genotypes))
    compile_s = time.perf_counter() - start
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        jax.block_until_ready(rollout(genotypes))
        times.append(time.perf_counter() - start)
    seconds = statistics.median(times)
    return {
        "pipeline": pipeline,
        "batch": batch,
        "compile_s": round(compile_s, 2),
        "batch_s": round(seconds, 3),
        "rollouts_per_s": round(batch / seconds, 1),
        "control_steps_per_s": round(batch * simulator.episode_steps / seconds),
        "valid_fraction": float(np.asarray(result.valid).mean()),
    }


def fidelity(pipeline: str) -> dict:
    simulator = BraxHexapod(pipeline=pipeline)
    stand = jax.jit(lambda p: simulator.rollout(StandStill(), p))(jnp.zeros(1))
    walk = jax.jit(lambda p: simulator.rollout(TripodGait(), p))(jnp.zeros(1))
    return {
        "pipeline": pipeline,
        "stand_valid": bool(stand.valid[0]),
        "stand_min_torso_z": round(float(jnp.nanmin(stand.extras["torso_position"][0, :, 2])), 4),
        "stand_foot_contact": round(float(stand.extras["foot_contact"][0].mean()), 3),
        "tripod_valid": bool(walk.valid[0]),
        "tripod_forward_m": round(float(walk.extras["torso_position"][0, -1, 0]), 3),
        "tripod_min_torso_z": round(float(jnp.nanmin(walk.extras["torso_position"][0, :, 2])), 4),
        "tripod_duty_factor": [round(float(d), 2) for d in walk.extras["foot_contact"][0].mean(0)],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--pipelines", nargs="+", default=list(PIPELINES))
    parser.add_argument("--batches", nargs="+", type=int, default=[1, 32, 128, 512])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/pipelines.json")
    args = parser.parse_args()
    results = {
        "machine": f"{platform.node()} {platform.machine()} {jax.device_count()} x {jax.devices()[0].platform}",
        "cpus": __import__("os").cpu_count(),
        "date": time.strftime("%Y-%m-%d"),
        "jax": jax.__version__,
        "fidelity": [],
        "speed": [],
    }
    for pipeline in args.pipelines:
        results["fidelity"].append(fidelity(pipeline))
        print(json.dumps(results["fidelity"][-1]), flush=True)
        for batch in args.batches:
            results["speed"].append(speed(pipeline, batch, args.repeats))
            print(json.dumps(results["speed"][-1]), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()

"""How diverse are random MLP policies, per weight range? And how far do they get?

    python benchmarks/behaviours.py --out benchmarks/results/behaviours.json

For each weight range, roll out --count random genotypes and report the coverage of
each task's grid, the spread of final positions (which sets the navigation bounds),
and the fraction of valid rollouts.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import jax
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aurora_core.algorithm.metrics import coverage  # noqa: E402
from aurora_plugins.brax_hexapod.simulator import BraxHexapod  # noqa: E402
from aurora_plugins.mlp.controller import MLPController  # noqa: E402
from aurora_tasks.forw import ForwardTask  # noqa: E402
from aurora_tasks.nav import NavigationTask  # noqa: E402
from aurora_tasks.roll import HalfRollTask  # noqa: E402


def study(weight: float, count: int, batch: int) -> dict:
    controller, simulator = MLPController.sized_for(BraxHexapod(), weight_min=-weight, weight_max=weight), BraxHexapod()
    tasks = (NavigationTask(), ForwardTask(), HalfRollTask())
    rollout = jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))
    results = {task.name: ([], []) for task in tasks}
    valid, distance = [], []
    for start in range(0, count, batch):
        genotypes = jax.random.uniform(jax.random.PRNGKey(start), (batch, controller.genotype_size))
        record = rollout(genotypes)
        for task in tasks:
            fitness, descriptor = task.evaluate(record)
            results[task.name][0].append(np.asarray(fitness))
            results[task.name][1].append(np.asarray(descriptor))
        valid.append(np.asarray(record.valid))
        distance.append(np.linalg.norm(np.asarray(record.extras["torso_position"][:, -1, :2]), axis=1))
    valid, distance = np.concatenate(valid), np.concatenate(distance)
    summary = {
        "weight_range": [-weight, weight],
        "policies": int(len(valid)),
        "valid_fraction": round(float(valid.mean()), 3),
        "final_distance_m": {f"p{q}": round(float(np.percentile(distance, q)), 3) for q in (50, 90, 99, 100)},
    }
    for task in tasks:
        fitness = np.concatenate(results[task.name][0])[valid]
        descriptor = np.concatenate(results[task.name][1])[valid]
        summary[f"coverage/{task.name}"] = coverage(
            descriptor, fitness, task.descriptor_low, task.descriptor_high, task.grid_shape
        )
        summary[f"best_fitness/{task.name}"] = round(float(fitness.max()), 3)
    return summary


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--weights", nargs="+", type=float, default=[1.0, 2.0, 5.0, 10.0])
    parser.add_argument("--count", type=int, default=512)
    parser.add_argument("--batch", type=int, default=128)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/behaviours.json")
    args = parser.parse_args()
    results = {"date": time.strftime("%Y-%m-%d"), "jax": jax.__version__, "studies": []}
    for weight in args.weights:
        results["studies"].append(study(weight, args.count, args.batch))
        print(json.dumps(results["studies"][-1]), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()

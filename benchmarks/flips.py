"""How easily random policies flip onto their back, by the controller's output range.

    python benchmarks/flips.py --out benchmarks/results/flips.json

Random MLP genotypes (weights in the default [-5, 5]) on the mujoco simulator, for
output scales from the default +-pi/2 down to the original's open-loop amplitudes
(pi/4 knee, pi/8 hip). For each: the share of policies that end on their back (roll
fitness above -0.5), the roll cells they fill, and every task's total coverage.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import jax
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aurora_core.algorithm import metrics  # noqa: E402
from aurora_plugins.mlp.controller import MLPController  # noqa: E402
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod  # noqa: E402
from aurora_tasks.forw import ForwardTask  # noqa: E402
from aurora_tasks.nav import NavigationTask  # noqa: E402
from aurora_tasks.roll import HalfRollTask  # noqa: E402

SCALES = {"pi/2 (default)": np.pi / 2, "pi/4 (original knee)": np.pi / 4, "pi/8 (original hip)": np.pi / 8}


def study(scale: float, count: int, seed: int) -> dict:
    controller, simulator = (
        dataclasses.replace(MLPController.sized_for(MujocoHexapod()), output_scale=float(scale)),
        MujocoHexapod(),
    )
    genotypes = jax.random.uniform(jax.random.PRNGKey(seed), (count, controller.genotype_size))
    rollout = jax.jit(lambda g: simulator.rollout(controller, controller.decode(g)))(genotypes)
    result = {}
    for task in (NavigationTask(), ForwardTask(), HalfRollTask()):
        fitness, bd = (np.asarray(x) for x in task.evaluate(rollout))
        result[f"{task.name}_cells"] = metrics.coverage(
            bd, fitness, task.descriptor_low, task.descriptor_high, task.grid_shape
        )
        if task.name == "roll":
            on_back = fitness > -0.5
            result["on_back_fraction"] = round(float(on_back.mean()), 4)
            result["on_back_cells"] = metrics.coverage(
                bd, fitness, task.descriptor_low, task.descriptor_high, task.grid_shape, -0.5
            )
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--count", type=int, default=1024)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks/results/flips.json")
    args = parser.parse_args()
    results = {"date": time.strftime("%Y-%m-%d"), "count": args.count, "simulator": "mujoco", "runs": []}
    for label, scale in SCALES.items():
        results["runs"].append({"output_scale": label, **study(scale, args.count, seed=11)})
        print(json.dumps(results["runs"][-1]), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()

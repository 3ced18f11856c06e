"""Summarise quick-preset runs: container size against target, and every task's coverage.

    python benchmarks/quick_preset.py runs/q-mujoco-* --out benchmarks/results/quick_preset.json

For each run directory: the final container size and its distance to the target, the
smallest and largest size right after an encoder update, the coverage of every task's
grid (the cross-task projection: each policy is scored by every task), the half-rolls
(policies whose roll fitness is above -0.5, i.e. pitch within 0.5 rad of -pi/2) and
the cells they fill, the best fitness per task, and the wall time from the run's log
(``/usr/bin/time -f "%e s %M KB"``) when there is one.
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aurora_core.algorithm import metrics  # noqa: E402
from aurora_core.host.registry import load_registry  # noqa: E402
from aurora_core.runs import rundir  # noqa: E402

HALF_ROLL_FITNESS = -0.5
# Minimum performances at which the run's own task is read (the paper's figure 2):
# nav and roll fitness lie in [-pi, 0], forw is the final x in metres.
THRESHOLDS = {
    "nav": [-np.inf, -1.0, -0.5, -0.2, -0.1, -0.05],
    "forw": [-np.inf, 0.0, 0.1, 0.2, 0.3, 0.4],
    "roll": [-np.inf, -2.0, -1.0, -0.5, -0.2, -0.1],
}


def finished(run_dir: Path) -> bool:
    """A run whose metrics reached its configured iterations."""
    if not (run_dir / "metrics.jsonl").exists():
        return False
    records = rundir.read_metrics(run_dir)
    return bool(records) and records[-1]["iteration"] == rundir.read_config(run_dir)["iterations"]


def summarise(run_dir: Path, tasks: dict) -> dict:
    config = rundir.read_config(run_dir)
    archive = rundir.read_archive(run_dir)
    records = rundir.read_metrics(run_dir)
    target = config["target_size_resolved"]
    size = len(archive["fitness"])
    after_updates = [r["archive_size"] for r in records if "encoder_loss" in r]
    summary = {
        "run": run_dir.name,
        "sim": config["components"]["sim"]["name"],
        "task": config["components"]["task"]["name"],
        "descriptor": config["components"]["descriptor"]["name"],
        "seed": config["seed"],
        "iterations": records[-1]["iteration"],
        "target": target,
        "size": size,
        "size_error": round(size / target - 1, 3),
        "size_after_updates": after_updates,
        "coverage": {},
        "best_fitness": {},
    }
    for name, task in tasks.items():
        bd, fitness = archive[f"task_bd/{name}"], archive[f"task_fitness/{name}"]
        summary["coverage"][name] = metrics.coverage(
            bd, fitness, task.descriptor_low, task.descriptor_high, task.grid_shape
        )
        summary["best_fitness"][name] = round(float(fitness.max()), 4)
    own = tasks[summary["task"]]
    summary["own_task_curve"] = {
        str(t): metrics.coverage(
            archive[f"task_bd/{own.name}"],
            archive[f"task_fitness/{own.name}"],
            own.descriptor_low,
            own.descriptor_high,
            own.grid_shape,
            t,
        )
        for t in THRESHOLDS[own.name]
    }
    roll = tasks["roll"]
    on_back = archive["task_fitness/roll"] > HALF_ROLL_FITNESS
    summary["half_rolls"] = int(on_back.sum())
    summary["half_roll_cells"] = metrics.coverage(
        archive["task_bd/roll"],
        archive["task_fitness/roll"],
        roll.descriptor_low,
        roll.descriptor_high,
        roll.grid_shape,
        HALF_ROLL_FITNESS,
    )
    log = run_dir.with_name(run_dir.name + ".log")
    if log.exists():
        timing = re.search(r"^([\d.]+) s (\d+) KB$", log.read_text(), re.MULTILINE)
        if timing:
            summary["wall_s"] = float(timing.group(1))
            summary["peak_rss_mb"] = round(int(timing.group(2)) / 1024)
    return summary


def variant_name(task: str, descriptor: str) -> str:
    return {"ae": "AURORA", "mes": "MeS", "hc": f"HC-{task}"}.get(descriptor, descriptor)


def markdown(runs: list[dict]) -> str:
    """Medians over seeds per (task, descriptor), then every run."""
    groups = defaultdict(list)
    for run in runs:
        groups[(run["task"], run["descriptor"])].append(run)
    lines = [
        "| run's task | variant | seeds | final size (target) | nav cells | forw cells | roll cells "
        "| half-rolls | half-roll cells |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    med = statistics.median
    for (task, descriptor), members in sorted(groups.items()):
        variant = variant_name(task, descriptor)
        sizes = ", ".join(str(m["size"]) for m in members)
        lines.append(
            f"| {task} | {variant} | {len(members)} | {sizes} ({members[0]['target']}) | "
            + " | ".join(f"{med([m['coverage'][t] for m in members]):g}" for t in ("nav", "forw", "roll"))
            + f" | {med([m['half_rolls'] for m in members]):g} | {med([m['half_roll_cells'] for m in members]):g} |"
        )
    for task in sorted({t for t, _ in groups}):
        heads = ["none" if t == -np.inf else f"{t:g}" for t in THRESHOLDS[task]]
        lines += [
            "",
            f"| {task}: variant | " + " | ".join(f"f > {h}" for h in heads) + " |",
            "|---|" + "---|" * len(heads),
        ]
        for (group_task, descriptor), members in sorted(groups.items()):
            if group_task != task:
                continue
            variant = variant_name(task, descriptor)
            cells = [med([m["own_task_curve"][str(t)] for m in members]) for t in THRESHOLDS[task]]
            lines.append(f"| {variant} | " + " | ".join(f"{c:g}" for c in cells) + " |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    registry = load_registry()
    tasks = {name: registry.create("task", name) for name in registry.names("task")}
    runs = []
    for path in sorted(p for p in args.runs if p.is_dir()):
        if finished(path):
            runs.append(summarise(path, tasks))
        else:
            print(f"skipped {path}: not a finished run", file=sys.stderr)
    print(markdown(runs))
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(runs, indent=2))


if __name__ == "__main__":
    main()

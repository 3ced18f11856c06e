"""Where each claim's curves would stand at larger budgets, if they kept their trend.

    python benchmarks/trends.py STUDY --out benchmarks/results/trends-STUDY.json

For every container that a claim compares (aurora_studies.claims), the median
curve of its quantity over the second half of the study's budget is fitted with
value = a + b ln(evaluations), and read at the long study's budget (64,256 evaluations
a run) and at the paper's (1,920,256). It is an extrapolation, and
docs/studies/long-original.md says so: coverage saturates at the target size and
half-roll counts are bounded by the container, so a log trend is a guess to be checked
against the longer study, not a result.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aurora_core.host.registry import load_registry  # noqa: E402
from aurora_studies import claims  # noqa: E402
from aurora_studies.model import find_runs  # noqa: E402

BUDGETS = {"long": 2 * 128 + 500 * 128, "paper": 2 * 128 + 15_000 * 128}


def log_trend(curve: claims.Curve) -> tuple[float, float]:
    """(a, b) of value = a + b ln(evaluations) over the curve's second half."""
    half = curve.evaluations >= curve.evaluations[-1] / 2
    b, a = np.polyfit(np.log(curve.evaluations[half]), curve.median[half], 1)
    return float(a), float(b)


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("study", type=Path)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    runs = find_runs(args.study, load_registry())
    rows = []
    for panel in claims.comparisons(runs):
        for container in panel.containers:
            curve = claims.container_curve(runs, container, panel.quantity)
            if curve is None or len(curve.evaluations) < 4:
                continue
            a, b = log_trend(curve)
            rows.append(
                {
                    "claims": list(panel.claims),
                    "panel": panel.title,
                    "quantity": panel.quantity,
                    "container": container,
                    "at": int(curve.evaluations[-1]),
                    "value": float(curve.median[-1]),
                    "slope_per_e_fold": round(b, 2),
                    **{f"trend_{name}": round(a + b * np.log(budget), 1) for name, budget in BUDGETS.items()},
                }
            )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"study": str(args.study), "budgets": BUDGETS, "rows": rows}, indent=1) + "\n")
    print("| claim | panel | container | at the study's end | slope per e-fold | trend at 64,256 | at 1.92 M |")
    print("|---|---|---|---|---|---|---|")
    for row in rows:
        print(
            f"| {' & '.join(map(str, row['claims']))} | {row['panel']} | {row['container']} | "
            f"{row['value']:g} ({row['at']:,}) | {row['slope_per_e_fold']:g} | {row['trend_long']:g} | "
            f"{row['trend_paper']:g} |"
        )


if __name__ == "__main__":
    main()

"""The README's main job per simulator, twice on one fresh compilation cache: wall time,
peak memory, and where the time goes.

    python benchmarks/quick_run.py --out benchmarks/results/quick_run.json

Each run is ``aurora run --sim S --descriptor ae --task roll`` (quick preset) in its own
process, one after the other, with AURORA_COMPILATION_CACHE set to a new directory
per simulator, so the first run of each fills the cache and the second reads it.
From the run's metrics.jsonl: the time to the initial population's record (the
rollout's compilation included), to the first chunk's record (the chunk's), the
encoder updates (each update's record less the chunk's usual time), and the rest.
Peak memory is the run process's maximum resident set.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from common import RESULTS, aurora_command, header, write


def timed_run(simulator: str, run_dir: Path, cache: Path, extra: list[str]) -> dict:
    command = aurora_command(
        *("run", "--sim", simulator, "--descriptor", "ae", "--task", "roll", "--out", str(run_dir), *extra)
    )
    start = time.perf_counter()
    child = subprocess.Popen(
        command,
        env={**os.environ, "AURORA_COMPILATION_CACHE": str(cache)},
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{child.communicate()[1].decode()[-2000:]}")
    records = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
    elapsed = [record["elapsed_s"] for record in records]
    steps = [later - earlier for earlier, later in zip(elapsed[1:], elapsed[2:], strict=False)]
    updates = [i for i, record in enumerate(records) if "encoder_loss" in record]
    usual = statistics.median(step for i, step in enumerate(steps, start=2) if i not in updates)
    return {
        "wall_s": round(wall, 1),
        "peak_rss_mb": round(usage.ru_maxrss / 1024),
        "initial_population_s": round(elapsed[0], 1),
        "first_chunk_s": round(elapsed[1] - elapsed[0], 1),
        "usual_chunk_s": round(usual, 2),
        "encoder_updates_s": [round(elapsed[i] - elapsed[i - 1] - usual, 1) for i in updates],
        "archive_size": records[-1]["archive_size"],
        "coverage_roll": records[-1]["coverage/roll"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--simulators", nargs="+", default=["brax", "mujoco"])
    parser.add_argument("--out", type=Path, default=RESULTS / "quick_run.json")
    parser.add_argument("extra", nargs="*", help="more `aurora run` options, after --")
    args = parser.parse_args()
    results = {**header(), "runs": []}
    with tempfile.TemporaryDirectory() as scratch:
        for simulator in args.simulators:
            cache = Path(scratch) / f"cache-{simulator}"
            for attempt in ("first", "second"):
                run = timed_run(simulator, Path(scratch) / f"{simulator}-{attempt}", cache, args.extra)
                results["runs"].append({"simulator": simulator, "cache": attempt, **run})
                print(results["runs"][-1], flush=True)
    write(args.out, results)


if __name__ == "__main__":
    main()

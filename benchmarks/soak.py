"""A long hexapod run with its memory sampled: does anything grow once the container is full?

    python benchmarks/soak.py [--iterations 1000] [--out DIR]

`aurora run --sim mujoco --task roll --descriptor ae --preset paper` (batch 128, target
5,000) for ``--iterations``, with a checkpoint every 50 iterations, in a process of its
own whose resident memory (VmRSS) is read every 5 s with the iteration it reached. Then,
from its metrics.jsonl: each encoder update's wall time against the number of members it
trained on, and the record-to-record time. Last, the final checkpoint is loaded and
written three times, timed: the cost of one checkpoint of the full container.
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from pathlib import Path

from common import RESULTS, aurora_command, header, write

from aurora_core.runs import checkpoint, rundir

SAMPLE_S = 5.0


def rss_mb(pid: int) -> float | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        return None
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--iterations", type=int, default=1000)
    parser.add_argument("--out", type=Path, default=None, help="the run directory (default: a temporary one)")
    args = parser.parse_args()
    run_dir = args.out or Path(tempfile.mkdtemp(prefix="aurora-soak-")) / "run"
    command = aurora_command(
        *("run", "--sim", "mujoco", "--task", "roll", "--descriptor", "ae", "--preset", "paper"),
        *("--iterations", str(args.iterations), "--target-size", "5000", "--checkpoint-every", "50"),
        *("-o", "sim.threads=1", "--out", str(run_dir)),
    )
    started = time.monotonic()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    samples = []
    while process.poll() is None:
        memory = rss_mb(process.pid)
        records = rundir.read_metrics(run_dir) if run_dir.exists() else []
        size = checkpoint.checkpoint_path(run_dir).stat().st_size if checkpoint.checkpoint_path(run_dir).exists() else 0
        if memory is not None:
            samples.append(
                {
                    "wall_s": round(time.monotonic() - started, 1),
                    "rss_mb": round(memory, 1),
                    "iteration": records[-1]["iteration"] if records else 0,
                    "archive_size": records[-1]["archive_size"] if records else 0,
                    "checkpoint_bytes": size,
                }
            )
        time.sleep(SAMPLE_S)
    stderr = process.communicate()[1]
    if process.returncode != 0:
        raise SystemExit(f"the run failed ({process.returncode}): {stderr[-2000:]}")
    records = rundir.read_metrics(run_dir)
    updates = [
        {
            "iteration": r["iteration"],
            "members": r["archive_size_before_update"],
            "encoder_update_s": r["encoder_update_s"],
        }
        for r in records
        if "encoder_update_s" in r
    ]
    content = checkpoint.load(run_dir)
    saves = []
    with tempfile.TemporaryDirectory() as directory:
        for _ in range(3):
            begun = time.perf_counter()
            checkpoint.save(Path(directory), content.state, content.pending, content.config)
            saves.append(round(time.perf_counter() - begun, 3))
    results = {
        **header(),
        "command": " ".join(command[2:]),
        "wall_s": round(time.monotonic() - started, 1),
        "final": {key: records[-1][key] for key in ("iteration", "archive_size", "coverage/roll", "l")},
        "encoder_updates": updates,
        "checkpoint_save_s": saves,
        "checkpoint_bytes": checkpoint.checkpoint_path(run_dir).stat().st_size,
        "records": [{key: r.get(key) for key in ("iteration", "archive_size", "elapsed_s")} for r in records],
        "samples": samples,
    }
    write(RESULTS / "soak_hexapod.json", results)


if __name__ == "__main__":
    main()

"""What every benchmark script shares: the machine line, timing, and the JSON out."""

from __future__ import annotations

import json
import os
import platform
import resource
import statistics
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def aurora_command(*args: str) -> list[str]:
    """The command line of ``aurora ARGS``, as this environment's python runs it."""
    return [sys.executable, "-m", "aurora_cli.app", *args]


def header() -> dict:
    """The machine, date and versions each results file opens with."""
    import jax

    return {
        "machine": f"{platform.machine()}, {os.cpu_count()} CPUs, {jax.devices()[0].platform}",
        "date": time.strftime("%Y-%m-%d"),
        "jax": jax.__version__,
    }


def timed(function, *args, repeats: int) -> tuple[float, float, Any]:
    """(first call s, median of ``repeats`` later calls s, result); JAX results are waited for."""
    import jax

    start = time.perf_counter()
    result = jax.block_until_ready(function(*args))
    first = time.perf_counter() - start
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        jax.block_until_ready(function(*args))
        times.append(time.perf_counter() - start)
    return first, statistics.median(times) if times else first, result


def peak_rss_mb() -> int:
    """This process's largest resident set so far."""
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)


def write(path: Path, results: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(results, indent=2))
    print(f"wrote {path}", flush=True)

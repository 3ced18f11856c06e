"""Time one batched add into the unstructured container; JSON out.

    python benchmarks/container_add.py --out benchmarks/results/container_add.json
    python benchmarks/container_add.py --capacities 1000 5000 20000 --dimensions 2 10 18 \
        --out benchmarks/results/container_add_scaling.json      # issue 12's scaling table

Goal (issue 4): adding 128 into a container of capacity 10,000 at d = 10 takes at most
20 ms on the 2-core CPU. Memory stays O(B N d): peak RSS is reported per size.
Two scenarios: "novel" candidates (the common case: decided on nearest distances) and
"compete" candidates (near-copies of stored points: each pays for two k-NN searches).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import jax
import jax.numpy as jnp
from common import RESULTS, header, peak_rss_mb, write

from aurora_core.records import Evaluation  # noqa: E402
from aurora_plugins.containers.unstructured import UnstructuredContainer  # noqa: E402


def evaluation(count: int) -> Evaluation:
    return Evaluation(
        jnp.zeros((count, 30, 18)), {"t": jnp.zeros(count)}, {"t": jnp.zeros((count, 2))}, jnp.ones(count, bool)
    )


def measure(capacity: int, batch: int, dimension: int, repeats: int, scenario: str) -> dict:
    container = UnstructuredContainer(target_size=capacity // 2)
    state = container.init(308, dimension, evaluation(1), capacity)
    key = jax.random.PRNGKey(0)
    fill = jax.random.normal(key, (capacity - batch, dimension))
    state = state.replace(
        descriptors=state.descriptors.at[: capacity - batch].set(fill),
        fitness=state.fitness.at[: capacity - batch].set(0.0),
        size=jnp.int32(capacity - batch),
        threshold=jnp.float32(0.3),
    )
    add = jax.jit(container.add)
    if scenario == "novel":  # fresh points: most are accepted or rejected on distance alone
        candidates = jax.random.normal(jax.random.PRNGKey(1), (batch, dimension))
    else:  # "compete": near-copies of stored points, so every candidate runs the k-NN contest
        candidates = fill[:batch] + 1e-3 * jax.random.normal(jax.random.PRNGKey(1), (batch, dimension))
    batch_args = (jnp.zeros((batch, 308)), candidates, jnp.ones(batch), evaluation(batch))
    start = time.perf_counter()
    jax.block_until_ready(add(state, *batch_args))
    compile_s = time.perf_counter() - start
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        jax.block_until_ready(add(state, *batch_args))
        times.append(time.perf_counter() - start)
    return {
        "scenario": scenario,
        "capacity": capacity,
        "batch": batch,
        "d": dimension,
        "compile_s": round(compile_s, 2),
        "add_ms_median": round(1000 * statistics.median(times), 2),
        "add_ms_min": round(1000 * min(times), 2),
        "peak_rss_mb": peak_rss_mb(),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--capacities", nargs="+", type=int, default=[1024, 2048, 5000, 10000])
    parser.add_argument("--batch", type=int, default=128)
    parser.add_argument("--dimensions", nargs="+", type=int, default=[10])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--out", type=Path, default=RESULTS / "container_add.json")
    args = parser.parse_args()
    results = {**header(), "runs": []}
    for scenario in ("novel", "compete"):
        for dimension in args.dimensions:
            for capacity in args.capacities:
                results["runs"].append(measure(capacity, args.batch, dimension, args.repeats, scenario))
                print(json.dumps(results["runs"][-1]), flush=True)
    write(args.out, results)


if __name__ == "__main__":
    main()

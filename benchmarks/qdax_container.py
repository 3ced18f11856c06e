"""QDax's UnstructuredRepertoire on the cases of container_add.py; run in its own venv.

    python -m venv /tmp/qdax-venv
    /tmp/qdax-venv/bin/pip install jax==0.9.2 jaxlib==0.9.2 flax optax
    /tmp/qdax-venv/bin/pip install --no-deps qdax==0.5.0 chex jumanji
    /tmp/qdax-venv/bin/pip install toolz          # chex needs it; --no-deps skipped it
    /tmp/qdax-venv/bin/python benchmarks/qdax_container.py --out benchmarks/results/qdax_container.json

QDax is not a dependency of aurora; this script imports nothing of aurora's but
benchmarks/common.py. Each case
runs in a child process under --memory-gb of address space, so that a case that asks
for too much memory fails alone, with its error, and the machine stays usable. The
repertoire holds capacity - 128 random points (written directly, not added) and one
jitted ``add`` of 128 random candidates is timed, median of --repeats after the first.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import resource
from pathlib import Path

from common import header, peak_rss_mb, timed

GENOTYPE_SIZE = 308  # the hexapod MLP's


def measure(capacity: int, dimension: int, batch: int, repeats: int, memory_gb: float, results) -> None:
    limit = int(memory_gb * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    try:
        results.put(timed_add(capacity, dimension, batch, repeats))
    except Exception as error:  # noqa: BLE001 - the failure is the measurement
        results.put({"failed": f"{type(error).__name__}: {str(error).splitlines()[0][:300]}"})


def timed_add(capacity: int, dimension: int, batch: int, repeats: int) -> dict:
    import jax
    import jax.numpy as jnp

    # QDax is not a dependency: the docstring says how to install it beside aurora.
    from qdax.core.containers.unstructured_repertoire import (  # pyright: ignore[reportMissingImports]
        UnstructuredRepertoire,
    )

    key = jax.random.PRNGKey(0)
    stored = capacity - batch
    fill = jax.random.normal(key, (stored, dimension))
    repertoire = UnstructuredRepertoire(
        genotypes=jnp.zeros((capacity, GENOTYPE_SIZE)),
        fitnesses=jnp.full((capacity, 1), -jnp.inf).at[:stored].set(0.0),
        descriptors=jnp.zeros((capacity, dimension)).at[:stored].set(fill),
        l_value=jnp.full((capacity,), 0.3),
        max_size=capacity,
        extra_scores={},
        keys_extra_scores=(),
    )
    candidates = jax.random.normal(jax.random.PRNGKey(1), (batch, dimension))
    add = jax.jit(lambda r, g, d, f: r.add(g, d, f))
    args = (repertoire, jnp.zeros((batch, GENOTYPE_SIZE)), candidates, jnp.ones(batch))
    first_s, median_s, _ = timed(add, *args, repeats=repeats)
    return {"add_ms_median": round(1000 * median_s, 2), "compile_s": round(first_s, 2), "peak_rss_mb": peak_rss_mb()}


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--capacities", nargs="+", type=int, default=[1000, 2048, 5000, 20000])
    parser.add_argument("--dimensions", nargs="+", type=int, default=[2, 10, 18])
    parser.add_argument("--batch", type=int, default=128)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--memory-gb", type=float, default=12.0)
    parser.add_argument("--timeout-s", type=float, default=300.0)
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "qdax_container.json")
    args = parser.parse_args()
    import qdax  # pyright: ignore[reportMissingImports]

    results = {**header(), "qdax": qdax.__version__, "memory_limit_gb": args.memory_gb, "runs": []}
    context = multiprocessing.get_context("spawn")
    for dimension in args.dimensions:
        for capacity in args.capacities:
            queue = context.Queue()
            child = context.Process(
                target=measure, args=(capacity, dimension, args.batch, args.repeats, args.memory_gb, queue)
            )
            child.start()
            child.join(args.timeout_s)
            if child.is_alive():
                child.kill()
                outcome = {"failed": f"still running after {args.timeout_s:.0f} s"}
            elif not queue.empty():
                outcome = queue.get()
            else:
                outcome = {"failed": f"the process died (exit {child.exitcode}) under {args.memory_gb:g} GB"}
            results["runs"].append({"capacity": capacity, "d": dimension, "batch": args.batch, **outcome})
            print(json.dumps(results["runs"][-1]), flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()

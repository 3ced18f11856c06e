"""What one evaluation program costs: an iteration as three compiled programs on a
host loop (ask, evaluate, tell: aurora since the re-evaluation change) against the
same three fused into one lax.scan chunk (aurora before it, whose brax members did not
replay), per simulator, at the quick preset (AURORA on roll, batch 64) and at a tiny
batch (8, which the new program pads to 64 rows).

    python benchmarks/evaluation_program.py --out benchmarks/results/evaluation_program.json

Per simulator and batch: the median over --repeats chunks of 10 iterations after the
compiling one, from the same filled state, and the compile (first call minus median).
"""

from __future__ import annotations

import argparse
import functools
from dataclasses import dataclass

import jax
from common import RESULTS, header, timed, write

from aurora_core.algorithm.engine import EVALUATED_ROWS, Engine
from aurora_core.assembly.building import assemble
from aurora_core.assembly.config import resolve_config
from aurora_core.host.registry import load_registry

CHUNK = 10


@dataclass(frozen=True)
class FusedEngine(Engine):
    """The engine as it ran before: ask, evaluate (unpadded) and tell in one scan."""

    @functools.partial(jax.jit, static_argnums=(0, 2))
    def fused_chunk(self, state, length):
        def step(state, _):
            state, offspring = self.ask(state)
            evaluation, fitness = self._evaluate_shard(offspring, state.encoder)
            return self.tell(state, offspring, evaluation, fitness)

        return jax.lax.scan(step, state, None, length=length)


def measure(simulator: str, batch: int, repeats: int, registry) -> dict:
    config = resolve_config(
        "quick",
        {
            "components": {"sim": simulator, "descriptor": "ae", "task": "roll"},
            "options": {"sim": {"threads": 1}} if simulator == "mujoco" else {},
        },
        {"batch_size": batch},
    )
    engine = FusedEngine(assemble(config, registry).components, batch, CHUNK)
    state, _ = engine.init(0)
    state = engine.ensure_room(state, CHUNK * (repeats + 2))
    new_first, new_s, _ = timed(engine.run_chunk, state, CHUNK, repeats=repeats)
    old_first, old_s, _ = timed(engine.fused_chunk, state, CHUNK, repeats=repeats)
    return {
        "simulator": simulator,
        "batch": batch,
        "rows_evaluated": max(batch, EVALUATED_ROWS),
        "host_loop_iteration_s": round(new_s / CHUNK, 4),
        "fused_iteration_s": round(old_s / CHUNK, 4),
        "ratio": round(new_s / old_s, 3),
        "host_loop_compile_s": round(new_first - new_s, 2),
        "fused_compile_s": round(old_first - old_s, 2),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--simulators", default="mujoco,brax")
    parser.add_argument("--batches", default="64,8")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", default=str(RESULTS / "evaluation_program.json"))
    args = parser.parse_args()
    registry = load_registry()
    rows = [
        measure(simulator, int(batch), args.repeats, registry)
        for simulator in args.simulators.split(",")
        for batch in args.batches.split(",")
    ]
    for row in rows:
        print(row, flush=True)
    from pathlib import Path

    write(Path(args.out), {**header(), "chunk_iterations": CHUNK, "rows": rows})


if __name__ == "__main__":
    main()

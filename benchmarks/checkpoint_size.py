"""How large a grid container's checkpoint is, with and without the members' observations.

    python benchmarks/checkpoint_size.py [--iterations 10]

HC-nav in MAP-Elites' grid (nav's 50 x 50 cells) on the mujoco hexapod, run through the
Python API for a few iterations; its state is written as `aurora run` writes it
(aurora_core.runs.checkpoint.save). Then the same run with a descriptor that asks the
container to keep every member's observation, as every descriptor did before
`needs_member_observations` existed. A grid allocates every cell at the start, so the
size does not depend on how many iterations ran.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

from common import RESULTS, header, write

from aurora_core import build_components
from aurora_core.algorithm.engine import Engine, chunk_length
from aurora_core.algorithm.evolution import evolution
from aurora_core.runs import checkpoint
from aurora_plugins.descriptors.builtin import HandCodedDescriptor


@dataclasses.dataclass(frozen=True)
class KeepingHandCoded(HandCodedDescriptor):
    """HC as aurora 0.2 stored it: its members' observations kept."""

    needs_member_observations = True


def checkpoint_bytes(components, iterations: int, batch_size: int) -> tuple[int, list[int]]:
    engine = Engine(components, batch_size, chunk_length(5))
    state, _ = evolution(engine, 0, iterations, 5, None)
    with tempfile.TemporaryDirectory() as directory:
        checkpoint.save(Path(directory), state, {}, {})
        size = checkpoint.checkpoint_path(Path(directory)).stat().st_size
    return size, list(engine.population(state).evaluation.observation.shape)


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--iterations", type=int, default=10)
    args = parser.parse_args()
    components = build_components(sim="mujoco", task="nav", descriptor="hc", container="grid")
    keeping = dataclasses.replace(components, descriptor=KeepingHandCoded(components.task))
    results = {
        **header(),
        "run": "HC-nav, grid container (2,500 cells), mujoco, batch 64",
        "iterations": args.iterations,
    }
    for name, chosen in (("observations kept (0.2)", keeping), ("observations not kept", components)):
        size, shape = checkpoint_bytes(chosen, args.iterations, 64)
        results[name] = {"checkpoint_bytes": size, "stored_observation_shape": shape}
        print(f"{name}: {size:,} bytes, observation {shape}", flush=True)
    write(RESULTS / "checkpoint_size.json", results)


if __name__ == "__main__":
    main()

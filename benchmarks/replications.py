"""Several seeds in one program (engine.Replications) against the seeds one after another.

    python benchmarks/replications.py --out benchmarks/results/replications.json

Per simulator and number of seeds: evaluations/s of --chunk AURORA iterations at
batch --batch, for the seeds vmapped together (one program, one batch of seeds x
batch for the simulator) and for each seed's own chunk in turn. Medians of --repeats
after the compiling call; the container starts from each seed's initial population.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from common import RESULTS, header, timed, write

from aurora_core.algorithm.engine import Engine  # noqa: E402
from aurora_core.algorithm.replications import Replications  # noqa: E402
from aurora_core.assembly.building import assemble  # noqa: E402
from aurora_core.assembly.config import resolve_config  # noqa: E402
from aurora_core.host.registry import load_registry  # noqa: E402


def measure(simulator: str, seeds: int, batch: int, chunk: int, repeats: int, registry) -> dict:
    config = resolve_config(
        None, {"components": {"sim": simulator, "descriptor": "ae", "task": "roll"}}, {"batch_size": batch}
    )
    engine = Engine(assemble(config, registry).components, batch, chunk)
    replications = Replications(engine)
    states, _ = replications.init(list(range(seeds)))
    together_compile_s, together_s, _ = timed(replications.run_chunk, states, chunk, repeats=repeats)
    alone = Replications.unstack(states)
    alone_compile_s, one_s, _ = timed(engine.run_chunk, alone[0], chunk, repeats=repeats)
    in_turn_s = sum(timed(engine.run_chunk, state, chunk, repeats=repeats)[1] for state in alone[1:]) + one_s
    evaluations = seeds * chunk * batch
    return {
        "simulator": simulator,
        "seeds": seeds,
        "batch": batch,
        "iterations": chunk,
        "vmapped_s": round(together_s, 3),
        "in_turn_s": round(in_turn_s, 3),
        "vmapped_evaluations_per_s": round(evaluations / together_s, 1),
        "in_turn_evaluations_per_s": round(evaluations / in_turn_s, 1),
        "speed_up": round(in_turn_s / together_s, 3),
        "vmapped_compile_s": round(together_compile_s - together_s, 1),
        "one_seed_compile_s": round(alone_compile_s - one_s, 1),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=str(__doc__).splitlines()[0])
    parser.add_argument("--simulators", nargs="+", default=["mujoco", "brax"])
    parser.add_argument("--seeds", nargs="+", type=int, default=[2, 4])
    parser.add_argument("--batch", type=int, default=128)
    parser.add_argument("--chunk", type=int, default=2, help="iterations per timed call")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--out", type=Path, default=RESULTS / "replications.json")
    args = parser.parse_args()
    registry = load_registry()
    results = {**header(), "runs": []}
    for simulator in args.simulators:
        for seeds in args.seeds:
            results["runs"].append(measure(simulator, seeds, args.batch, args.chunk, args.repeats, registry))
            print(results["runs"][-1], flush=True)
    write(args.out, results)


if __name__ == "__main__":
    main()

#!/usr/bin/env bash
# GPU readiness, one command of at most 10 minutes (issue 12), on a machine with a GPU:
#
#     pip install -e . "jax[cuda12]==0.9.2"     # the pinned jax with its CUDA plugin
#     benchmarks/gpu.sh [RESULTS_DIR]           # default benchmarks/results/gpu
#
# Prints mjx rollouts/s at batch 128 to 8,192, the iteration breakdown at a container
# of 5,000 (batch 128, latent 10) and the projected time of a paper-preset run
# (15,000 iterations), and writes their JSON into RESULTS_DIR. PYTHON picks the
# interpreter (default .venv/bin/python, else python). Without a GPU it says so and
# stops; the CPU figures are in docs/benchmarks.md.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-benchmarks/results/gpu}
python=${PYTHON:-$( [ -x .venv/bin/python ] && echo .venv/bin/python || echo python )}

platform=$("$python" -c "import jax; print(jax.devices()[0].platform)")
if [ "$platform" != "gpu" ]; then
    echo "benchmarks/gpu.sh: jax sees no GPU (its first device is a $platform); install jax[cuda12]==0.9.2" >&2
    exit 2
fi
mkdir -p "$out"
"$python" -c "import jax; print('devices:', jax.devices())"
timeout 240 "$python" benchmarks/pipelines.py --pipelines mjx --batches 128 512 2048 8192 --repeats 2 \
    --out "$out/pipelines.json"
timeout 330 "$python" benchmarks/iteration.py --simulators brax --fill-with brax --repeats 2 \
    --out "$out/iteration.json"
"$python" - "$out" <<'PY'
import json, sys
out = sys.argv[1]
speed = json.load(open(f"{out}/pipelines.json"))["speed"]
print("\nmjx rollouts/s:", ", ".join(f"batch {s['batch']}: {s['rollouts_per_s']}" for s in speed))
run = json.load(open(f"{out}/iteration.json"))["simulators"]["brax"]
print("iteration breakdown (s):", json.dumps(run["stages"]))
paper = run["paper_run"]
print(f"projected paper-preset run: {paper['projected_run_h']} h; shares: {json.dumps(paper['shares'])}")
PY

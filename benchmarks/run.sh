#!/usr/bin/env bash
# Every CPU benchmark behind docs/benchmarks.md's issue-12 tables, one after another,
# each writing its JSON into RESULTS_DIR (default benchmarks/results):
#
#     .venv/bin/pip install -e ".[benchmarks]"     # PyTorch, for the encoder side by side
#     benchmarks/run.sh [RESULTS_DIR]              # about 40 minutes on 2 cores
#     benchmarks/run.sh --smoke [RESULTS_DIR]      # every script at a tiny size, both simulators
#
# --smoke answers "do they all still run?" in a few minutes; its figures mean nothing
# and it defaults to a scratch directory, so that it never overwrites the recorded ones.
# QDax's repertoire needs its own venv (benchmarks/qdax_container.py says how): set
# QDAX_PYTHON to that venv's python to include it. PYTHON picks aurora's interpreter
# (default .venv/bin/python, else python). The first failing script stops the run.
set -euo pipefail
cd "$(dirname "$0")/.."
smoke=false
if [ "${1:-}" = "--smoke" ]; then
    smoke=true
    shift
fi
if [ $# -gt 1 ] || [[ "${1:-}" == -* ]]; then
    echo "usage: benchmarks/run.sh [--smoke] [RESULTS_DIR] (got: $*)" >&2
    exit 2
fi
if $smoke; then out=${1:-$(mktemp -d -t aurora-benchmarks-smoke.XXXX)}; else out=${1:-benchmarks/results}; fi
python=${PYTHON:-$( [ -x .venv/bin/python ] && echo .venv/bin/python || echo python )}
mkdir -p "$out"

bench() {  # bench SCRIPT JSON FULL_ARGS -- SMOKE_ARGS: the script writes $out/JSON
    local script=$1 json=$2 args=()
    shift 2
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
    [ $# -gt 0 ] && shift
    if $smoke; then args=("$@"); fi
    echo "+ $python benchmarks/$script --out $out/$json ${args[*]}" >&2
    local start=$SECONDS
    "$python" "benchmarks/$script" --out "$out/$json" "${args[@]}"
    echo "  $script: $((SECONDS - start)) s" >&2
}

bench simulators.py simulators.json -- --batches 8 --repeats 1 --parity-batch 8
bench iteration.py iteration.json -- --container 300 --batch 8 --moved 2 --repeats 1
bench container_add.py container_add_scaling.json --capacities 1000 5000 20000 --dimensions 2 10 18 \
    -- --capacities 300 --dimensions 2 --repeats 1
bench encoder.py encoder.json -- --samples 600 --repeats 1
bench replications.py replications.json -- --seeds 2 --batch 8 --chunk 1
bench quick_run.py quick_run.json \
    -- -- --iterations 20 --batch-size 8 -o sim.episode_steps=10 -o encoder.max_epochs=2
if [ -n "${QDAX_PYTHON:-}" ]; then
    python=$QDAX_PYTHON bench qdax_container.py qdax_container.json -- --capacities 300 --dimensions 2 --repeats 1
else
    echo "QDAX_PYTHON is not set: QDax's repertoire is left out (benchmarks/qdax_container.py says how to add it)" >&2
fi
echo "results in $out" >&2

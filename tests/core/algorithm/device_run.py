"""A tiny run, for the two-device tests (tests.helpers.runs_on_one_and_two_devices):
python device_run.py SIM DESCRIPTOR STEPS OUT.

The two-device run goes in a subprocess, because the device count (XLA_FLAGS) is fixed
when jax starts; the one-device run calls ``device_run`` in the test's own process.
"""

import sys
from pathlib import Path

import jax

from aurora_core.assembly.building import assemble, build_reporters
from aurora_core.assembly.config import resolve_config
from aurora_core.host.registry import load_registry
from aurora_core.runs import compilation_cache, rundir
from aurora_core.runs.runner import run


def device_run(simulator: str, descriptor: str, episode_steps: int, out: Path) -> int:
    """The tiny run into ``out``, on every local device; how many there are."""
    config = resolve_config(
        None,
        {
            "iterations": 2,
            "batch_size": 8,
            "log_every": 2,
            "target_size": 20,
            "components": {"sim": simulator, "descriptor": descriptor},
            "options": {"sim": {"episode_steps": episode_steps}},
        },
    )
    compilation_cache.enable_configured()
    registry = load_registry()
    run(config, assemble(config, registry), rundir.prepare_run_directory(out), build_reporters(config, registry))
    return jax.local_device_count()


if __name__ == "__main__":
    simulator, descriptor, episode_steps, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), Path(sys.argv[4])
    print(f"devices {device_run(simulator, descriptor, episode_steps, out)}")

"""A tiny run, for the two-device tests (tests.helpers.runs_on_one_and_two_devices):
python device_run.py SIM DESCRIPTOR STEPS OUT [MODEL].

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


def device_run(simulator: str, descriptor: str, episode_steps: int, out: Path, model: str | None = None) -> int:
    """The tiny run into ``out``, on every local device (of the robot in the MJCF file
    ``model``, when one is given); how many there are."""
    sim_options: dict[str, object] = {"episode_steps": episode_steps}
    if model is not None:
        sim_options["model"] = model
    config = resolve_config(
        None,
        {
            "iterations": 2,
            "batch_size": 8,
            "log_every": 2,
            "target_size": 20,
            "components": {"sim": simulator, "descriptor": descriptor},
            "options": {"sim": sim_options},
        },
    )
    compilation_cache.enable_configured()
    registry = load_registry()
    run(config, assemble(config, registry), rundir.prepare_run_directory(out), build_reporters(config, registry))
    return jax.local_device_count()


if __name__ == "__main__":
    simulator, descriptor, episode_steps, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), Path(sys.argv[4])
    model = sys.argv[5] if len(sys.argv) > 5 else None
    print(f"devices {device_run(simulator, descriptor, episode_steps, out, model)}")

"""Tiny runs shared by the engine and runner tests: each configuration compiles once."""

import pytest

from aurora_core.assembly import assemble, build_reporters
from aurora_core.assembly.config import resolve_config
from aurora_core.host.registry import load_registry
from aurora_core.runs import rundir
from aurora_core.runs.runner import run

# mujoco compiles in seconds where brax takes a minute; the CLI tests cover brax runs.
TINY = {
    "iterations": 20, "batch_size": 8, "log_every": 5, "target_size": 20,
    "components": {"sim": "mujoco"},
    "options": {"sim": {"episode_steps": 10}, "encoder": {"max_epochs": 3}},
}


@pytest.fixture(scope="session")
def registry():
    return load_registry()


def tiny_run(registry, out, **overrides):
    config = resolve_config(None, TINY, overrides)
    return run(config, assemble(config, registry), rundir.prepare_run_directory(out),
               build_reporters(config, registry))


@pytest.fixture(scope="session")
def tiny_ae_run(registry, tmp_path_factory):
    return tiny_run(registry, tmp_path_factory.mktemp("runs") / "ae")

"""The command line is a shell over the Python API: the same settings and seed give
the same archive from `aurora run` (here through `aurora sweep`) and from evolve."""

import numpy as np
import pytest

import aurora_core as aurora
from aurora_core.algorithm.evolution import WALL_CLOCK_KEYS


@pytest.mark.slow
def test_evolve_gives_the_archive_of_the_cli_array_by_array(tiny_sweep):
    # TINY_RUN's settings (conftest.py), the quick preset's log_every, seed 0.
    components = aurora.build_components(
        sim="mujoco",
        task="roll",
        descriptor="ae",
        target_size=20,
        batch_size=8,
        options={"sim": {"episode_steps": 10}, "encoder": {"max_epochs": 2}},
    )
    ours = aurora.evolve(components, iterations=12, batch_size=8, seed=0, log_every=5)
    theirs = aurora.load_run(tiny_sweep / "runs" / "roll-aurora-0")
    assert set(ours.arrays) == set(theirs.arrays)
    for name, values in theirs.arrays.items():
        np.testing.assert_array_equal(ours.arrays[name], values, err_msg=name)
    timeless = [{k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in ours.records]
    assert timeless == [{k: v for k, v in r.items() if k not in WALL_CLOCK_KEYS} for r in theirs.records]

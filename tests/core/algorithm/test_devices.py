"""The evaluation batch is spread over every local device: 2 forced CPU devices here
(brax on several devices: docs/scale.md)."""

import numpy as np
import pytest

from aurora_core.runs import rundir
from tests.helpers import runs_on_one_and_two_devices


@pytest.mark.slow
def test_two_devices_give_the_same_mujoco_archive_array_for_array(tmp_path):
    # MeS, not HC: its descriptor is computed from the observation, not copied from a
    # task. At the default 150 steps (30 samples) a fused mean over time rounded 46 % of
    # its entries apart on two devices (by up to 3.6e-7), at 10 steps it did not; the
    # time average is now a sequential sum (plugins/descriptors/builtin.py).
    runs = runs_on_one_and_two_devices("mujoco", "mes", 150, tmp_path)
    one, two = rundir.read_archive(runs[1]), rundir.read_archive(runs[2])
    assert one.keys() == two.keys()
    assert {"genotype", "fitness", "descriptor", "task_bd/nav", "task_fitness/roll"} <= one.keys()
    for name in one:
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)

"""The evaluation batch is spread over every local device: 2 forced CPU devices here."""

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


def test_two_devices_make_the_same_decisions_on_brax(brax_runs_on_one_and_two_devices):
    # Each device evaluates half the padded batch (32 rows against 64 on one device), and
    # XLA's CPU kernels may round another batch size differently (measured before the
    # padding: about 1e-6 m after 10 steps at 4 against 8), so brax agrees to float32
    # rounding, not bit for bit.
    one, two = (rundir.read_archive(brax_runs_on_one_and_two_devices[devices]) for devices in (1, 2))
    assert one.keys() == two.keys()
    np.testing.assert_array_equal(one["genotype"], two["genotype"])
    for name in one:
        np.testing.assert_allclose(one[name], two[name], atol=1e-3, rtol=1e-3, err_msg=name)

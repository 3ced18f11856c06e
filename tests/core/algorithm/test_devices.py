"""The evaluation batch is spread over every local device: 2 forced CPU devices here."""

import os
import subprocess
import sys
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pytest

from aurora_core.runs import rundir

SCRIPT = Path(__file__).with_name("device_run.py")


def run_on_one_and_two_devices(
    simulator: str, descriptor: str, episode_steps: int, folder: Path
) -> tuple[Mapping, Mapping]:
    """The archives of the same run on 1 and on 2 devices. The two runs go at the same time:
    each is one compiling process for most of its life, and the machine has 2 cores."""
    processes = {}
    for devices in (1, 2):
        environment = {**os.environ, "XLA_FLAGS": f"--xla_force_host_platform_device_count={devices}"}
        processes[devices] = subprocess.Popen(
            [
                sys.executable,
                str(SCRIPT),
                simulator,
                descriptor,
                str(episode_steps),
                str(folder / f"devices-{devices}"),
            ],
            env=environment,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
    for devices, process in processes.items():
        stdout, stderr = process.communicate(timeout=600)
        assert process.returncode == 0, stderr[-3000:]
        assert f"devices {devices}" in stdout
    return rundir.read_archive(folder / "devices-1"), rundir.read_archive(folder / "devices-2")


@pytest.mark.slow
def test_two_devices_give_the_same_mujoco_archive_array_for_array(tmp_path):
    # MeS, not HC: its descriptor is computed from the observation, not copied from a
    # task. At the default 150 steps (30 samples) a fused mean over time rounded 46 % of
    # its entries apart on two devices (by up to 3.6e-7), at 10 steps it did not; the
    # time average is now a sequential sum (plugins/descriptors/builtin.py).
    one, two = run_on_one_and_two_devices("mujoco", "mes", 150, tmp_path)
    assert one.keys() == two.keys()
    assert {"genotype", "fitness", "descriptor", "task_bd/nav", "task_fitness/roll"} <= one.keys()
    for name in one:
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)


@pytest.mark.slow
def test_two_devices_make_the_same_decisions_on_brax(tmp_path):
    # Each device evaluates half the padded batch (32 rows against 64 on one device), and
    # XLA's CPU kernels may round another batch size differently (measured before the
    # padding: about 1e-6 m after 10 steps at 4 against 8), so brax agrees to float32
    # rounding, not bit for bit.
    one, two = run_on_one_and_two_devices("brax", "hc", 10, tmp_path)
    np.testing.assert_array_equal(one["genotype"], two["genotype"])
    for name in one:
        np.testing.assert_allclose(one[name], two[name], atol=1e-3, rtol=1e-3, err_msg=name)

"""The evaluation batch is spread over every local device: 2 forced CPU devices here."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from aurora_core import rundir

SCRIPT = Path(__file__).with_name("device_run.py")


def run_on(devices: int, simulator: str, out: Path) -> dict:
    environment = {**os.environ, "XLA_FLAGS": f"--xla_force_host_platform_device_count={devices}"}
    result = subprocess.run([sys.executable, str(SCRIPT), simulator, str(out)], env=environment,
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    assert f"devices {devices}" in result.stdout
    return rundir.read_archive(out)


@pytest.mark.slow
def test_two_devices_give_the_same_archive_as_one_on_mujoco(tmp_path):
    one, two = run_on(1, "mujoco", tmp_path / "one"), run_on(2, "mujoco", tmp_path / "two")
    assert one.keys() == two.keys()
    for name in one:
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)


@pytest.mark.slow
def test_two_devices_make_the_same_decisions_on_brax(tmp_path):
    # XLA's CPU kernels round differently for another batch size (4 episodes per device
    # against 8), about 1e-6 m after 10 steps, so brax agrees to float32 rounding.
    one, two = run_on(1, "brax", tmp_path / "one"), run_on(2, "brax", tmp_path / "two")
    np.testing.assert_array_equal(one["genotype"], two["genotype"])
    for name in one:
        np.testing.assert_allclose(one[name], two[name], atol=1e-3, rtol=1e-3, err_msg=name)

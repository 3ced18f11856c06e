"""A run whose disk fills up: one line naming the path (exit 1), the previous checkpoint
intact, nothing half-written, and after space is freed a resume equal to an
uninterrupted run. On a real small file system: a tmpfs the test mounts (as root). A
report whose disk fills up: one line, and neither of its folders left."""

import errno
import json
import os
import signal
import subprocess
import time

import numpy as np
import pytest

from aurora_core.runs import checkpoint, rundir
from tests.helpers import aurora, aurora_command

RUN = [
    "--sim",
    "mujoco",
    "--descriptor",
    "hc",
    "--task",
    "nav",
    "--iterations",
    "40",
    "--batch-size",
    "8",
    "--target-size",
    "20",
    "--checkpoint-every",
    "5",
    "-o",
    "sim.episode_steps=10",
]


@pytest.fixture
def small_disk(tmp_path):
    mount = tmp_path / "disk"
    mount.mkdir()
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=32m", "tmpfs", str(mount)], capture_output=True, text=True
    )
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here (it needs root): {mounted.stderr.strip()}")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], capture_output=True)


def fill(directory):
    """Write zeros into ``directory`` until its file system is full."""
    with open(directory / "filler", "wb", buffering=0) as handle:
        block = bytes(1 << 20)
        try:
            while True:
                handle.write(block)
        except OSError as error:
            assert error.errno == errno.ENOSPC


@pytest.mark.slow
def test_a_full_disk_stops_the_run_cleanly_and_a_resume_after_freeing_it_ends_as_if_never_stopped(small_disk, tmp_path):
    run_dir = small_disk / "run"
    process = subprocess.Popen(
        aurora_command("run", *RUN, "--out", str(run_dir)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 300
    while not checkpoint.checkpoint_path(run_dir).exists() or rundir.read_metrics(run_dir)[-1]["iteration"] < 10:
        assert process.poll() is None, process.communicate()[1][-3000:]
        assert time.monotonic() < deadline
        time.sleep(0.02)
    # Held still while the disk fills, so that the run cannot end first on a busy machine.
    os.kill(process.pid, signal.SIGSTOP)
    try:
        fill(small_disk)
    finally:
        os.kill(process.pid, signal.SIGCONT)
    stdout, stderr = process.communicate(timeout=300)
    assert process.returncode == 1, stderr[-3000:]
    assert "Traceback" not in stdout + stderr, stderr[-4000:]
    errors = [line for line in stderr.splitlines() if "error" in line.lower()]
    assert len(errors) == 1, stderr
    assert "No space left on device" in errors[0] and str(run_dir) in errors[0], errors[0]
    assert "continue with `aurora run --resume" in errors[0]

    # The previous checkpoint is whole; no half-written file is left to be trusted.
    stopped_at = checkpoint.load(run_dir).iteration
    assert 5 <= stopped_at < 40
    assert [p.name for p in run_dir.rglob("*.partial")] == []
    for line in (run_dir / "metrics.jsonl").read_text().splitlines():
        json.loads(line)

    os.remove(small_disk / "filler")
    resumed = aurora("run", "--resume", str(run_dir))
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    reference = tmp_path / "reference"
    whole = aurora("run", *RUN, "--out", str(reference))
    assert whole.returncode == 0, whole.stderr[-3000:]
    ours, theirs = rundir.read_archive(run_dir), rundir.read_archive(reference)
    assert ours.keys() == theirs.keys()
    for name in ours:
        np.testing.assert_array_equal(ours[name], theirs[name], err_msg=name)
    assert [r["iteration"] for r in rundir.read_metrics(run_dir)] == [
        r["iteration"] for r in rundir.read_metrics(reference)
    ]


def test_a_full_disk_stops_a_report_in_one_line_leaving_neither_folder(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from aurora_cli.app import app
    from aurora_studies import report

    def full(source, out, registry, compact_to):
        out.mkdir()
        (out / "coverage.csv").write_text("half")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(out / "records.csv"))

    monkeypatch.setattr(report, "_write_report_files", full)
    (tmp_path / "runs").mkdir()
    out, kept = tmp_path / "report", tmp_path / "kept"
    result = CliRunner().invoke(app, ["report", str(tmp_path / "runs"), "--out", str(out), "--compact-runs", str(kept)])
    assert result.exit_code == 1, result.output
    assert f"error: {out} is not written:" in result.output and "No space left on device" in result.output
    assert "Traceback" not in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]

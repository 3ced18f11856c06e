"""Checkpoint and resume through the console script: killed runs, resumed, end exactly
as an uninterrupted run; and a resume that would contradict the run is refused."""

import hashlib
import signal
import subprocess
import time

import numpy as np
import pytest
from typer.testing import CliRunner

from aurora_cli.app import app
from aurora_core.algorithm.evolution import WALL_CLOCK_KEYS
from aurora_core.runs import rundir
from tests.helpers import aurora, aurora_command, slow_fixture, tiny_run_for

TINY = [*tiny_run_for(24), "--descriptor", "ae"]
LOG_EVERY_2 = "log_every = 2\n"
runner = CliRunner()


def start(*args):
    return subprocess.Popen(aurora_command(*args), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def logged_iterations(run_dir):
    return [r["iteration"] for r in rundir.read_metrics(run_dir)] if (run_dir / "metrics.jsonl").exists() else []


def kill_after(process, run_dir, iteration):
    """SIGKILL ``process`` once metrics.jsonl has reached ``iteration``."""
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and not any(i >= iteration for i in logged_iterations(run_dir)):
        if process.poll() is not None:
            pytest.fail(f"the run ended before iteration {iteration}: {process.stderr.read()[-2000:]}")
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=60)


@pytest.fixture(scope="module")
def config_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("resume") / "log2.toml"
    path.write_text(LOG_EVERY_2)
    return path


@slow_fixture(scope="module")
def uninterrupted_run(tmp_path_factory, config_file):
    """The uninterrupted run, started: the first test's killed runs go on beside it."""
    out = tmp_path_factory.mktemp("resume") / "whole"
    process = start("run", "--config", str(config_file), *TINY, "--out", str(out))
    yield process, out
    if process.poll() is None:
        process.kill()


@pytest.fixture(scope="module")
def uninterrupted(uninterrupted_run):
    process, out = uninterrupted_run
    _, stderr = process.communicate(timeout=600)
    assert process.returncode == 0, stderr[-3000:]
    return out


@pytest.mark.slow
def test_a_run_killed_again_and_again_ends_as_if_never_interrupted(uninterrupted_run, config_file, tmp_path, request):
    out = tmp_path / "killed"
    kill_after(start("run", "--config", str(config_file), *TINY, "--out", str(out)), out, 4)
    # A kill during a checkpoint write leaves its temporary file half written; the
    # resume must ignore it and use the last whole checkpoint.
    (out / ".checkpoint.msgpack.partial").write_bytes(b"half a checkpoint")
    # Killed again once resumed, after the encoder's update at iteration 10.
    kill_after(start("run", "--resume", str(out)), out, 12)
    result = aurora("run", "--resume", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    assert "resuming" in result.stderr

    uninterrupted = request.getfixturevalue("uninterrupted")
    whole, resumed = rundir.read_archive(uninterrupted), rundir.read_archive(out)
    assert whole.keys() == resumed.keys()
    for name in whole:
        np.testing.assert_array_equal(whole[name], resumed[name], err_msg=name)
    assert logged_iterations(out) == logged_iterations(uninterrupted) == [0] + list(range(2, 25, 2))
    for a, b in zip(rundir.read_metrics(uninterrupted), rundir.read_metrics(out), strict=False):
        assert {k: v for k, v in a.items() if k not in WALL_CLOCK_KEYS} == {
            k: v for k, v in b.items() if k not in WALL_CLOCK_KEYS
        }


@pytest.mark.slow
def test_a_finished_run_extends_with_more_iterations(uninterrupted, tmp_path):
    import shutil

    out = tmp_path / "extended"
    shutil.copytree(uninterrupted, out)
    done = aurora("run", "--resume", str(out))
    assert done.returncode == 0 and "complete at 24 iterations" in done.stderr + done.stdout
    result = aurora("run", "--resume", str(out), "--iterations", "28")
    assert result.returncode == 0, result.stderr[-3000:]
    assert logged_iterations(out)[-3:] == [24, 26, 28]
    assert rundir.read_config(out)["iterations"] == 28


def tree_digest(directory):
    digest = hashlib.sha256()
    for path in sorted(p for p in directory.rglob("*") if p.is_file()):
        digest.update(path.name.encode() + path.read_bytes())
    return digest.hexdigest()


@pytest.mark.slow
@pytest.mark.parametrize(
    "flags, says",
    [
        (["--seed", "5"], "--seed 5 contradicts the resumed run's seed 0"),
        (["--iterations", "10"], "--iterations 10 is below the run's 24"),
        (["--task", "nav"], "--task 'nav' contradicts the resumed run's task 'roll'"),
        (["-o", "encoder.max_epochs=9"], "-o encoder.max_epochs=9 contradicts"),
        (["--config", "x.toml"], "give either --resume or --config"),
        (["--batch-size", "16"], "--batch-size 16 contradicts the resumed run's batch_size 8"),
        (["--preset", "paper"], "--preset 'paper' contradicts the resumed run's preset 'quick'"),
        (["--out", "elsewhere"], "--out 'elsewhere' is not the resumed run's directory"),
        (["--container", "grid"], "--container 'grid' contradicts the resumed run's container 'unstructured'"),
    ],
)
def test_a_resume_that_contradicts_the_run_is_refused_and_touches_nothing(uninterrupted, flags, says, signal_handlers):
    # In this process: each refusal comes before anything compiles, and a console
    # script's start would cost more than the refusal.
    before = tree_digest(uninterrupted)
    result = runner.invoke(app, ["run", "--resume", str(uninterrupted), *flags])
    assert result.exit_code == 2, result.output[-2000:]
    said = " ".join(result.output.split())
    assert says in said and "Traceback" not in said
    assert tree_digest(uninterrupted) == before


@pytest.mark.slow
def test_a_damaged_checkpoint_or_archive_is_a_clear_error(uninterrupted, tmp_path):
    import shutil

    out = tmp_path / "damaged"
    shutil.copytree(uninterrupted, out)
    path = out / "checkpoint.msgpack"
    path.write_bytes(path.read_bytes()[:1000])
    result = aurora("run", "--resume", str(out))
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "checkpoint.msgpack' is corrupt or truncated" in result.stderr
    (out / "archive.npz").write_bytes(b"not a zip")
    shown = aurora("show", str(out), "--out", str(tmp_path / "page.html"))
    assert shown.returncode == 2 and "archive.npz' is corrupt or truncated" in shown.stderr
    shutil.copy(uninterrupted / "archive.npz", out / "archive.npz")
    (out / "config.json").write_text("{ half")
    shown = aurora("show", str(out), "--out", str(tmp_path / "page.html"))
    assert shown.returncode == 2 and "config.json' is corrupt or truncated" in shown.stderr
    fresh = aurora("run", "--out", str(out))
    assert fresh.returncode == 2 and "aurora run --resume" in fresh.stderr


def test_a_run_directory_in_use_by_another_process_is_refused(uninterrupted):
    before = hashlib.sha256((uninterrupted / "archive.npz").read_bytes()).hexdigest()
    with rundir.in_use(uninterrupted):
        result = aurora("run", "--resume", str(uninterrupted), "--iterations", "30")
    assert result.returncode == 2, result.stderr[-2000:]
    assert "is in use by another aurora process" in " ".join(result.stderr.split())
    assert hashlib.sha256((uninterrupted / "archive.npz").read_bytes()).hexdigest() == before


def test_a_run_directory_on_a_read_only_file_system_is_refused_before_anything_compiles(uninterrupted, tmp_path):
    import shutil

    mount = tmp_path / "read-only"
    mount.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64m", "tmpfs", str(mount)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here (it needs root)")
    try:
        shutil.copytree(uninterrupted, mount / "run")
        subprocess.run(["mount", "-o", "remount,ro", str(mount)], check=True, capture_output=True)
        result = aurora("run", "--resume", str(mount / "run"), "--iterations", "30")
        assert result.returncode == 2, result.stderr[-2000:]
        said = " ".join(result.stderr.split())
        assert f"--resume '{mount / 'run'}' cannot be written" in said and "Traceback" not in result.stderr
        assert "resuming" not in said  # refused before the run started
    finally:
        subprocess.run(["umount", "-l", str(mount)], capture_output=True)

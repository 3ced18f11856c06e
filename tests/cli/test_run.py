"""End to end through the console script: every descriptor and every task, tiny runs."""

import struct
import subprocess

import numpy as np
import pytest
from tensorboardX.proto import event_pb2

from aurora_core.runs import rundir
from tests.helpers import TINY_TOML, aurora, aurora_command

# protobuf builds its message classes at import time, so no stub declares them.
EVENT = event_pb2.Event  # pyright: ignore[reportAttributeAccessIssue]


def read_events(tb_dir):
    """Parse TensorBoard's TFRecord files: [length u64][crc u32][event][crc u32]."""
    events = []
    for path in tb_dir.glob("events.out.tfevents.*"):
        data = path.read_bytes()
        offset = 0
        while offset < len(data):
            (length,) = struct.unpack("<Q", data[offset : offset + 8])
            events.append(EVENT.FromString(data[offset + 12 : offset + 12 + length]))
            offset += 12 + length + 4
    return events


# brax compiles for about 90 s on 2 cores, mujoco in seconds: one brax run covers the
# README's main path (tests.conftest's tiny_brax_run, which brax's replay test reads
# too), and the other descriptors run on mujoco.
RUNS = [("mujoco", "mes", "nav"), ("mujoco", "hc", "forw"), ("brax", "ae", "roll")]


@pytest.fixture(scope="module")
def started_runs(tmp_path_factory):
    """The mujoco runs, started at once, in the background while the brax run is made."""
    folder = tmp_path_factory.mktemp("runs")
    config = folder / "tiny.toml"
    config.write_text(TINY_TOML)
    started = {}
    for sim, descriptor, task in RUNS:
        if sim == "brax":
            continue
        out = folder / f"{sim}-{descriptor}-{task}"
        # Open while the run goes; the test closes them once it has read them.
        streams = [open(folder / f"{out.name}.{stream}", "w+") for stream in ("stdout", "stderr")]  # noqa: SIM115
        process = subprocess.Popen(
            aurora_command(
                *("run", "--config", str(config), "--sim", sim, "--descriptor", descriptor, "--task", task),
                *("--out", str(out)),
            ),
            stdout=streams[0],
            stderr=streams[1],
            text=True,
        )
        started[sim, descriptor, task] = process, out, streams
    yield started
    for process, _, streams in started.values():
        if process.poll() is None:
            process.kill()
        for stream in streams:
            stream.close()


def finished(run):
    """(out, stdout, stderr) of a started run, once it has ended."""
    process, out, streams = run
    returncode = process.wait(timeout=600)
    for stream in streams:
        stream.seek(0)
    stdout, stderr = (stream.read() for stream in streams)
    assert returncode == 0, stderr[-3000:]
    return out, stdout, stderr


@pytest.mark.slow
@pytest.mark.parametrize(("sim", "descriptor", "task"), RUNS)
def test_run_writes_a_complete_run_directory_tensorboard_can_read(
    tmp_path, started_runs, sim, descriptor, task, compilation_cache, request
):
    if sim == "brax":
        out = request.getfixturevalue("tiny_brax_run")
        stdout, stderr = (out.with_suffix(f".{stream}").read_text() for stream in ("stdout", "stderr"))
    else:
        out, stdout, stderr = finished(started_runs[sim, descriptor, task])
    assert "archive of" in stderr
    # Third-party noise is routed to the debug log, not the terminal.
    for noise in (
        "Failed to import warp",
        "Failed to import mujoco_warp",
        "not actively being maintained",
        "Warning",
        "warn(",
        "pjrt_executable.cc",
        "cpu_aot_loader.cc",
    ):
        assert noise not in stdout + stderr, noise
    archive = rundir.read_archive(out)
    expected_dimension = {"ae": 10, "mes": 18, "hc": {"nav": 2, "forw": 6, "roll": 2}[task]}[descriptor]
    assert archive["descriptor"].shape[1] == expected_dimension
    np.testing.assert_array_equal(archive["fitness"], archive[f"task_fitness/{task}"])
    assert rundir.read_metrics(out)[-1]["iteration"] == 12
    assert rundir.read_config(out)["components"]["descriptor"]["name"] == descriptor

    events = read_events(out / "tb")
    tags = {value.tag for event in events for value in event.summary.value}
    assert {"archive_size", "l", f"coverage/{task}", "evals_per_s"} <= tags
    assert {"archive/nav", "archive/forw", "archive/roll"} <= tags
    curve_steps = [
        event.step for event in events for value in event.summary.value if value.tag == f"coverage_curve/{task}"
    ]
    assert sorted(curve_steps) == [r["iteration"] for r in rundir.read_metrics(out)]  # one at every record
    if descriptor == "ae":
        assert "encoder_loss" in tags
    # Every program but those calling back into the host, however quickly it compiled.
    assert any(compilation_cache.iterdir()), "aurora run keeps compiled programs in the cache"
    if descriptor == "hc":  # a run without an encoder: config.json records encoder null
        assert rundir.read_config(out)["components"]["encoder"] is None
        # Its best policy drawn by its own simulator (a filmstrip: brax's HTML page of a
        # mujoco run compiles brax, and is tested in tests/studies/test_show.py).
        film = tmp_path / "best.png"
        shown = aurora("show", str(out), "--best", "--png", str(film))
        assert shown.returncode == 0, shown.stderr[-3000:]
        assert film.stat().st_size > 1000


def test_run_refuses_an_existing_run_directory(tmp_path):
    out = tmp_path / "taken"
    out.mkdir()
    (out / "archive.npz").write_text("precious")
    result = aurora("run", "--out", str(out), timeout=120)
    assert result.returncode == 2
    assert "already exists" in result.stderr and "Traceback" not in result.stderr
    assert (out / "archive.npz").read_text() == "precious"


def test_a_taken_run_directory_is_refused_before_anything_is_assembled(tmp_path, monkeypatch):
    # Assembling traces the evaluation (seconds on brax): a taken --out must not wait for it.
    from aurora_cli import running
    from aurora_core.assembly.config import resolve_config
    from aurora_core.errors import ConfigError
    from aurora_core.host.registry import Registry

    def assemble(*args):
        raise AssertionError("assembled before the run directory was checked")

    monkeypatch.setattr(running, "assemble", assemble)
    (tmp_path / "archive.npz").write_text("precious")
    with pytest.raises(ConfigError, match="already exists"):
        running.run_from_terminal(resolve_config(None, {"out": str(tmp_path)}), registry=Registry())
    assert (tmp_path / "archive.npz").read_text() == "precious"


@pytest.mark.slow
def test_a_terminated_run_keeps_its_archive_and_metrics(tmp_path):
    import signal
    import time

    config = tmp_path / "long.toml"
    long_run = TINY_TOML.replace("iterations = 12", "iterations = 100000")
    assert long_run != TINY_TOML
    config.write_text(long_run)
    out = tmp_path / "run"
    process = subprocess.Popen(
        aurora_command("run", "--config", str(config), "--sim", "mujoco", "--descriptor", "mes", "--out", str(out)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 400
    while time.monotonic() < deadline and not (
        (out / "metrics.jsonl").exists() and (out / "metrics.jsonl").read_text().count("\n") >= 3
    ):
        time.sleep(0.5)
    process.send_signal(signal.SIGTERM)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr[-2000:]
    assert "archive so far is saved" in stderr
    logged = rundir.read_metrics(out)
    archive = rundir.read_archive(out)
    assert len(archive["fitness"]) >= 1
    assert len(archive["genotype"]) == len(archive["observation"])
    assert logged[-1]["iteration"] >= 10

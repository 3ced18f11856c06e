"""`aurora sweep` end to end: every run finished, a rerun skips them, a stopped sweep
continues where it stopped, and the Ray executor gives the same archives."""

import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from aurora_core.runs import rundir
from aurora_studies import sweep
from tests.helpers import TINY_RUN, TINY_SWEEP, aurora, aurora_command, children_of, tiny_run_for

RUN_NAMES = ["roll-aurora-0", "roll-hc-0", "nav-aurora-0", "nav-hc-0"]
ITERATIONS = int(TINY_RUN[TINY_RUN.index("--iterations") + 1])


def assert_same_archive(one, other):
    a, b = rundir.read_archive(one), rundir.read_archive(other)
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=f"{one.name}: {name}")


@pytest.mark.slow
def test_a_sweep_runs_every_combination_to_its_end(tiny_sweep):
    assert sorted(p.name for p in (tiny_sweep / "runs").iterdir()) == sorted(RUN_NAMES)
    for name in RUN_NAMES:
        run_dir = tiny_sweep / "runs" / name
        config = rundir.read_config(run_dir)
        task, variant, _ = name.split("-")
        assert config["components"]["task"]["name"] == task
        assert config["components"]["descriptor"]["name"] == sweep.VARIANT_DESCRIPTORS[variant]
        assert sweep.completed_iterations(run_dir) == 12
        assert "done in" in (tiny_sweep / "logs" / f"{name}.log").read_text()


@pytest.mark.slow
def test_rerunning_a_finished_sweep_runs_nothing_again(tiny_sweep, tmp_path):
    sweep = tmp_path / "tiny"  # a copy: the other tests read the fixture's own at the same time
    shutil.copytree(tiny_sweep, sweep)
    before = {name: (sweep / "runs" / name / "archive.npz").stat().st_mtime_ns for name in RUN_NAMES}
    result = aurora("sweep", "--out", str(sweep), *TINY_SWEEP, *TINY_RUN)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "4 runs, 4 finished already, 0 to run" in " ".join(result.stderr.split())
    assert before == {name: (sweep / "runs" / name / "archive.npz").stat().st_mtime_ns for name in RUN_NAMES}


@pytest.mark.slow
def test_a_stopped_sweep_continues_with_the_same_command(tmp_path):
    """That the resumed run ends as if never stopped is tests/cli/test_resume.py's."""
    out = tmp_path / "stopped"
    longer = tiny_run_for(40)
    command = ["sweep", "--out", str(out), "--tasks", "roll", "--variants", "hc", "--seeds", "1", *longer]
    process = subprocess.Popen(aurora_command(*command), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    run_dir = out / "runs" / "roll-hc-0"
    deadline = time.monotonic() + 300
    while sweep.latest_iteration(run_dir) < 4 if run_dir.exists() else True:
        assert process.poll() is None, process.communicate()[1][-2000:]
        assert time.monotonic() < deadline
        time.sleep(0.05)
    process.send_signal(signal.SIGTERM)
    stderr = process.communicate(timeout=120)[1]
    assert process.returncode == 130, stderr[-2000:]
    assert "run the same command again to continue" in stderr
    stopped_at = sweep.completed_iterations(run_dir)
    assert stopped_at is not None and stopped_at < 40

    result = aurora(*command)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "0 finished already, 1 to run" in " ".join(result.stderr.split())
    log = " ".join((out / "logs" / "roll-hc-0.log").read_text().split())
    assert "resuming" in log and f"at iteration {stopped_at} of 40" in log
    assert sweep.completed_iterations(run_dir) == 40
    assert [r["iteration"] for r in rundir.read_metrics(run_dir)] == list(range(0, 41, 5))


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


CLUSTER_MARK = "AURORA_TEST_RAY_CLUSTER"


def cluster_processes(mark):
    """The pids whose environment carries this cluster's mark: every process its
    ``ray start`` commands started, whatever Ray renamed them to."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if f"{CLUSTER_MARK}={mark}".encode() in (entry / "environ").read_bytes().split(b"\0"):
                    found.append(int(entry.name))
            except OSError:
                continue
    return found


def stop_cluster(mark):
    """Stop this test's Ray processes only: ``ray stop`` would stop every Ray process on
    the machine, a lab's own cluster included."""
    # Some of Ray's processes linger for seconds after SIGTERM (10 s, measured): the
    # test's cluster holds nothing to save, so SIGKILL follows after 2.
    for number, grace in ((signal.SIGTERM, 2), (signal.SIGKILL, 10)):
        for pid in cluster_processes(mark):
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, number)
        deadline = time.monotonic() + grace
        while cluster_processes(mark) and time.monotonic() < deadline:
            time.sleep(0.2)
    assert cluster_processes(mark) == [], "the test's Ray processes outlived SIGKILL"


@pytest.fixture(scope="module")
def ray_cluster(tmp_path_factory):
    """A Ray cluster on loopback, started the way a lab starts one: a head node and one
    worker node, with a temporary directory of its own."""
    pytest.importorskip("ray")
    ray_command = os.path.join(os.path.dirname(sys.executable), "ray")
    port = free_port()
    # A short path: Ray's socket names must fit in 107 bytes.
    temporary = Path(tempfile.mkdtemp(prefix="ray-", dir="/tmp"))
    # Token authentication guards clusters reachable from a network; this one listens on
    # loopback only, inside the test.
    mark = temporary.name
    environment = {**os.environ, "RAY_AUTH_MODE": "disabled", CLUSTER_MARK: mark}
    common = ["--node-ip-address", "127.0.0.1", "--disable-usage-stats", "--temp-dir", str(temporary)]
    started = subprocess.run(
        [ray_command, "start", "--head", "--port", str(port), "--num-cpus", "1", "--include-dashboard=false", *common],
        capture_output=True,
        text=True,
        timeout=180,
        env=environment,
    )
    assert started.returncode == 0, started.stderr[-3000:]
    try:
        worker = subprocess.run(
            [ray_command, "start", "--address", f"127.0.0.1:{port}", "--num-cpus", "1", *common],
            capture_output=True,
            text=True,
            timeout=180,
            env=environment,
        )
        assert worker.returncode == 0, worker.stderr[-3000:]
        yield f"127.0.0.1:{port}", environment
    finally:
        stop_cluster(mark)
        shutil.rmtree(temporary, ignore_errors=True)


@pytest.mark.slow
def test_a_run_lost_with_its_ray_worker_is_named_the_others_go_on_and_the_same_command_ends_it(
    tiny_sweep, ray_cluster, tmp_path
):
    """Both runs end with the archives of the same runs made without Ray (tiny_sweep's, of
    the same flags): nav-hc-0 ran on Ray undisturbed, so the executor changes no
    archive, and roll-hc-0 lost its worker and was continued by the same command, so a
    lost run loses nothing either."""
    address, environment = ray_cluster
    out = tmp_path / "lost"
    command = [
        *("sweep", "--out", str(out), "--tasks", "roll,nav", "--variants", "hc", "--seeds", "1"),
        *("--executor", "ray", "--address", address, *TINY_RUN),
    ]
    process = subprocess.Popen(
        aurora_command(*command), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=environment
    )
    victim = out / "runs" / "roll-hc-0"
    # The victim run is paused while its worker is killed: a run that got on to its end
    # while this process waited for a busy core would leave nothing to lose. It starts
    # again with its worker gone and must stop at its first chunk's end, not go on to its
    # last iteration.
    node, worker_pid, run_pid = started_on_ray(out / "logs" / "roll-hc-0.log", process)
    os.kill(run_pid, signal.SIGSTOP)
    os.kill(worker_pid, signal.SIGKILL)
    os.kill(run_pid, signal.SIGCONT)
    stderr = process.communicate(timeout=300)[1]
    said = " ".join(stderr.split())
    assert process.returncode == 1, stderr[-3000:]
    assert "2 to run (ray)" in said
    assert f"lost: run roll-hc-0 on node {node.split()[0]}" in said, said[-2000:]
    assert "run the same command again to continue them" in said and "Traceback" not in stderr
    assert sweep.completed_iterations(out / "runs" / "nav-hc-0") == ITERATIONS  # the other run went on
    wait_until_gone(run_pid)
    stopped_at = sweep.completed_iterations(victim)
    assert stopped_at is not None and stopped_at < ITERATIONS  # it stopped with its worker, with a checkpoint
    assert f"the sweep process {worker_pid} that started this run is gone" in " ".join(
        (out / "logs" / "roll-hc-0.log").read_text().split()
    )

    again = aurora(*command, env=environment)
    assert again.returncode == 0, again.stderr[-3000:]
    assert "1 finished already, 1 to run" in " ".join(again.stderr.split())
    for name in ("roll-hc-0", "nav-hc-0"):
        assert_same_archive(out / "runs" / name, tiny_sweep / "runs" / name)


def started_on_ray(log: Path, sweep_process: subprocess.Popen) -> tuple[str, int, int]:
    """The node, the Ray worker's pid and the run's pid, once the run's log names the
    worker (sweep.run_on_ray_node) and the worker has started the run."""
    deadline = time.monotonic() + 300
    while True:
        assert sweep_process.poll() is None, sweep_process.stderr.read()[-3000:] if sweep_process.stderr else ""
        assert time.monotonic() < deadline, f"no run started on Ray: {log}"
        if log.exists() and sweep.NODE_LINE in (text := log.read_text()):
            node, worker_pid = text.split(sweep.NODE_LINE)[-1].splitlines()[0].split(", worker pid ")
            if children := children_of(int(worker_pid)):
                return node, int(worker_pid), children[0]
        time.sleep(0.01)


def wait_until_gone(pid: int, timeout_s: float = 300) -> None:
    """Until ``pid`` has exited (a zombie counts as gone), which is not this process's child."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            if Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0] == "Z":
                return
        except OSError:
            return
        time.sleep(0.05)
    raise AssertionError(f"process {pid} still runs after {timeout_s} s")

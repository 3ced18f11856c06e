"""`aurora report`: coverage.csv checked against a second, plain implementation that
reads archive.npz itself, and the figures written, for a sweep and for one run."""

import csv
import math
import os

import numpy as np
import pytest

from aurora_tasks.forw import ForwardTask
from aurora_tasks.nav import NavigationTask
from aurora_tasks.roll import HalfRollTask
from tests.helpers import (
    TINY_RUN,
    aurora,
    aurora_command,
    children_of,
    reported,
    slow_fixture,
    sweep_in_this_process,
    tiny_run_for,
)

GRIDS = {task.name: task for task in (NavigationTask(), ForwardTask(), HalfRollTask())}


def plain_coverage(descriptors, fitness, task, f_min):
    """Cells holding a policy with fitness above f_min, one policy at a time."""
    cells = set()
    for point, value in zip(descriptors.tolist(), fitness.tolist(), strict=False):
        if f_min is not None and not value > f_min:
            continue
        cell = []
        for x, low, high, count in zip(point, task.descriptor_low, task.descriptor_high, task.grid_shape, strict=False):
            index = math.floor((x - low) / (high - low) * count)
            cell.append(min(max(index, 0), count - 1))
        cells.add(tuple(cell))
    return len(cells)


@pytest.fixture(scope="module")
def sweep_report(tiny_sweep, tmp_path_factory):
    return reported(tiny_sweep, tmp_path_factory.mktemp("report") / "figures", "coverage.csv")


@pytest.mark.slow
def test_every_number_of_coverage_csv_is_recomputed_from_the_archives(sweep_report):
    _, rows = sweep_report
    archives = {}
    for row in rows:
        if row["run_dir"] not in archives:
            with np.load(f"{row['run_dir']}/archive.npz") as data:
                archives[row["run_dir"]] = {name: data[name] for name in data.files}
        archive = archives[row["run_dir"]]
        f_min = float(row["f_min"]) if row["f_min"] else None
        expected = plain_coverage(
            archive[f"task_bd/{row['task']}"], archive[f"task_fitness/{row['task']}"], GRIDS[row["task"]], f_min
        )
        assert int(row["coverage"]) == expected, row


@pytest.mark.slow
def test_each_run_has_a_total_and_a_curve_in_every_task(sweep_report):
    _, rows = sweep_report
    assert list(rows[0]) == ["task", "variant", "seed", "run_dir", "f_min", "coverage"]
    totals = {(r["variant"], r["task"]) for r in rows if r["f_min"] == ""}
    containers = {"aurora-roll", "hc-roll", "aurora-nav", "hc-nav"}
    assert totals == {(c, t) for c in containers for t in ("roll", "nav", "forw")}
    curves = {(r["variant"], r["task"]) for r in rows if r["f_min"] != ""}
    # Off-task containers have their curves too, in every grid whose task's own
    # containers set the minimum performances (forw has none in this sweep).
    assert curves == {(c, t) for c in containers for t in ("roll", "nav")}
    for container, task in curves:
        curve = [r for r in rows if (r["variant"], r["task"]) == (container, task) and r["f_min"]]
        total = next(
            int(r["coverage"]) for r in rows if (r["variant"], r["task"]) == (container, task) and not r["f_min"]
        )
        coverage = [int(r["coverage"]) for r in sorted(curve, key=lambda r: float(r["f_min"]))]
        assert len(coverage) == 41 and all(a >= b for a, b in zip(coverage, coverage[1:], strict=False))
        if container.split("-")[1] == task:  # the task's own: read at the dashed line, down to none
            assert coverage[0] == total and coverage[-1] == 0
        else:  # another task's thresholds: at most the total
            assert coverage[0] <= total


def is_png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10_000


@pytest.mark.slow
def test_the_report_holds_the_three_figures_and_a_summary(sweep_report):
    out, _ = sweep_report
    assert is_png(out / "figure1-containers.png") and is_png(out / "figure2-coverage.png")
    assert is_png(out / "figure3-budget.png")
    summary = (out / "summary.md").read_text()
    assert "## The claims against the budget" in summary
    assert summary.index("## roll") < summary.index("## nav") < summary.index("## forw")  # the sweep's order
    assert "| hc-nav | 1 |" in summary


@pytest.mark.slow
def test_one_run_is_reported_in_every_task(tiny_sweep, tmp_path):
    result = aurora("report", str(tiny_sweep / "runs" / "roll-aurora-0"), "--out", str(tmp_path / "one"))
    assert result.returncode == 0, result.stderr[-3000:]
    with open(tmp_path / "one" / "coverage.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert {r["task"] for r in rows if not r["f_min"]} == {"roll", "nav", "forw"}
    assert {r["variant"] for r in rows} == {"aurora-roll"}
    assert is_png(tmp_path / "one" / "figure1-containers.png")


# The grid takes no target size, so the tiny runs' is qualified by the container it is for.
# 4 iterations, not 12: what the tests read is each run's name, container and report
# rows, not the encoder's update at iteration 10 (tiny_sweep's runs have that).
_FOUR = tiny_run_for(4)
_AT = _FOUR.index("--target-size")
TWO_CONTAINERS_RUN = [*_FOUR[:_AT], "-o", f"container.unstructured.target_size={_FOUR[_AT + 1]}", *_FOUR[_AT + 2 :]]
GRID_OVER_LATENT_CODES = ["-o", "container.grid.low=-2", "-o", "container.grid.high=2", "-o", "container.grid.cells=2"]


@slow_fixture(scope="module")
def two_containers(tmp_path_factory):
    out = tmp_path_factory.mktemp("containers") / "sweep"
    result = aurora(
        "sweep",
        "--out",
        str(out),
        "--tasks",
        "nav",
        "--variants",
        "aurora,hc",
        "--containers",
        "unstructured,grid",
        "--seeds",
        "1",
        "--jobs",
        "2",
        *TWO_CONTAINERS_RUN,
        *GRID_OVER_LATENT_CODES,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    report = out.parent / "report"
    result = aurora("report", str(out), "--out", str(report))
    assert result.returncode == 0, result.stderr[-3000:]
    return out, report


@pytest.mark.slow
def test_a_sweep_over_two_containers_names_each_run_and_label_after_its_container(two_containers):
    from aurora_core.runs import rundir

    out, report = two_containers
    names = {
        "nav-aurora-0": "unstructured",
        "nav-aurora@grid-0": "grid",
        "nav-hc-0": "unstructured",
        "nav-hc@grid-0": "grid",
    }
    assert sorted(p.name for p in (out / "runs").iterdir()) == sorted(names)
    for name, container in names.items():
        config = rundir.read_config(out / "runs" / name)
        assert config["components"]["container"]["name"] == container
        if container == "grid":
            assert "target_size" not in config["options"].get("container", {})
    with open(report / "coverage.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert {r["variant"] for r in rows} == {"aurora-nav", "aurora-nav@grid", "hc-nav", "hc-nav@grid"}
    assert {r["run_dir"] for r in rows if r["variant"] == "hc-nav@grid"} == {str(out / "runs" / "nav-hc@grid-0")}
    summary = (report / "summary.md").read_text()
    assert "| hc-nav@grid | 1 |" in summary and "| hc-nav | 1 |" in summary
    # A grid over HC-nav holds one member per nav cell it covers.
    archive = rundir.read_archive(out / "runs" / "nav-hc@grid-0")
    total = next(
        int(r["coverage"]) for r in rows if r["variant"] == "hc-nav@grid" and r["task"] == "nav" and not r["f_min"]
    )
    assert total == len(archive["fitness"])


@pytest.mark.slow
def test_figure_2_draws_each_variant_and_container_as_its_own_line(two_containers, tmp_path):
    from aurora_core.host.registry import load_registry
    from aurora_studies import figures, model, report

    out, _ = two_containers
    runs = model.find_runs(out, load_registry())
    grids = model.task_grids(runs)
    legends = figures.coverage_figure(report.coverage_rows(runs, grids), grids, tmp_path / "figure2.png")
    assert sorted(label.rpartition(" (")[0] for label in legends["nav"]) == [
        "AURORA",
        "AURORA@grid",
        "HC-nav",
        "HC-nav@grid",
    ]


def test_a_target_size_for_a_container_without_size_control_stops_the_sweep_before_it_starts(tmp_path):
    result = aurora(
        "sweep",
        "--out",
        str(tmp_path / "s"),
        "--tasks",
        "nav",
        "--variants",
        "hc",
        "--containers",
        "grid",
        "--seeds",
        "1",
        "--sim",
        "mujoco",
        "--target-size",
        "50",
    )
    assert result.returncode == 2
    assert "run nav-hc@grid-0: target_size 50" in " ".join(result.stderr.split())
    assert "Traceback" not in result.stderr and not (tmp_path / "s").exists()


@pytest.mark.slow
def test_a_report_on_a_running_sweep_reads_its_finished_runs_and_names_the_running_one(tmp_path):
    import signal
    import subprocess
    import time

    from aurora_core.runs import rundir

    out = tmp_path / "sweep"
    sweep = ["sweep", "--out", str(out), "--tasks", "nav", "--variants", "hc", *TINY_RUN]
    sweep_in_this_process(out, "nav", "hc", 1, TINY_RUN)  # its first seed, finished
    process = subprocess.Popen(
        aurora_command(*sweep, "--seeds", "2"),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    running = out / "runs" / "nav-hc-1"
    deadline = time.monotonic() + 300
    while not (rundir.read_metrics(running) if running.exists() else []) or not rundir.held_by_another_process(running):
        assert process.poll() is None, process.stderr.read()[-3000:] if process.stderr else ""
        assert time.monotonic() < deadline
        time.sleep(0.02)
    # The run is held still (its process stopped) while the report reads the sweep, so
    # that it is still running then, however fast it would end.
    run_pids = children_of(process.pid)
    for pid in run_pids:
        os.kill(pid, signal.SIGSTOP)
    try:
        result = aurora("report", str(out), "--out", str(tmp_path / "report"))
    finally:
        for pid in run_pids:
            os.kill(pid, signal.SIGCONT)
    assert process.wait(timeout=300) == 0, process.stderr.read()[-3000:] if process.stderr else ""
    assert result.returncode == 0, result.stderr[-3000:]
    assert "Traceback" not in result.stderr
    assert f"not reported: {running}: running, at iteration" in " ".join(result.stderr.split())
    with open(tmp_path / "report" / "coverage.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert {r["run_dir"] for r in rows} == {str(out / "runs" / "nav-hc-0")}
    summary = (tmp_path / "report" / "summary.md").read_text()
    assert "## Runs not reported" in summary and f"`{running}`: running, at iteration" in summary
    # Finished now, it is reported.
    after = aurora("report", str(out), "--out", str(tmp_path / "after"))
    assert after.returncode == 0 and "not reported" not in after.stderr
    with open(tmp_path / "after" / "coverage.csv") as handle:
        assert {r["run_dir"] for r in csv.DictReader(handle)} == {
            str(out / "runs" / n) for n in ("nav-hc-0", "nav-hc-1")
        }


def test_figure_1_labels_each_task_s_axes_with_their_units():
    from aurora_core.grids import Grid
    from aurora_studies.figures import axis_labels

    assert axis_labels(Grid.of(NavigationTask())) == ("final x (m)", "final y (m)")
    assert axis_labels(Grid.of(HalfRollTask())) == ("final yaw (rad)", "final roll (rad)")
    across, down = (" ".join(label.split()) for label in axis_labels(Grid.of(ForwardTask())))
    assert across == "duty factor, leg 1, 3, 5 (nested, outermost first)"
    assert down == "duty factor, leg 2, 4, 6 (nested, outermost first)"
    assert axis_labels(Grid((0.0, 0.0), (1.0, 1.0), (2, 2))) == ("axis 1", "axis 2")  # a task that names none


@pytest.mark.slow
@pytest.mark.parametrize("stopped_in", ["figures.coverage_figure", "compact.write_compact"])
def test_a_report_stopped_halfway_leaves_nothing_and_the_same_command_then_writes_it(
    tiny_sweep, tmp_path, monkeypatch, stopped_in
):
    """Stopped while it draws (some files written, the summary not), or while it
    compacts its runs (one written): neither folder is left, nor its staging folder."""
    from typer.testing import CliRunner

    from aurora_cli.app import app
    from aurora_studies import compact, figures

    module, name = stopped_in.split(".")
    original = compact.write_compact
    calls = []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if module == "compact" and len(calls) == 1:
            return original(*args, **kwargs)  # the first run is written, the second stops it
        raise KeyboardInterrupt

    out, kept = tmp_path / "report", tmp_path / "kept"
    command = ["report", str(tiny_sweep), "--out", str(out), "--compact-runs", str(kept)]
    with monkeypatch.context() as patched:
        patched.setattr({"figures": figures, "compact": compact}[module], name, interrupted)
        stopped = CliRunner().invoke(app, command)
    assert stopped.exit_code == 130, stopped.output
    assert calls, "the report was not stopped where it was meant to be"
    assert f"interrupted: {out} is not written" in " ".join(stopped.output.split())
    assert list(tmp_path.iterdir()) == []  # neither folder nor a hidden staging folder
    again = CliRunner().invoke(app, command)
    assert again.exit_code == 0, again.output
    assert (out / "summary.md").is_file() and (out / "claims.csv").is_file()
    assert sorted(tmp_path.iterdir()) == [kept, out] and (kept / "runs" / "nav-hc-0" / compact.COMPACT).is_file()


@pytest.mark.slow
def test_a_report_on_the_paper_budget_pair_reads_claims_3_and_4_and_leaves_1_and_2_unread(
    tiny_sweep, sweep_report, tmp_path
):
    """The paper-budget study's layout: AURORA-roll and HC-nav, seed 0, each run a
    folder of its own (no sweep's runs/). Its report and its verdict-table column."""
    import shutil

    from aurora_studies import tables

    paper = tmp_path / "paper-original"
    for name in ("roll-aurora-0", "nav-hc-0"):
        shutil.copytree(tiny_sweep / "runs" / name, paper / name)
    docs = tmp_path / "docs" / "reproduction"
    docs.mkdir(parents=True)
    _, rows = reported(paper, docs / "paper-original", "claims.csv")
    assert rows and {(r["first"], r["second"]) for r in rows} <= {("aurora-roll", "hc-nav"), ("hc-nav", "aurora-roll")}
    claims = {r["claim"] for r in rows}
    assert {"3 strict", "3 weak", "4", "4 equivalence"} <= claims and not claims & {"1", "2", "2 area"}
    assert {r["quantity"] for r in rows if r["claim"] == "4"} == {"coverage/roll"}
    assert all(r["seeds_first"] == r["seeds_second"] == "1" for r in rows)
    # Beside a study that reads claim 1 (AURORA and HC on roll and nav: no MeS, so no claim 2).
    shutil.copytree(sweep_report[0], docs / "all-four-runs")
    header, _, *lines = [
        [cell.strip() for cell in line.split("|")[1:-1]] for line in tables.verdicts_table(docs).splitlines()
    ]
    column = next(i for i, heading in enumerate(header) if heading.startswith("[paper-original]"))
    paper_column = {cells[0]: cells[column] for cells in lines if cells}
    assert paper_column["1"] == "not read"
    assert paper_column["3 weak"] != "not read" and paper_column["4"] != "not read", paper_column

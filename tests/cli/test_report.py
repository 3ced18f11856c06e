"""`aurora report`: coverage.csv checked against a second, plain implementation that
reads archive.npz itself, and the figures written, for a sweep and for one run."""

import csv
import math

import numpy as np
import pytest

from aurora_tasks.forw import ForwardTask
from aurora_tasks.nav import NavigationTask
from aurora_tasks.roll import HalfRollTask

from .conftest import aurora

GRIDS = {task.name: task for task in (NavigationTask(), ForwardTask(), HalfRollTask())}


def plain_coverage(descriptors, fitness, task, f_min):
    """Cells holding a policy with fitness above f_min, one policy at a time."""
    cells = set()
    for point, value in zip(descriptors.tolist(), fitness.tolist()):
        if f_min is not None and not value > f_min:
            continue
        cell = []
        for x, low, high, count in zip(point, task.descriptor_low, task.descriptor_high, task.grid_shape):
            index = math.floor((x - low) / (high - low) * count)
            cell.append(min(max(index, 0), count - 1))
        cells.add(tuple(cell))
    return len(cells)


@pytest.fixture(scope="module")
def sweep_report(tiny_sweep, tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "figures"
    result = aurora("report", str(tiny_sweep), "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    with open(out / "coverage.csv") as handle:
        return out, list(csv.DictReader(handle))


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
        expected = plain_coverage(archive[f"task_bd/{row['task']}"], archive[f"task_fitness/{row['task']}"],
                                  GRIDS[row["task"]], f_min)
        assert int(row["coverage"]) == expected, row


@pytest.mark.slow
def test_each_run_has_a_total_in_every_task_and_a_curve_in_its_own(sweep_report):
    _, rows = sweep_report
    assert list(rows[0]) == ["task", "variant", "seed", "run_dir", "f_min", "coverage"]
    totals = {(r["variant"], r["task"]) for r in rows if r["f_min"] == ""}
    containers = {"aurora-roll", "hc-roll", "aurora-nav", "hc-nav"}
    assert totals == {(c, t) for c in containers for t in ("roll", "nav", "forw")}
    curves = {(r["variant"], r["task"]) for r in rows if r["f_min"] != ""}
    assert curves == {(c, c.split("-")[1]) for c in containers}
    for container, task in curves:
        curve = [r for r in rows if (r["variant"], r["task"]) == (container, task) and r["f_min"]]
        total = next(int(r["coverage"]) for r in rows if (r["variant"], r["task"]) == (container, task)
                     and not r["f_min"])
        coverage = [int(r["coverage"]) for r in sorted(curve, key=lambda r: float(r["f_min"]))]
        assert coverage[0] == total and coverage[-1] == 0  # read at the dashed line, down to none
        assert all(a >= b for a, b in zip(coverage, coverage[1:]))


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

"""aurora report's statistics: on a real 3-seed sweep, every claim cell's p-value and
A12 are scipy's and a direct count's on the seeds' own numbers, Holm-corrected per
claim; records.csv holds every record of every run."""

import csv
import json

import numpy as np
import pytest
from scipy.stats import mannwhitneyu

from tests.helpers import aurora, reported


@pytest.fixture(scope="module")
def statistics_report(three_seed_sweep, tmp_path_factory):
    return reported(three_seed_sweep, tmp_path_factory.mktemp("report") / "three-seeds", "claims.csv")


def final_value(sweep, container, seed, quantity):
    variant, task = container.split("-")
    lines = (sweep / "runs" / f"{task}-{variant}-{seed}" / "metrics.jsonl").read_text().splitlines()
    return float(json.loads(lines[-1])[quantity])


def test_every_claim_cell_is_tested_on_the_seeds_own_numbers(statistics_report, three_seed_sweep):
    _, rows = statistics_report
    claims = {row["claim"] for row in rows}
    assert {"1", "2", "3 strict", "3 weak", "4", "3 like for like"} <= claims
    for row in rows:
        first = [float(v) for v in row["first_values"].split(";")]
        second = [float(v) for v in row["second_values"].split(";")]
        assert len(first) == len(second) == 3
        for container, values in ((row["first"], first), (row["second"], second)):
            assert values == [final_value(three_seed_sweep, container, seed, row["quantity"]) for seed in range(3)]


def test_p_values_and_a12_equal_scipys_and_a_direct_count(statistics_report):
    _, rows = statistics_report
    for row in rows:
        first = np.array([float(v) for v in row["first_values"].split(";")])
        second = np.array([float(v) for v in row["second_values"].split(";")])
        pooled = np.unique(np.concatenate([first, second])).size
        method = "exact" if pooled == 6 else "asymptotic"  # exact without ties
        expected = 1.0 if pooled == 1 else mannwhitneyu(first, second, alternative="two-sided", method=method).pvalue
        assert float(row["p"]) == pytest.approx(expected, rel=1e-12)
        wins = sum((a > b) + 0.5 * (a == b) for a in first for b in second)
        assert float(row["a12"]) == pytest.approx(wins / 9)


def test_holm_corrects_across_each_claims_cells(statistics_report):
    _, rows = statistics_report
    for claim in {row["claim"] for row in rows}:
        cells = [row for row in rows if row["claim"] == claim]
        p = [float(row["p"]) for row in cells]
        order = sorted(range(len(p)), key=lambda i: p[i])
        expected, running = [0.0] * len(p), 0.0
        for rank, index in enumerate(order):
            running = max(running, min(1.0, (len(p) - rank) * p[index]))
            expected[index] = running
        assert [float(row["p_holm"]) for row in cells] == pytest.approx(expected)
        for row in cells:
            significant = "not significantly" if float(row["p_holm"]) >= 0.05 else "significantly"
            assert row["reading"] == f"{'holds' if row['holds'] == 'True' else 'fails'} {significant}"


def test_summary_and_records_carry_the_tests_and_every_record(statistics_report, three_seed_sweep):
    out, rows = statistics_report
    summary = (out / "summary.md").read_text()
    assert "## Each claim's cells at the final budget, tested" in summary
    assert summary.count("| 3 like for like |") == sum(row["claim"] == "3 like for like" for row in rows)
    with open(out / "records.csv") as handle:
        records = list(csv.DictReader(handle))
    run_dirs = sorted((three_seed_sweep / "runs").iterdir())
    assert len(run_dirs) == 18
    for run_dir in run_dirs:
        logged = [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]
        mine = [r for r in records if r["run_dir"] == str(run_dir)]
        assert len(mine) == 3 * len(logged)  # every record, in every task's grid
        last = [r for r in mine if int(r["iteration"]) == logged[-1]["iteration"]]
        for row in last:
            assert int(row["coverage"]) == logged[-1][f"coverage/{row['grid']}"]
            assert float(row["qd_score"]) == pytest.approx(logged[-1][f"qd_score/{row['grid']}"])
        roll = next(r for r in last if r["grid"] == "roll")
        assert f"half_rolls={logged[-1]['summary/roll/half_rolls']}" in roll["summaries"]


def test_the_report_reads_each_runs_reevaluation_and_the_claims_on_corrected_coverage(tiny_sweep, tmp_path, registry):
    import shutil

    from aurora_core.algorithm import metrics
    from aurora_core.runs.reevaluation import reevaluate_run

    sweep = tmp_path / "sweep"
    shutil.copytree(tiny_sweep, sweep)
    # roll-hc-0 stays raw: the claims it decides leave the corrected reading and the
    # raw reading of the same runs alike.
    runs = [run for run in sorted((sweep / "runs").iterdir()) if run.name != "roll-hc-0"]
    for run_dir in runs:
        reevaluate_run(run_dir, registry, {"genotype": 1e-3}, samples=2)
    out = tmp_path / "report"
    result = aurora("report", str(sweep), "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    with open(out / "reevaluation.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 3 * len(runs) and {row["perturbation"] for row in rows} == {"genotype=0.001-k2-b8"}
    grids = {row["grid"] for row in rows}
    for row in rows:
        members = np.load(f"{row['run_dir']}/reevaluations/genotype=0.001-k2-b8.npz")
        archive = np.load(f"{row['run_dir']}/archive.npz")
        grid = row["grid"]
        bounds = {"nav": ((-1.25, -1.25), (1.25, 1.25), (50, 50))}.get(grid)
        if bounds is None:
            continue  # nav's grid is written out here; the others are checked through the claims file below
        assert int(row["corrected_coverage"]) == metrics.coverage(
            members[f"descriptor_median/{grid}"], members[f"fitness_median/{grid}"], *bounds
        )
        assert int(row["coverage"]) == metrics.coverage(
            archive[f"task_bd/{grid}"], archive[f"task_fitness/{grid}"], *bounds
        )
    assert grids == {"nav", "roll", "forw"}
    with open(out / "claims-corrected-genotype=0.001-k2-b8.csv") as handle:
        corrected = list(csv.DictReader(handle))
    by_run = {(row["container"], row["grid"]): float(row["corrected_coverage"]) for row in rows}
    by_raw = {(row["container"], row["grid"]): float(row["coverage"]) for row in rows}
    for cell in corrected:
        if cell["quantity"].startswith("coverage/"):
            grid = cell["quantity"].split("/")[1]
            assert float(cell["first_values"]) == by_run[(cell["first"], grid)]
    with open(out / "claims-raw-genotype=0.001-k2-b8.csv") as handle:
        raw = list(csv.DictReader(handle))
    with open(out / "claims.csv") as handle:
        every = list(csv.DictReader(handle))
    cell = ("claim", "quantity", "first", "second")
    assert [[row[k] for k in cell] for row in raw] == [[row[k] for k in cell] for row in corrected]
    assert any("hc-roll" in (row["first"], row["second"]) for row in every)
    assert not any("hc-roll" in (row["first"], row["second"]) for row in raw)
    for row in raw:
        if row["quantity"].startswith("coverage/"):
            grid = row["quantity"].split("/")[1]
            assert float(row["first_values"]) == float(by_raw[(row["first"], grid)])
    summary = (out / "summary.md").read_text()
    assert "Each claim's cells on the corrected coverage, under genotype=0.001-k2-b8 (3 runs)" in summary
    assert "## Which verdicts survive under genotype=0.001-k2-b8 (3 runs)" in summary
    assert summary.count("| survives") + summary.count("| reverses") == len(corrected)

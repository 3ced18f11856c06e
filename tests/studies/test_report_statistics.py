"""aurora report's statistics: on a real 3-seed sweep, every claim cell's p-value and
A12 are scipy's and a direct count's on the seeds' own numbers, Holm-corrected per
claim; records.csv holds every record of every run."""

import csv
import json

import numpy as np
import pytest
from scipy.stats import mannwhitneyu

from tests.helpers import assert_readings_from_files_are_the_reported, aurora, reported


@pytest.fixture(scope="module")
def statistics_report(three_seed_sweep, tmp_path_factory):
    return reported(three_seed_sweep, tmp_path_factory.mktemp("report") / "three-seeds", "claims.csv")


def final_value(sweep, container, seed, quantity):
    variant, task = container.split("-")
    lines = (sweep / "runs" / f"{task}-{variant}-{seed}" / "metrics.jsonl").read_text().splitlines()
    return float(json.loads(lines[-1])[quantity])


# Claim 2's curve readings are computed from the archives, not logged at the records.
CURVE_QUANTITIES = ("coverage_area/", "coverage_top_quarter/")
GRIDS = {"nav": ((-1.25, 1.25), 50), "roll": ((-np.pi, np.pi), 50)}


def test_every_claim_cell_is_tested_on_the_seeds_own_numbers(statistics_report, three_seed_sweep):
    _, rows = statistics_report
    claims = {row["claim"] for row in rows}
    assert {
        "1",
        "2",
        "3 strict",
        "3 weak",
        "4",
        "3 like for like",
        "2 area",
        "2 top quarter",
        "4 equivalence",
    } <= claims
    assert {"3 strict @0.1rad", "3 weak @0.1rad", "3 strict @0.25rad", "3 weak @0.25rad"} <= claims
    for row in rows:
        if row["quantity"].startswith(CURVE_QUANTITIES):
            continue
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


def holm_by_hand(p):
    order = sorted(range(len(p)), key=lambda i: p[i])
    expected, running = [0.0] * len(p), 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[index]))
        expected[index] = running
    return expected


def test_holm_corrects_across_each_claims_cells(statistics_report):
    _, rows = statistics_report
    for claim in {row["claim"] for row in rows}:
        cells = [row for row in rows if row["claim"] == claim]
        assert [float(row["p_holm"]) for row in cells] == pytest.approx(
            holm_by_hand([float(row["p"]) for row in cells])
        )
        if claim == "4 equivalence":
            continue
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


def test_the_report_reads_each_runs_reevaluation_and_the_claims_on_corrected_coverage(reevaluated_tiny_sweep, tmp_path):
    from aurora_core.algorithm import metrics

    sweep = reevaluated_tiny_sweep
    runs = [run for run in sorted((sweep / "runs").iterdir()) if run.name != "roll-hc-0"]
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


def cells_above(bd, fitness, f_min, task):
    """The coverage at f_min, counted a second way: a set of cells."""
    (low, high), n = GRIDS[task]
    return len(
        {
            tuple(min(n - 1, max(0, int(np.floor((x - low) / (high - low) * n)))) for x in b)
            for b, f in zip(bd, fitness, strict=True)
            if f > f_min
        }
    )


def test_claim_2s_area_and_top_quarter_equal_a_direct_count_under_the_curve(statistics_report, three_seed_sweep):
    from scipy.integrate import trapezoid

    _, rows = statistics_report
    archives = {run.name: np.load(run / "archive.npz") for run in (three_seed_sweep / "runs").iterdir()}
    curves = [row for row in rows if row["quantity"].startswith(CURVE_QUANTITIES)]
    assert len(curves) == 4  # nav and roll, each read two ways
    for row in curves:
        reading, task = row["quantity"].split("/")
        own = [a[f"task_fitness/{task}"] for name, a in archives.items() if name.startswith(f"{task}-")]
        low, high = float(min(f.min() for f in own)), float(max(f.max() for f in own))
        points = np.linspace(low - max(1e-6, 1e-3 * (high - low)), high, 41)
        start = points[0] + (0.75 if reading == "coverage_top_quarter" else 0.0) * (points[-1] - points[0])
        for container, values in ((row["first"], row["first_values"]), (row["second"], row["second_values"])):
            variant = container.split("-")[0]
            for seed, value in enumerate(float(v) for v in values.split(";")):
                archive = archives[f"{task}-{variant}-{seed}"]
                bd, fitness = archive[f"task_bd/{task}"], archive[f"task_fitness/{task}"]
                xs = np.concatenate([[start], points[points > start]])
                ys = [cells_above(bd, fitness, f, task) for f in xs[1:]]
                # The curve is a step function: at the quarter's start it is interpolated
                # between the points on either side, as the pre-registration says.
                before = points[points <= start][-1]
                after = points[points > start][0]
                at_start = np.interp(start, [before, after], [cells_above(bd, fitness, before, task), ys[0]])
                expected = trapezoid([at_start, *ys], xs) / (xs[-1] - xs[0])
                assert value == pytest.approx(expected, rel=1e-12)
        holds = np.median([float(v) for v in row["first_values"].split(";")]) >= np.median(
            [float(v) for v in row["second_values"].split(";")]
        )
        assert row["holds"] == str(bool(holds))


def test_claim_4s_equivalence_tests_equal_scipys_on_the_shifted_samples(statistics_report):
    _, rows = statistics_report
    equivalence = [row for row in rows if row["claim"] == "4 equivalence"]
    plain = [row for row in rows if row["claim"] == "4"]
    assert [(r["quantity"], r["first"], r["second"]) for r in equivalence] == [
        (r["quantity"], r["first"], r["second"]) for r in plain
    ]
    expected = {"below": [], "equivalent": [], "above_margin": []}

    def one_sided(a, b, alternative):
        pooled = np.concatenate([a, b])
        if np.unique(pooled).size == 1:
            return 1.0
        method = "exact" if np.unique(pooled).size == pooled.size else "asymptotic"
        return mannwhitneyu(a, b, alternative=alternative, method=method).pvalue

    for row in equivalence:
        hc = np.array([float(v) for v in row["first_values"].split(";")])
        aurora_ = np.array([float(v) for v in row["second_values"].split(";")])
        margin = 0.1 * np.median(aurora_)
        assert float(row["margin"]) == pytest.approx(margin)
        expected["below"].append(one_sided(hc, aurora_, "less"))
        expected["equivalent"].append(
            max(one_sided(hc, aurora_ - margin, "greater"), one_sided(hc, aurora_ + margin, "less"))
        )
        expected["above_margin"].append(one_sided(hc, aurora_ + margin, "greater"))
    for name, p in expected.items():
        assert [float(row[f"p_{name}"]) for row in equivalence] == pytest.approx(p, rel=1e-12)
        assert [float(row[f"p_{name}_holm"]) for row in equivalence] == pytest.approx(holm_by_hand(p))
    for row in equivalence:
        held = {name: float(row[f"p_{name}_holm"]) for name in expected}
        reading = (
            "holds significantly (below)"
            if held["below"] < 0.05
            else "holds significantly (equivalent)"
            if held["equivalent"] < 0.05
            else "fails significantly (above the margin)"
            if held["above_margin"] < 0.05
            else "undecided"
        )
        assert row["reading"] == reading


def test_claim_3_is_read_at_each_declared_threshold_on_its_own_counts(statistics_report, three_seed_sweep):
    _, rows = statistics_report
    for mark in ("@0.1rad", "@0.25rad"):
        cells = [row for row in rows if row["claim"] in (f"3 strict {mark}", f"3 weak {mark}")]
        assert cells and all(row["quantity"].endswith(mark) for row in cells)
        for row in cells:
            variant, task = row["first"].split("-")
            values = [float(v) for v in row["first_values"].split(";")]
            assert values == [final_value(three_seed_sweep, row["first"], seed, row["quantity"]) for seed in range(3)]
    primary = [row for row in rows if row["claim"] in ("3 strict", "3 weak", "3 like for like")]
    assert primary and not any("@" in row["quantity"] for row in primary)


def test_the_readings_from_the_committed_files_equal_the_reports_own(statistics_report):
    # docs/reproduction.md reads claim 2's curve and claim 4's equivalence for studies
    # reported before those readings existed, from their coverage.csv and claims.csv
    # alone; on a study reported with them, the two must agree number for number.
    out, rows = statistics_report
    with open(out / "coverage.csv") as handle:
        coverage = list(csv.DictReader(handle))
    assert assert_readings_from_files_are_the_reported(coverage, rows) >= 6

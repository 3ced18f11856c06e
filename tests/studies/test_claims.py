"""The claims against the budget, on a synthetic study whose every verdict is known."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from aurora_studies import claims
from aurora_studies.model import RunResult

BUDGETS = (100, 200, 300)


def study(values, seeds=3, extra_budget_for=None):
    """RunResults for tasks a and b; ``values[container][quantity]`` is a list over
    BUDGETS of the median value, spread by +-seed around it."""
    runs = []
    for container, quantities in values.items():
        variant, task = container.split("-")
        for seed in range(seeds):
            budgets = BUDGETS + ((400,) if container == extra_budget_for else ())
            records = []
            for index, evaluations in enumerate(budgets):
                record = {"evaluations": evaluations}
                for quantity, series in quantities.items():
                    record[quantity] = series[min(index, len(series) - 1)] + (seed - 1)
                records.append(record)
            runs.append(RunResult({}, records, {}, task, run_dir=Path(container), variant=variant, seed=seed))
    return runs


VALUES = {
    # claim 1 on a: HC beats AURORA at every budget; on b: only from the second.
    "aurora-a": {"coverage/a": [10, 20, 30], "coverage/b": [5, 5, 5], "summary/a/flips": [2, 3, 4]},
    "mes-a": {"coverage/a": [12, 18, 25], "coverage/b": [5, 5, 5], "summary/a/flips": [0, 0, 0]},
    "hc-a": {"coverage/a": [40, 50, 60], "coverage/b": [9, 9, 9], "summary/a/flips": [0, 3, 9]},
    "aurora-b": {"coverage/a": [10, 10, 10], "coverage/b": [30, 30, 30]},
    "mes-b": {"coverage/a": [1, 1, 1], "coverage/b": [20, 20, 20]},
    "hc-b": {"coverage/a": [5, 11, 50], "coverage/b": [25, 35, 45]},
}


def test_every_verdict_at_every_budget():
    table = claims.verdicts(study(VALUES))
    assert [budget for budget, _ in table] == list(BUDGETS)
    texts = [{claim: verdict.text for claim, verdict in row.items()} for _, row in table]
    # claim 1: a always; b from 200 (35 > 30).  claim 2: a at 100 fails (10 < 12), b holds.
    assert [t[1] for t in texts] == ["fails (1/2)", "holds (2/2)", "holds (2/2)"]
    assert [t[2] for t in texts] == ["fails (1/2)", "holds (2/2)", "holds (2/2)"]
    # claim 3: a's flips against hc-b, which did not record them: no cell to read.
    assert [t["3 strict"] for t in texts] == ["n/a"] * 3
    # claim 4: hc-b in a's grid (5, 11, 50 against 10, 20, 30) and hc-a in b's grid (9 against 30).
    assert [t[4] for t in texts] == ["holds (2/2)", "holds (2/2)", "fails (1/2)"]


def test_the_summary_claim_reads_strict_and_weak():
    values = {k: dict(v) for k, v in VALUES.items()}
    values["hc-b"] = {**values["hc-b"], "summary/a/flips": [0, 3, 5]}  # medians (seeds spread +-1)
    table = claims.verdicts(study(values))
    strict = [row["3 strict"].text for _, row in table]
    weak = [row["3 weak"].text for _, row in table]
    assert strict == ["holds (1/1)", "fails (0/1)", "fails (0/1)"]
    assert weak == ["holds (1/1)", "fails (0/1)", "fails (0/1)"]  # 3 > 3 is false, 4 < 5


def test_a_budget_only_some_runs_reached_is_left_out():
    table = claims.verdicts(study(VALUES, extra_budget_for="aurora-a"))
    assert [budget for budget, _ in table] == list(BUDGETS)


def test_curves_are_medians_and_quartiles_over_seeds():
    curve = claims.container_curve(study(VALUES), "hc-b", "coverage/b")
    assert curve is not None
    np.testing.assert_array_equal(curve.evaluations, BUDGETS)
    np.testing.assert_array_equal(curve.median, [25, 35, 45])
    np.testing.assert_array_equal(curve.low, [24.5, 34.5, 44.5])
    assert curve.seeds == 3


def test_crossings_are_interpolated_between_budgets():
    runs = study(VALUES)
    aurora = claims.container_curve(runs, "aurora-b", "coverage/b")
    hc = claims.container_curve(runs, "hc-b", "coverage/b")
    mes = claims.container_curve(runs, "mes-b", "coverage/b")
    assert aurora is not None and hc is not None and mes is not None
    # 30 against 25 -> 35: the lines meet half-way between 100 and 200, at 30.
    assert claims.crossings(aurora, hc) == [(150.0, 30.0)]
    assert claims.crossings(aurora, mes) == []


def test_panels_put_the_claims_container_first():
    panels = {p.title: p for p in claims.comparisons(study(VALUES))}
    assert panels["a: own-task coverage"].containers == ("aurora-a", "mes-a", "hc-a")
    assert panels["a grid: off-task HC"].containers == ("aurora-a", "hc-b")
    assert panels["a: flips"].containers == ("aurora-a", "hc-b")
    assert panels["a: flips"].claims == (3,)


def test_the_markdown_has_a_row_per_budget():
    text = claims.verdict_markdown(study(VALUES))
    assert "| 100 | fails (1/2) | fails (1/2) |" in text and "| 300 |" in text


def test_a_study_without_the_compared_containers_says_so():
    only = study({"aurora-a": VALUES["aurora-a"]})
    assert "No claim can be read" in claims.verdict_markdown(only)


@pytest.mark.parametrize("containers", [list(VALUES), ["aurora-a"]])
def test_figure_three_is_drawn_for_a_whole_study_and_for_one_container(tmp_path, containers):
    from aurora_studies.figures import budget_figure

    budget_figure(study({c: VALUES[c] for c in containers}), tmp_path / "figure3.png")
    assert (tmp_path / "figure3.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(("hc_coverage", "equivalent"), [(109, True), (111, False)])
def test_one_seed_is_read_on_its_values_with_claim_4_within_the_margin_above_aurora(hc_coverage, equivalent):
    # The paper-budget pair: AURORA on a, HC on b, one seed each (study() puts seed 0 one below).
    runs = study(
        {
            "aurora-a": {"coverage/a": [10, 20, 101], "summary/a/flips": [0, 2, 4]},
            "hc-b": {"coverage/a": [5, 11, hc_coverage + 1], "summary/a/flips": [1, 1, 1]},
        },
        seeds=1,
    )
    read = claims.untested_readings(runs)
    assert {budget for budget, _, _ in read} == {BUDGETS[-1]}
    found = {
        (str(test.claim), test.quantity): (test.first_values, test.second_values, holds) for _, test, holds in read
    }
    aurora, hc, flips = 100.0, float(hc_coverage), 3.0
    assert found == {
        ("3 strict", "summary/a/flips"): ((flips,), (0.0,), True),
        ("3 weak", "summary/a/flips"): ((flips,), (0.0,), True),
        ("4", "coverage/a"): ((hc,), (aurora,), hc <= aurora),
        ("4 equivalence", "coverage/a"): ((hc,), (aurora,), equivalent),
    }


def test_runs_that_share_no_cell_read_nothing():
    assert claims.untested_readings(study({"aurora-a": VALUES["aurora-a"]}, seeds=1)) == []


def test_each_cell_is_read_at_the_last_record_its_own_two_runs_share():
    # MeS-a stopped at the first budget: AURORA-a against HC-b is still read at the last.
    runs = study(
        {
            "aurora-a": {"coverage/a": [10, 20, 31], "summary/a/flips": [1, 2, 4]},
            "hc-b": {"coverage/a": [5, 11, 21], "summary/a/flips": [1, 1, 1]},
            "mes-a": {"coverage/a": [12]},
        },
        seeds=1,
    )
    runs = [run if run.container != "mes-a" else replace(run, records=run.records[:1]) for run in runs]
    read = {
        (str(test.claim), test.second): (budget, test.first_values)
        for budget, test, _ in claims.untested_readings(runs)
    }
    assert read[("2", "mes-a")] == (BUDGETS[0], (9.0,))  # AURORA-a's 10 at 100, one below for seed 0
    assert read[("4", "aurora-a")] == (BUDGETS[-1], (20.0,))  # HC-b's 21 at 300
    assert read[("3 weak", "hc-b")] == (BUDGETS[-1], (3.0,))

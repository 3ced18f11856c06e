"""docs/reproduction.md's, its study pages', docs/reproduction-history.md's and
docs/reevaluation.md's tables are regenerated from the committed per-study data, and
any table that differs fails, as the protocol docs' test does."""

import csv
import difflib
import json
from pathlib import Path

import numpy as np
import pytest

from aurora_studies import tables
from aurora_studies.model import paper_runs
from tests.helpers import (
    assert_readings_from_files_are_the_reported,
    planted_paper_run,
    planted_paper_run_and_long_study,
)

DOCS = Path(__file__).resolve().parents[2] / "docs"


# Each page with tables, and how many it has at least.
PAGES_WITH_TABLES = [
    ("reproduction.md", 3),
    ("studies/quick-original-rerun.md", 2),
    ("studies/quick-original-10.md", 4),
    ("studies/quick-full-10.md", 2),
    ("studies/long-original.md", 3),
    ("studies/long-full.md", 2),
    ("studies/long-original-10.md", 1),
    ("preregistrations.md", 1),
    ("reproduction-history.md", 2),
    ("reevaluation.md", 1),
]


def test_every_study_page_is_regenerated():
    studies = {f"studies/{page.name}" for page in (DOCS / "studies").glob("*.md")}
    assert studies and studies <= {page for page, _ in PAGES_WITH_TABLES}


@pytest.mark.parametrize(("page", "at_least"), PAGES_WITH_TABLES)
def test_every_marked_table_regenerates_from_its_data(page, at_least):
    text = (DOCS / page).read_text()
    assert len(tables.MARKER.findall(text)) >= at_least
    regenerated = tables.regenerated(DOCS / page)
    difference = "".join(difflib.unified_diff(text.splitlines(True), regenerated.splitlines(True), n=1))
    assert not difference, (
        f"docs/{page} differs from its data; run `python -m aurora_studies.tables docs/{page}`:\n" + difference
    )


def test_a_changed_number_is_caught(tmp_path):
    page = tmp_path / "page.md"
    data = tmp_path / "coverage.csv"
    data.write_text(
        "task,variant,seed,run_dir,f_min,coverage\n"
        "nav,aurora-nav,0,r0,,10\nnav,aurora-nav,1,r1,,12\nnav,aurora-nav,2,r2,,20\n"
    )
    page.write_text(
        "<!-- table: coverage coverage.csv -->\n"
        "| container | nav grid |\n|---|---|\n| AURORA-nav | **12 [11, 16]** |\n<!-- /table -->\n"
    )
    assert tables.regenerated(page) == page.read_text()
    page.write_text(page.read_text().replace("**12 [11, 16]**", "**13 [11, 16]**"))
    assert tables.regenerated(page) != page.read_text()


def test_the_conditions_table_reads_the_cpu_and_the_replay_check_from_the_files(tmp_path):
    def study(name, totals, cpus=()):
        folder = tmp_path / name
        folder.mkdir()
        rows = ["task,variant,seed,run_dir,f_min,coverage"]
        rows += [f"{grid},{container},{seed},r,,{total}" for (container, seed, grid), total in totals.items()]
        rows += [f"{grid},{container},{seed},r,-1.0,1" for container, seed, grid in totals]  # curve points: not totals
        (folder / "coverage.csv").write_text("\n".join(rows) + "\n")
        (folder / "cpu.csv").write_text(
            "run_dir,cpu_family,model,model_name\n"
            + "".join(f"r{i},{f},{m},AMD EPYC\n" for i, (f, m) in enumerate(cpus))
        )

    reference = {("hc-nav", "0", "nav"): 10, ("hc-nav", "1", "nav"): 12, ("aurora-nav", "0", "nav"): 5}
    reference[("mes-nav", "0", "nav")] = 7
    study("xeon", reference)
    replayed = {**reference, ("hc-nav", "1", "nav"): 13, ("aurora-nav", "0", "nav"): 6}
    replayed[("hc-nav", "2", "nav")] = 99  # a seed the reference lacks is not compared
    study("epyc", replayed, cpus=[("25", "1"), ("25", "1"), ("23", "1")])
    lines = tables.conditions_table(tmp_path / "epyc#xeon#23:1").splitlines()
    assert lines[2] == (
        "| every run on one CPU model | family 23, model 1 | 3 runs: 2 on the AMD EPYC of family 25, model 1, "
        "1 on the AMD EPYC of family 23, model 1 | **fails** |"
    )
    assert lines[3:] == [
        "| AURORA-nav gives back xeon's totals | not expected | 0 of 1 (seed 0; 1 grid each) | not required |",
        "| HC-nav gives back xeon's totals | every one | 1 of 2 (seeds 0 and 1; 1 grid each) | "
        "**fails**: seed 1 nav 13 against 12 |",
        "| MeS-nav gives back xeon's totals | every one | 1 of 1 (seed 0; 1 grid each) | holds |",
        "",
        "2 of the 3 required conditions fail: the CPU model and HC-nav's replay (seed 1).",
    ]
    study("same", reference, cpus=[("23", "1")])
    same = tables.conditions_table(tmp_path / "same#xeon#23:1").splitlines()
    assert same[2].endswith("| holds |") and "**fails**" not in "".join(same)
    assert same[-1] == "0 of the 3 required conditions fail."


def test_an_unknown_kind_is_named(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("<!-- table: verdict x.csv -->\n<!-- /table -->\n")
    with pytest.raises(
        ValueError,
        match="unknown table kind 'verdict'; kinds: coverage, tests, survival, reevaluations, leads, verdicts, "
        "coprimary, readings, budgets, conditions",
    ):
        tables.regenerated(page)


def reevaluated_run(folder, name, samples, batch, total, corrected, half_rolls, perturbation=None):
    run = folder / name
    run.mkdir(parents=True)
    components = {"task": {"name": "roll"}, "descriptor": {"name": "ae"}}
    (run / "config.json").write_text(json.dumps({"components": components, "samples": samples, "batch_size": batch}))
    roll = {
        "total": total,
        "corrected_total": corrected,
        "reproducible_total": corrected // 2,
        "mean_stay": 0.5,
        "summaries": {"half_rolls": half_rolls},
        "corrected_summaries": {"half_rolls": half_rolls - 1},
    }
    summary = {"perturbation": perturbation or {"genotype": 1e-7}, "tasks": {"roll": roll}}
    (run / "genotype=1e-07-k8-b64.json").write_text(json.dumps(summary))


def test_a_reevaluations_table_gives_each_search_s_medians_over_seeds(tmp_path):
    for seed, (total, corrected) in enumerate([(10, 6), (12, 8), (20, 10)]):
        reevaluated_run(tmp_path / "runs", f"k1-{seed}", 1, 64, total, corrected, half_rolls=seed + 3)
    reevaluated_run(tmp_path / "runs", "k8-0", 8, 8, 5, 4, half_rolls=1)
    page = tmp_path / "page.md"
    page.write_text("<!-- table: reevaluations runs -->\n<!-- /table -->\n")
    rows = tables.regenerated(page).splitlines()[3:5]
    assert rows == [
        "| AURORA-roll | 1 | 64 | 3 | 12 [11, 16] | 8 [7, 9] | 4 [3.5, 4.5] | 0.50 | 4 [3.5, 4.5] | 3 [2.5, 3.5] |",
        "| AURORA-roll | 8 | 8 | 1 | 5 [5, 5] | 4 [4, 4] | 2 [2, 2] | 0.50 | 1 [1, 1] | 0 [0, 0] |",
    ]


def test_a_reevaluations_table_refuses_mixed_perturbations(tmp_path):
    reevaluated_run(tmp_path / "runs", "a", 1, 64, 10, 6, 3)
    reevaluated_run(tmp_path / "runs", "b", 1, 64, 10, 6, 3, perturbation={"actions": 0.01})
    page = tmp_path / "page.md"
    page.write_text("<!-- table: reevaluations runs -->\n<!-- /table -->\n")
    with pytest.raises(ValueError, match="different perturbations"):
        tables.regenerated(page)


def claims_file(path, cells):
    """A claims CSV of (quantity, first median, second median, holds, p_holm) cells."""
    header = "claim,quantity,first,second,seeds_first,seeds_second,first_values,second_values,"
    header += "first_median,second_median,holds,p,p_holm,a12,reading\n"
    lines = []
    for quantity, first, second, holds, p_holm in cells:
        significance = "significantly" if p_holm < 0.05 else "not significantly"
        reading = f"{'holds' if holds else 'fails'} {significance}"
        lines.append(f"1,{quantity},hc-nav,aurora-nav,3,3,{first};{first};{first},{second};{second};{second},")
        lines[-1] += f"{first},{second},{holds},{p_holm},{p_holm},0.9,{reading}\n"
    path.write_text(header + "".join(lines))


def test_a_survival_table_names_each_cells_raw_and_corrected_verdicts(tmp_path):
    label = "genotype=1e-07-k8-b64"
    claims_file(tmp_path / f"claims-raw-{label}.csv", [("coverage/nav", 30, 20, True, 0.01)] * 3)
    claims_file(
        tmp_path / f"claims-corrected-{label}.csv",
        [
            ("coverage/nav", 28, 19, True, 0.01),
            ("coverage/nav", 25, 22, True, 0.2),
            ("coverage/nav", 18, 20, False, 0.2),
        ],
    )
    page = tmp_path / "page.md"
    page.write_text(f"<!-- table: survival claims-corrected-{label}.csv -->\n<!-- /table -->\n")
    rows = tables.regenerated(page).splitlines()[3:6]
    assert rows[0] == (
        "| 1 | coverage/nav | HC-nav | AURORA-nav | 3 / 3 | 30 vs 20 | 0.01, 0.90 | holds significantly "
        "| 28 vs 19 | 0.01, 0.90 | holds significantly | survives |"
    )
    assert rows[1].endswith("| holds not significantly | survives, no longer significant |")
    assert rows[2].endswith("| fails not significantly | reverses: now fails |")


def test_a_survival_table_needs_the_raw_reading_beside_it(tmp_path):
    claims_file(tmp_path / "claims-corrected-x.csv", [("coverage/nav", 1, 2, False, 1.0)])
    page = tmp_path / "page.md"
    page.write_text("<!-- table: survival claims-corrected-x.csv -->\n<!-- /table -->\n")
    with pytest.raises(FileNotFoundError, match="claims-raw-x.csv"):
        tables.regenerated(page)


def totals(study: str) -> dict[tuple[str, str, str], str]:
    """(grid, container, seed) -> total coverage, from a committed study's coverage.csv."""
    with open(DOCS / "reproduction" / study / "coverage.csv") as handle:
        return {(r["task"], r["variant"], r["seed"]): r["coverage"] for r in csv.DictReader(handle) if r["f_min"] == ""}


def test_the_10_seed_study_s_seeds_0_to_2_are_the_rerun_s_runs():
    # docs/studies/quick-original-10.md says the 10-seed study's first 3 seeds replay the rerun's
    # runs exactly, AURORA's included (the same CPU, one core each).
    ten, rerun = totals("quick-original-10"), totals("quick-original-rerun")
    shared = [key for key in ten if int(key[2]) < 3]
    assert len(shared) == 81
    assert {key: ten[key] for key in shared} == {key: rerun.get(key) for key in shared}


def test_the_10_seed_full_study_s_hc_and_mes_seeds_0_to_2_are_the_3_seed_study_s_runs():
    # docs/studies/quick-full-10.md says HC and MeS replay across CPUs (the 3-seed study ran on
    # an Intel Xeon, the 10-seed one on an AMD EPYC); AURORA's encoder does not.
    ten, three = totals("quick-full-10"), totals("quick-full")
    shared = [key for key in three if not key[1].startswith("aurora")]
    assert len(shared) == 54
    assert {key: ten.get(key) for key in shared} == {key: three[key] for key in shared}


def test_the_long_full_study_s_seed_0_replays_the_xeon_s_hc_and_mes_nav_and_forw():
    # docs/studies/long-full.md says long-full's seed 0, run again on the AMD EPYC, gives the
    # Intel Xeon's HC totals and MeS-nav's and MeS-forw's exactly, and that MeS-roll's
    # and AURORA's all differ (9 runs x 3 grids; seeds 1 and 2 come on top).
    epyc, xeon = totals("long-full"), totals("long-full-xeon")
    seed_0 = [key for key in epyc if key[2] == "0"]
    same = [key for key in seed_0 if key[1].startswith("hc") or key[1] in ("mes-nav", "mes-forw")]
    differ = [key for key in seed_0 if key[1] == "mes-roll" or key[1].startswith("aurora")]
    assert len(same) == 15 and len(differ) == 12
    assert {key: epyc[key] for key in same} == {key: xeon[key] for key in same}
    assert all(epyc[key] != xeon[key] for key in differ)


def test_a_verdict_counts_the_cells_that_hold_and_how_strongly():
    def cells(*readings):
        return [{"reading": reading} for reading in readings]

    assert tables.verdict_cell(cells("holds significantly", "holds significantly")) == (
        "holds (2/2; every cell significantly)"
    )
    assert tables.verdict_cell(cells("holds significantly (below)", "holds not significantly")) == (
        "holds (2/2; 1 significantly)"
    )
    assert tables.verdict_cell(cells("holds not significantly", "fails significantly")) == (
        "**fails** (1/2; 1 failing significantly)"
    )
    assert tables.verdict_cell(cells("holds significantly (equivalent)", "undecided")) == (
        "undecided (1/2 hold; 1 undecided)"
    )
    assert tables.verdict_cell(cells("fails significantly (above the margin)", "undecided")) == (
        "**fails** (0/2; 1 failing significantly, 1 undecided)"
    )


def test_a_verdict_column_names_its_runs_and_the_seeds_of_its_fullest_and_emptiest_containers(tmp_path):
    def study(name, runs):
        folder = tmp_path / name
        folder.mkdir()
        rows = ["container,seed,run_dir,iteration,evaluations"]
        for container, seed in runs:
            rows += [f"{container},{seed},r-{container}-{seed},{i},{256 * (i + 1)}" for i in (0, 1)]
        (folder / "records.csv").write_text("\n".join(rows) + "\n")
        return folder

    complete = study("complete", [(c, s) for c in ("aurora-nav", "hc-nav") for s in (0, 1, 2)])
    growing = study("growing", [("aurora-nav", 0), ("aurora-nav", 1), ("hc-nav", 0)])
    single = study("single", [("aurora-nav", 0)])
    assert tables.study_heading(complete) == "512 evaluations, 6 runs, 3 seeds"
    assert tables.study_heading(growing) == "512 evaluations, 3 runs, 1 to 2 seeds"
    assert tables.study_heading(single) == "512 evaluations, 1 run, 1 seed"


def test_the_budgets_table_puts_each_paper_record_beside_the_studies_medians(tmp_path):
    table = tables.budgets_table(planted_paper_run_and_long_study(tmp_path, [10, 20]))
    lines = table.splitlines()
    assert "| AURORA-roll | long | 1 | 384 | 1 | 20 | 3 | 2 |" in lines
    assert "| AURORA-roll | paper/roll-aurora-0 | 2 | 512 | 1 | 30 | 3 | 2 |" in lines  # the last record
    coverage, half_rolls = np.percentile([40, 50, 90], [25, 50, 75]), np.percentile([1, 2, 9], [25, 50, 75])
    expected = (
        f"| HC-nav | long | 1 | 384 | 3 | {coverage[1]:g} [{coverage[0]:g}, {coverage[2]:g}] "
        f"| {half_rolls[1]:g} [{half_rolls[0]:g}, {half_rolls[2]:g}] | 1 [1, 1] |"
    )
    assert expected in lines
    assert "| HC-nav | paper | not started | | | | | |" in lines
    assert "equals long's run of the same seed in every one of their 2 common records (iterations 0 to 1" in table


def test_the_budgets_table_says_where_a_paper_run_leaves_the_long_run_of_its_seed(tmp_path):
    table = tables.budgets_table(planted_paper_run_and_long_study(tmp_path, [10, 21]))
    assert (
        "differs from long's run of the same seed in 1 value of their 2 common records, "
        "first at iteration 1 (coverage/roll)" in table
    )


def test_long_original_10s_reported_readings_equal_those_its_files_give():
    # The verdict table recomputes the readings of studies reported before them from
    # their files; on long-original-10, reported with them, both must agree.
    study = DOCS / "reproduction" / "long-original-10"
    with open(study / "coverage.csv") as handle:
        coverage = list(csv.DictReader(handle))
    with open(study / "claims.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert assert_readings_from_files_are_the_reported(coverage, rows) == 12


def roll_records(*rows):
    """Records of (roll coverage, half-rolls, their cells), one per iteration."""
    return [
        {"coverage/roll": coverage, "summary/roll/half_rolls": half_rolls, "summary/roll/half_roll_cells": cells}
        for coverage, half_rolls, cells in rows
    ]


def planted_paper_pair(folder, hc_half_rolls):
    """A paper-budget AURORA-roll run, finished at iteration 2 of 2, and an HC-nav run
    under way at iteration 1 of 4, both seed 0; HC-nav's roll coverage is 50 at
    iteration 1, where AURORA-roll's is 40 (half-rolls 9 there, in 4 cells)."""
    planted_paper_run(folder / "paper", "roll", "ae", 2, roll_records((10, 3, 2), (40, 9, 4), (60, 12, 5)))
    planted_paper_run(
        folder / "paper", "nav", "hc", 4, roll_records((5, 0, 0), (50, hc_half_rolls, min(hc_half_rolls, 4)))
    )


@pytest.mark.parametrize("hc_half_rolls", [0, 2])
def test_the_paper_runs_are_a_verdict_column_read_at_their_last_shared_record(tmp_path, hc_half_rolls):
    planted_paper_pair(tmp_path, hc_half_rolls)
    header, _, *rows = tables.verdicts_table(tmp_path).splitlines()
    assert header == (
        "| claim | [paper](#the-papers-budget-record-by-record): 384 evaluations, 2 runs, 1 seed; "
        "HC-nav under way, at iteration 1 of 4 |"
    )
    # Read at iteration 1, the last HC-nav reached: strict needs HC-nav's 0, weak only fewer.
    half_rolls = (
        f"half rolls: AURORA-roll 9 against HC-nav {hc_half_rolls}; "
        f"half roll cells: AURORA-roll 4 against HC-nav {min(hc_half_rolls, 4)}"
    )
    strict = "holds at one seed (2/2; no test)" if hc_half_rolls == 0 else "**fails** at one seed (0/2; no test)"
    assert rows == [
        f"| 3 strict | {strict}: {half_rolls} |",
        f"| 3 weak | holds at one seed (2/2; no test): {half_rolls} |",
        # 50 > 40, but within 10 % of 40 above it is 44: neither reading holds.
        "| 4 | **fails** at one seed (0/1; no test): roll: HC-nav 50 against AURORA-roll 40 |",
        "| 4 equivalence | **fails** at one seed (0/1; no test): roll: HC-nav 50 against AURORA-roll 40 |",
    ]


def test_the_committed_paper_column_is_the_two_runs_own_records_at_the_last_they_share():
    # An independent reading of the committed records: the last iteration both runs
    # logged, and each rule applied to the two values there.
    folder = DOCS / "reproduction" / "paper-original"
    records = {
        name: {r["iteration"]: r for r in map(json.loads, (folder / name / "metrics.jsonl").read_text().splitlines())}
        for name in ("roll-aurora-0", "nav-hc-0")
    }
    shared = max(set(records["roll-aurora-0"]) & set(records["nav-hc-0"]))
    aurora, hc = records["roll-aurora-0"][shared], records["nav-hc-0"][shared]
    column = tables.paper_column(folder, paper_runs(folder))
    assert column is not None
    heading, cells = column
    assert f": {aurora['evaluations']:,} evaluations, 2 runs, 1 seed" in heading
    for suffix, claim in (("", ""), ("@0.1rad", " @0.1rad"), ("@0.25rad", " @0.25rad")):
        keys = [f"summary/roll/half_rolls{suffix}", f"summary/roll/half_roll_cells{suffix}"]
        strict = sum(aurora[k] > 0 and hc[k] == 0 for k in keys)
        weak = sum(aurora[k] > hc[k] for k in keys)
        assert cells[f"3 strict{claim}"].split(" (")[1].startswith(f"{strict}/2;")
        assert cells[f"3 weak{claim}"].split(" (")[1].startswith(f"{weak}/2;")
        assert f"AURORA-roll {aurora[keys[0]]:,} against HC-nav {hc[keys[0]]:,}" in cells[f"3 weak{claim}"]
    assert cells["4"].split(" (")[1].startswith(f"{int(hc['coverage/roll'] <= aurora['coverage/roll'])}/1;")
    within = hc["coverage/roll"] < 1.1 * aurora["coverage/roll"]
    assert cells["4 equivalence"].split(" (")[1].startswith(f"{int(within)}/1;")
    assert f"HC-nav {hc['coverage/roll']:,} against AURORA-roll {aurora['coverage/roll']:,}" in cells["4"]
    # The page's sentence on what the pair decides, against the column and the full
    # study's claim cells.
    with open(DOCS / "reproduction" / "long-original-10" / "claims.csv") as handle:
        full = [row["claim"] for row in csv.DictReader(handle)]
    decided = {claim: int(cells[claim].split(" (")[1].split("/")[1].split(";")[0]) for claim in ("3 weak", "4")}
    said = " ".join((DOCS / "reproduction.md").read_text().split())
    assert (
        f"The pair decides {decided['3 weak']} of claim 3's {full.count('3 weak')} cells at each threshold"
        f" (HC-nav's, against AURORA-roll's half-rolls and their cells) and {decided['4']} of claim 4's "
        f"{full.count('4')} (HC-nav in the roll grid)"
    ) in said


def test_a_paper_run_that_stopped_early_leaves_the_other_pairs_at_their_own_last_record(tmp_path):
    planted_paper_pair(tmp_path, 2)
    planted_paper_run(tmp_path / "paper", "roll", "mes", 4, roll_records((12, 1, 1)))
    header, _, *rows = tables.verdicts_table(tmp_path).splitlines()
    assert header.startswith(
        "| claim | [paper](#the-papers-budget-record-by-record): 256 to 384 evaluations, each pair of runs at its "
        "last shared record, 3 runs, 1 seed; HC-nav under way, at iteration 1 of 4; MeS-roll under way"
    )
    # Claim 2 at MeS-roll's one record (AURORA-roll 10 against 12); claim 4 still at HC-nav's last.
    assert "| 2 | **fails** at one seed (0/1; no test): roll: AURORA-roll 10 against MeS-roll 12 at 256 |" in rows
    assert "| 4 | **fails** at one seed (0/1; no test): roll: HC-nav 50 against AURORA-roll 40 at 384 |" in rows

"""The numbers that docs/reproduction.md and docs/reevaluation.md write in sentences,
recomputed from the committed files: each sentence must say what the data says."""

import csv
import glob
import itertools
import json
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
STUDIES = DOCS / "reproduction"


def page(name: str) -> str:
    """The page with its line breaks folded, and a block quote's line marks, so that a
    sentence can be matched whole."""
    return re.sub(r"\s+", " ", re.sub(r"(?m)^> ?", "", (DOCS / name).read_text()))


def totals(study: str) -> dict[tuple[str, str, str], int]:
    with open(STUDIES / study / "coverage.csv") as handle:
        return {
            (r["task"], r["variant"], r["seed"]): int(r["coverage"]) for r in csv.DictReader(handle) if not r["f_min"]
        }


def values(row: dict[str, str], side: str) -> list[float]:
    return [float(v) for v in row[f"{side}_values"].split(";")]


def test_the_reruns_aurora_totals_that_differ_are_counted_as_the_files_count_them():
    committed, rerun = totals("quick-original"), totals("quick-original-rerun")
    aurora = [key for key in rerun if key[1].startswith("aurora-")]
    equal = [key for key in aurora if committed[key] == rerun[key]]
    failed_runs = {key[1:] for key in aurora if committed[key] != rerun[key]}
    text = page("studies/quick-original-rerun.md")
    assert f"{len(aurora) - len(equal)} of their {len(aurora)} totals differ" in text
    [(task, variant, seed)] = equal
    assert f"only AURORA-{task} seed {seed}'s {task}-grid total ({rerun[equal[0]]}) is equal" in text
    assert f"for every one of the {len(failed_runs)} AURORA runs" in text
    assert all(committed[key] == rerun[key] for key in rerun if not key[1].startswith("aurora-"))


def test_the_half_roll_survival_under_joint_angle_noise_is_a_ratio_of_medians_and_a_per_run_range():
    with open(STUDIES / "quick-original-10" / "reevaluation.csv") as handle:
        rows = [r for r in csv.DictReader(handle) if r["grid"] == "roll" and "initial_joint" in r["perturbation"]]

    def half_rolls(pairs: str) -> float:
        return float(dict(p.split("=") for p in pairs.split(";"))["half_rolls"])

    by_container: dict[str, list[tuple[float, float]]] = {}
    for row in rows:
        by_container.setdefault(row["container"], []).append(
            (half_rolls(row["summaries"]), half_rolls(row["corrected_summaries"]))
        )
    ratios = [np.median([c for _, c in v]) / np.median([r for r, _ in v]) for v in by_container.values()]
    per_run = [c / r for v in by_container.values() for r, c in v if r > 0]
    text = page("reproduction.md")
    assert f"fall to {min(ratios):.0%} to {max(ratios):.0%} of their raw medians".replace("%", " %") in text
    assert f"per run, {min(per_run):.0%} to {max(per_run):.0%} survive".replace("%", " %") in text


def test_the_flips_sentence_gives_the_benchmarks_fractions():
    runs = {
        run["output_scale"].split()[0]: run
        for run in json.loads((ROOT / "benchmarks/results/flips.json").read_text())["runs"]
    }
    text = page("reproduction.md")
    assert (
        f"puts {runs['pi/4']['on_back_fraction']:.2%} on their backs at a uniform pi/4 against "
        f"{runs['pi/2']['on_back_fraction']:.2%} at pi/2".replace("%", " %")
        in text
    )
    assert runs["pi/8"]["on_back_fraction"] == 0 and "(none at pi/8)" in text


def test_the_seven_seed_reversals_under_genotype_noise_are_counted_from_the_claims_files():
    folder = STUDIES / "quick-original-10"
    with open(folder / "claims-raw-genotype=1e-07-k8-b64.csv") as raw_file:
        raw = list(csv.DictReader(raw_file))
    with open(folder / "claims-corrected-genotype=1e-07-k8-b64.csv") as corrected_file:
        corrected = list(csv.DictReader(corrected_file))
    rules = {
        "1": lambda a, b: a > b,
        "2": lambda a, b: a >= b,
        "3 strict": lambda a, b: a > 0 and b == 0,
        "3 weak": lambda a, b: a > b,
        "4": lambda a, b: a <= b,
        "3 like for like": lambda a, b: a > b,
    }

    def reversed_cells(seeds: int) -> set[tuple[str, str, str, str]]:
        found = set()
        for r, c in zip(raw, corrected, strict=True):
            rule = rules[r["claim"]]
            on = [
                rule(np.median(values(row, "first")[:seeds]), np.median(values(row, "second")[:seeds]))
                for row in (r, c)
            ]
            if on[0] != on[1]:
                found.add((r["claim"], r["quantity"], r["first"], r["second"]))
        return found

    at_seven, at_ten = reversed_cells(7), reversed_cells(10)
    others = at_seven - at_ten
    assert len(others) == 3 and len(at_ten) == 1
    assert ("2", "coverage/roll", "aurora-roll", "mes-roll") in others
    assert {
        ("3 like for like", f"summary/roll/{q}", "aurora-roll", "hc-roll") for q in ("half_rolls", "half_roll_cells")
    } <= others
    assert (
        "three other cells had reversed: claim 2 on roll, and AURORA-roll against HC-roll "
        "in half-rolls and in half-roll cells" in page("studies/quick-original-10.md")
    )


def test_the_smallest_p_of_the_three_seed_studies_is_what_the_correction_says():
    """The studies of 3 seeds in every cell; not a study under way that has 3 seeds in
    some of its cells for now (long-original-10)."""
    by_study: dict[str, list[dict[str, str]]] = {}
    for path in glob.glob(str(STUDIES / "*" / "claims*.csv")):
        with open(path) as handle:
            by_study.setdefault(Path(path).parent.name, []).extend(csv.DictReader(handle))
    under_way = {"long-original-10"}  # registered for 10 seeds: 3 in every cell only between seeds 2 and 3
    three_seed_studies = {
        study
        for study, rows in by_study.items()
        if study not in under_way and all(r["seeds_first"] == r["seeds_second"] == "3" for r in rows)
    }
    assert three_seed_studies == {"quick-original-rerun", "long-full"}  # as the sentence names them
    three_seed = [row for study in three_seed_studies for row in by_study[study]]
    smallest, smallest_holm = min(float(r["p"]) for r in three_seed), min(float(r["p_holm"]) for r in three_seed)
    text = page("preregistrations.md")
    assert "3-seed studies (quick-original-rerun and long-full, 3 seeds in every cell)" in text
    assert f"the smallest p is {smallest:.3g}" in text
    assert f"the smallest Holm-corrected p is {smallest_holm:.1g}" in text and smallest_holm >= 0.05


def test_the_mean_stay_sentence_spans_the_tables_nav_and_forw_stays():
    text = (DOCS / "reevaluation.md").read_text()
    stays = {
        grid: [float(s) for s in re.findall(rf"^\| [^|]*, {grid} grid \| \d+ \| \d+ / \d+ \((\d\.\d+)\)", text, re.M)]
        for grid in ("nav", "forw", "roll")
    }
    moving = stays["nav"] + stays["forw"]
    assert len(moving) == 4 and len(stays["roll"]) == 2
    folded = page("reevaluation.md")
    assert f"{min(moving):.0%} to {max(moving):.0%} of the time on average".replace("%", " %") in folded
    assert f"so {1 - max(moving):.0%} to {1 - min(moving):.0%} of the samples leave it".replace("%", " %") in folded
    assert (
        f"and {1 - max(stays['roll']):.0%} to {1 - min(stays['roll']):.0%} leave the roll cell".replace("%", " %")
        in folded
    )


def test_hc_navs_lead_over_aurora_nav_grows_with_the_budget_as_written():
    def lead(study: str) -> float:
        found = totals(study)
        hc = np.median([v for (task, variant, _), v in found.items() if task == "nav" and variant == "hc-nav"])
        aurora = np.median([v for (task, variant, _), v in found.items() if task == "nav" and variant == "aurora-nav"])
        return hc / aurora

    text = page("reproduction-history.md")
    quick, ten, long = lead("quick-original"), lead("quick-original-10"), lead("long-original")
    assert f"from {quick:.1f}x at the quick budget ({ten:.1f}x at 10 seeds) to {long:.1f}x at the long one" in text


def test_the_departure_to_the_xeon_says_what_its_records_say():
    def rows(study, container):
        with open(STUDIES / study / "records.csv") as handle:
            return {
                (r["iteration"], r["grid"]): r
                for r in csv.DictReader(handle)
                if r["container"] == container and r["seed"] == "0"
            }

    epyc, xeon = rows("long-original-10", "aurora-nav"), rows("long-original-10-xeon", "aurora-nav")
    columns = ("archive_size", "coverage", "qd_score", "best_fitness", "mean_fitness")
    keys = sorted(epyc, key=lambda key: (int(key[0]), key[1]))
    equal = sum(epyc[key][c] == xeon[key][c] for key in keys for c in columns)
    first = min(int(key[0]) for key in keys if any(epyc[key][c] != xeon[key][c] for c in columns))
    text = page("preregistrations.md")
    assert f"of its {len(keys) * len(columns)} values ({len(keys)} records) {equal} equal the EPYC's" in text
    assert f"they part from iteration {first} on" in text

    def totals_of(study, variant):
        return [totals(study)[(task, variant, "0")] for task in ("nav", "forw", "roll")]

    x, e = totals_of("long-original-10-xeon", "aurora-nav"), totals_of("long-original-10", "aurora-nav")
    assert f"nav {x[0]}, forw {x[1]:,} and roll {x[2]}, against the EPYC's {e[0]}, {e[1]:,} and {e[2]}" in text
    mes, hc = totals_of("long-original-10-xeon", "mes-nav"), totals_of("long-original-10-xeon", "hc-nav")
    assert mes == totals_of("long-original", "mes-nav") and hc == totals_of("long-original", "hc-nav")
    assert f"MeS-nav nav {mes[0]}, forw {mes[1]:,} and roll {mes[2]}" in text
    assert f"HC-nav nav {hc[0]:,}, forw {hc[1]:,} and roll {hc[2]}" in text


# The hand-written table "Each claim at each budget and amplitude": each column's
# numbers are looked up in the files of its study. The 5-seed quick sweep's half-roll
# medians survive only in the history page's table, read from its runs before they
# were lost; the older studies' half-roll medians in their trends files.
HAND_TABLE = "## Each claim at each budget and amplitude"
HAND_COLUMN_SOURCES = {
    "quick, `full` (+-pi/2), 5 seeds": (("",), "", "| container | half-rolls | their cells |"),
    "quick, `full`, 10 seeds, tested": (("quick-full-10",), "", ""),
    "quick, `original` (pi/8, pi/4), 3 seeds": (("quick-original",), "trends-quick-original", ""),
    "quick, `original`, 10 seeds, tested": (("quick-original-10",), "", ""),
    "long, `original`, 3 seeds": (("long-original",), "trends-long-original", ""),
    "long, `full`, 3 seeds": (("long-full", "long-full-xeon"), "trends-long-full", ""),
}
NUMBER = re.compile(r"-?\d[\d,]*(?:\.\d+)?")
# Numbers that name, not measure: a claim's cell count, an amplitude, a seed count.
NAMING = re.compile(r"\(\d+/\d+\)|pi/\d|\d+ seeds|seed \d+")
# "by 13 cells (351 against 338": a difference, checked as one.
DIFFERENCE = re.compile(r"by ([\d,]+) cells \(([\d,.]+) against ([\d,.]+)")
# "holding at 6 of the 9 records from 13,056 evaluations on": checked on the budget table.
HOLDING = re.compile(r"holding at (\d+) of the (\d+) records from ([\d,]+) evaluations on")


def table_after(text: str, marker: str) -> list[list[str]]:
    """The cells of the first markdown table at or after ``marker`` in ``text``: its
    header row, then its rows (the separator row left out)."""
    lines = text[text.index(marker) :].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    block = list(itertools.takewhile(lambda line: line.startswith("|"), lines[start:]))
    header, _, *rows = [[cell.strip() for cell in line.strip("|").split("|")] for line in block]
    return [header, *rows]


def number(token: str) -> float:
    return float(token.rstrip(",").replace(",", ""))


def source_numbers(studies: tuple[str, ...], trends: str, history_table: str) -> set[float]:
    """Every number a column may quote: its studies' summaries (the medians and IQR of
    every grid), the medians, per-seed values, p and A12 of their claim files, the medians of its
    trends file, and for the first sweep its history table."""
    found: set[float] = set()
    for study in studies:
        folder = STUDIES / study
        found |= {number(token) for token in NUMBER.findall((folder / "summary.md").read_text())}
        for path in folder.glob("claims*.csv"):
            with open(path) as handle:
                claim_rows = list(csv.DictReader(handle))
            for row in claim_rows:
                found |= {
                    float(row[key]) for key in ("first_median", "second_median", "p", "p_holm", "a12") if row[key]
                }
                found |= set(values(row, "first")) | set(values(row, "second"))
    if trends:
        found |= {
            float(row["value"]) for row in json.loads((ROOT / f"benchmarks/results/{trends}.json").read_text())["rows"]
        }
    if history_table:
        cells = table_after((DOCS / "reproduction-history.md").read_text(), history_table)
        found |= {number(token) for row in cells for cell in row for token in NUMBER.findall(cell)}
    return found


def quoted(token: str, found: set[float]) -> bool:
    """Whether ``token`` is one of ``found`` as written, at its own decimals."""
    decimals = len(token.split(".")[1]) if "." in token else 0
    return any(round(value, decimals) == number(token) for value in found)


def budget_rows(study: str, claim: str) -> list[tuple[int, str]]:
    """The summary's "claims against the budget" table: each record's evaluations and
    the verdict of ``claim`` ("2", "3 strict", ...)."""
    header, *rows = table_after((STUDIES / study / "summary.md").read_text(), "## The claims against the budget")
    column = next(i for i, name in enumerate(header) if name.startswith(f"{claim}:"))
    return [(int(number(row[0])), row[column]) for row in rows]


def test_every_number_of_the_hand_table_is_in_its_studys_files():
    header, *rows = table_after((DOCS / "reproduction.md").read_text(), HAND_TABLE)
    assert header[1:-1] == list(HAND_COLUMN_SOURCES) and header[-1] == "paper"
    missing = []
    for column, sources in enumerate(HAND_COLUMN_SOURCES.values(), start=1):
        found = source_numbers(*sources)
        for row in rows:
            cell = NAMING.sub("", row[column])
            for difference, first, second in DIFFERENCE.findall(cell):
                assert number(difference) == number(first) - number(second), row[column]
            for held, records, since in HOLDING.findall(cell):
                claim = row[0].split(".")[0]
                later = [
                    verdict
                    for evaluations, verdict in budget_rows(sources[0][0], claim)
                    if evaluations >= number(since)
                ]
                assert (int(held), int(records)) == (sum(v.startswith("holds") for v in later), len(later)), row[column]
            cell = HOLDING.sub("", DIFFERENCE.sub(r"(\2 against \3", cell))
            missing += [(header[column], row[0], token) for token in NUMBER.findall(cell) if not quoted(token, found)]
    assert not missing, missing


def test_a_number_of_the_hand_table_that_no_file_holds_is_caught():
    found = source_numbers(*HAND_COLUMN_SOURCES["long, `full`, 3 seeds"])
    assert quoted("2,412", found) and quoted("0.89", found)
    assert not quoted("2,413", found) and not quoted("0.88", found)


def test_the_ten_seed_full_studys_aurora_totals_differ_from_the_three_seed_studys_as_written():
    three, ten = totals("quick-full"), totals("quick-full-10")
    change = {key: (ten[key] - three[key]) / three[key] * 100 for key in three if key[1].startswith("aurora-")}
    assert len(change) == 27 and all(change.values())
    (task, variant, seed), top = max(change.items(), key=lambda item: item[1])
    low = min(change.values())
    assert (
        f"None of the 27 AURORA totals is: they differ by {low:.1f} % to +{top:.1f} % "
        f"({task}-{variant.split('-')[0]}-{seed}: {ten[task, variant, seed]} {task} cells against "
        f"{three[task, variant, seed]})"
    ) in page("studies/quick-full-10.md")


def test_the_long_study_beat_the_quick_studys_forecasts_by_the_factors_written():
    measured = totals("long-original")
    trends = json.loads((ROOT / "benchmarks/results/trends-quick-original.json").read_text())["rows"]
    factors = {}
    for row in trends:
        grid = row["quantity"].removeprefix("coverage/")
        if row["quantity"].startswith("coverage/") and row["container"].endswith(f"-{grid}"):
            median = np.median(
                [v for (task, variant, _), v in measured.items() if (task, variant) == (grid, row["container"])]
            )
            factors[row["container"]] = (median / row["trend_long"], row["trend_long"], median)
    assert len(factors) == 9
    ratios = [ratio for ratio, _, _ in factors.values()]
    top, forecast, median = factors["hc-forw"]
    assert top == max(ratios)
    assert (
        f"by {min(ratios):.1f} to {top:.1f} times (HC-forw: forecast {forecast:,.0f}, measured {median:,.0f})"
        in page("studies/long-original.md")
    )


def test_the_replay_departure_names_the_hc_container_and_seed_that_fail_it():
    xeon, epyc = totals("long-original"), totals("long-original-10")
    failing = {
        (variant, seed)
        for (task, variant, seed), total in epyc.items()
        if not variant.startswith("aurora-") and (task, variant, seed) in xeon and xeon[task, variant, seed] != total
    }
    assert failing == {("hc-forw", "1")}
    assert all(epyc[key] == xeon[key] for key in epyc if key[1:] == ("hc-forw", "0"))
    assert "it fails for HC-forw, whose seed 1 does not give back the Xeon's totals" in page("preregistrations.md")

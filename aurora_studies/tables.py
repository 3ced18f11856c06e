"""The tables of docs/reproduction.md, its study pages (docs/studies/),
docs/reproduction-history.md and docs/reevaluation.md, regenerated from the studies'
committed data.

A table sits between ``<!-- table: KIND FILE -->`` and ``<!-- /table -->``, FILE
relative to the page. Kinds:

- ``coverage``: from a study's coverage.csv, every container's total coverage in
  every grid, median [first quartile, third] over seeds, the own task's column bold;
- ``tests``: from a study's claims.csv, every claim cell at the final budget with its
  medians, p, Holm-corrected p, A12 and reading;
- ``survival``: from a study's ``claims-corrected-LABEL.csv`` and, beside it,
  ``claims-raw-LABEL.csv`` (the same re-evaluated runs' raw claims), every claim cell
  read on the raw and on the corrected coverage, and whether its verdict survives;
- ``reevaluations``: from a folder of runs' config.json and re-evaluation summary
  (``aurora reevaluate``'s JSON, one perturbation for all), each container and search
  (samples K, batch) with its own task's coverage, corrected coverage, reproducible
  cells, mean stay and half-rolls, raw and corrected, median [IQR] over seeds;
- ``verdicts``: from a folder of studies (each a subfolder with claims.csv,
  coverage.csv and records.csv), one row per claim reading (the ``readings``
  included) and one column per study, ordered by budget: how many of the claim's cells
  hold, and how many of them significantly; then a column per folder of paper-budget
  runs (config.json and metrics.jsonl each), each cell read on its two runs' values at
  the last record they share, untested (aurora_studies.claims.untested_readings); a study
  with no tested cell yet, and paper runs that decide no cell, are listed under it;
- ``coprimary``: from the same folder, each study with corrected claims, one row per
  claim reading: its verdict on raw coverage, on each perturbation's corrected
  coverage, and whether it holds on all of them;
- ``readings``: from a study folder, the cells of the readings its report predates
  (claim 2 over the curve, claim 4 as equivalence), computed from its coverage.csv and
  claims.csv (aurora_studies.claims.readings_from_files), in the ``tests`` layout;
- ``budgets``: from ``PAPER_FOLDER#STUDY,STUDY``, the roll grid at each budget for the
  registered paper runs (``PAPER_CONTAINERS``): each study's median [IQR] over seeds
  at its last record beside each paper run's records, and a sentence per paper run
  saying whether its records equal those of a study's run of the same seed and
  evaluations;
- ``leads``: a sentence, not a table, from ``coverage.csv#GRID:FIRST:SECOND``: which of
  two containers leads on its median coverage at each minimum performance of a grid,
  run by run of the same lead, so that no lead is written by hand;
- ``conditions``: from ``STUDY#REFERENCE#FAMILY:MODEL``, a study's registered
  conditions read from its files: the CPU model of every run, and per container how
  many of the reference study's totals it gives back, with a sentence counting those
  that fail.

``python -m aurora_studies.tables`` rewrites them on every page of ``PAGES``, or on the
pages it is given;
tests/docs/test_reproduction_tables.py fails on any table that differs.
"""

from __future__ import annotations

import csv
import json
import re
import sys
from pathlib import Path

import numpy as np

from aurora_core.runs import rundir
from aurora_studies.claims import CellTest, readings_from_files, untested_readings
from aurora_studies.model import (
    BUDGET_GRID,
    CLAIMS_CORRECTED,
    CLAIMS_RAW,
    PAPER_CONTAINERS,
    RunResult,
    container_label,
    final_records,
    paper_runs,
    summaries_of,
)
from aurora_studies.sweep import variant_of

MARKER = re.compile(r"(<!-- table: (\w+) (\S+) -->\n)(.*?)(<!-- /table -->)", re.S)


def number(value: float) -> str:
    """A count as the docs write it: thousands separated, no trailing zeros."""
    return f"{value:,.2f}".rstrip("0").rstrip(".")


def _quartiles(values: list[float]) -> str:
    low, median, high = np.percentile(np.asarray(values, float), [25, 50, 75])
    return f"{number(median)} [{number(low)}, {number(high)}]"


def coverage_table(path: Path) -> str:
    with open(path) as handle:
        rows = [row for row in csv.DictReader(handle) if row["f_min"] == ""]
    tasks = list(dict.fromkeys(row["task"] for row in rows))
    order = {"aurora": 0, "mes": 1, "hc": 2}
    containers = sorted(
        dict.fromkeys(row["variant"] for row in rows),
        key=lambda c: (
            tasks.index(c.partition("-")[2].split("@")[0])
            if c.partition("-")[2].split("@")[0] in tasks
            else len(tasks),
            order.get(c.partition("-")[0], 3),
            c,
        ),
    )
    lines = ["| container | " + " | ".join(f"{task} grid" for task in tasks) + " |", "|---|" + "---|" * len(tasks)]
    for container in containers:
        own = container.partition("-")[2].split("@")[0]
        cells = []
        for task in tasks:
            values = [float(r["coverage"]) for r in rows if r["variant"] == container and r["task"] == task]
            text = _quartiles(values) if values else ""
            cells.append(f"**{text}**" if task == own and text else text)
        lines.append(f"| {container_label(container)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _claim_rows(path: Path) -> list[dict[str, str]]:
    with open(path) as handle:
        return list(csv.DictReader(handle))


def _values(row: dict[str, str], side: str) -> list[float]:
    return [float(value) for value in row[f"{side}_values"].split(";")]


def tests_table(path: Path) -> str:
    rows = _claim_rows(path)
    lines = [
        "| claim | quantity | first | median [IQR] | second | median [IQR] | p | Holm p | A12 | reading |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [_test_line(row) for row in rows]
    return "\n".join(lines) + "\n"


def _test_line(row: dict[str, str], *extra: str) -> str:
    """One claim cell as a row of the ``tests`` layout, ``extra`` columns before its reading."""
    first, second = _values(row, "first"), _values(row, "second")
    cells = [
        row["claim"],
        row["quantity"],
        container_label(row["first"]),
        _quartiles(first),
        container_label(row["second"]),
        _quartiles(second),
        f"{float(row['p']):.3g}",
        f"{float(row['p_holm']):.3g}",
        f"{float(row['a12']):.2f}",
        *extra,
        row["reading"],
    ]
    return "| " + " | ".join(cells) + " |"


def survival(raw: dict[str, str], corrected: dict[str, str]) -> str:
    """Whether a cell's verdict survives the correction: the same holds-or-fails and
    the same significance; else what changed."""
    if raw["reading"] == corrected["reading"]:
        return "survives"
    if raw["holds"] != corrected["holds"]:
        return f"reverses: now {corrected['reading'].split()[0]}"
    significant = not corrected["reading"].endswith("not significantly")
    return f"survives, {'now' if significant else 'no longer'} significant"


def survival_table(path: Path) -> str:
    if not path.name.startswith(CLAIMS_CORRECTED):
        raise ValueError(f"{path}: a survival table reads a {CLAIMS_CORRECTED}LABEL.csv")
    raw_path = path.with_name(CLAIMS_RAW + path.name.removeprefix(CLAIMS_CORRECTED))
    key = ("claim", "quantity", "first", "second")
    raw = {tuple(row[k] for k in key): row for row in _claim_rows(raw_path)}
    lines = [
        "| claim | quantity | first | second | seeds | raw medians | raw Holm p, A12 | raw reading "
        "| corrected medians | corrected Holm p, A12 | corrected reading | verdict |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in _claim_rows(path):
        before = raw.get(tuple(row[k] for k in key))
        if before is None:
            raise ValueError(f"{raw_path}: no raw cell for {', '.join(row[k] for k in key)} of {path.name}")
        cells = [row["claim"], row["quantity"], container_label(row["first"]), container_label(row["second"])]
        cells.append(f"{row['seeds_first']} / {row['seeds_second']}")
        for reading in (before, row):
            cells += [
                f"{number(float(reading['first_median']))} vs {number(float(reading['second_median']))}",
                f"{float(reading['p_holm']):.3g}, {float(reading['a12']):.2f}",
                reading["reading"],
            ]
        lines.append("| " + " | ".join([*cells, survival(before, row)]) + " |")
    return "\n".join(lines) + "\n"


def _reevaluated_runs(folder: Path) -> list[tuple[rundir.StoredConfig, dict]]:
    """Each run folder's (config, re-evaluation summary); all under one perturbation."""
    runs = []
    for run in sorted(path for path in folder.iterdir() if path.is_dir()):
        summaries = sorted(path for path in run.glob("*.json") if path.name != rundir.CONFIG)
        if len(summaries) != 1:
            raise ValueError(f"{run}: expected one re-evaluation summary beside config.json, found {len(summaries)}")
        runs.append((rundir.read_stored_config(run), json.loads(summaries[0].read_text())))
    perturbations = {json.dumps(summary["perturbation"], sort_keys=True) for _, summary in runs}
    if len(perturbations) != 1:
        raise ValueError(f"{folder}: the runs were re-evaluated under different perturbations: {sorted(perturbations)}")
    return runs


def reevaluations_table(folder: Path) -> str:
    # (container, samples, batch) -> each seed's (own task's summary, roll's summary)
    groups: dict[tuple[str, int, int], list[tuple[dict, dict]]] = {}
    for stored, summary in _reevaluated_runs(folder):
        task = str(stored.task)
        container = f"{variant_of(str(stored.component('descriptor')))}-{task}"
        search = (container, stored.samples, stored.batch_size)
        groups.setdefault(search, []).append((summary["tasks"][task], summary["tasks"].get("roll", {})))
    lines = [
        "| container | samples K | batch | seeds | coverage | corrected | reproducible cells | mean stay "
        "| half-rolls | corrected half-rolls |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for (container, samples, batch), runs in sorted(groups.items()):
        own = [own for own, _ in runs]
        half_rolls = [roll.get("summaries", {}).get("half_rolls") for _, roll in runs]
        corrected_half_rolls = [roll.get("corrected_summaries", {}).get("half_rolls") for _, roll in runs]
        cells = [
            _quartiles([run["total"] for run in own]),
            _quartiles([run["corrected_total"] for run in own]),
            _quartiles([run["reproducible_total"] for run in own]),
            f"{np.median([run['mean_stay'] for run in own]):.2f}",
            _quartiles(half_rolls) if None not in half_rolls else "",
            _quartiles(corrected_half_rolls) if None not in corrected_half_rolls else "",
        ]
        search = f"| {container_label(container)} | {samples} | {batch} | {len(runs)} | "
        lines.append(search + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def leads_sentence(source: Path) -> str:
    """Who leads where along a grid's coverage curve: ``coverage.csv#GRID:FIRST:SECOND``."""
    path, _, selection = str(source).partition("#")
    grid, first, second = selection.split(":")
    with open(path) as handle:
        rows = [row for row in csv.DictReader(handle) if row["task"] == grid and row["f_min"] != ""]
    points = sorted({float(row["f_min"]) for row in rows})

    def median(container: str, f_min: float) -> float:
        return float(
            np.median([int(r["coverage"]) for r in rows if r["variant"] == container and float(r["f_min"]) == f_min])
        )

    runs: list[tuple[str, list[tuple[float, float, float]]]] = []
    for f_min in points:
        a, b = median(first, f_min), median(second, f_min)
        leader = first if a > b else second if b > a else ""
        if not runs or runs[-1][0] != leader:
            runs.append((leader, []))
        runs[-1][1].append((f_min, a, b))
    seeds = len({row["seed"] for row in rows if row["variant"] == first})

    def at(f_min: float) -> str:
        return f"{round(f_min, 2) + 0.0:.2f}"  # + 0.0: no "-0.00"

    parts = []
    for leader, where in runs:
        span = f"at {at(where[0][0])}" if len(where) == 1 else f"from {at(where[0][0])} to {at(where[-1][0])}"
        f_min, a, b = where[0]
        if not leader:
            parts.append(f"they tie {span} ({number(a)})")
        else:
            mine, theirs = (a, b) if leader == first else (b, a)
            parts.append(
                f"{container_label(leader)} leads {span} ({number(mine)} against {number(theirs)} at {at(f_min)})"
            )
    return (
        f"In the {grid} grid, on medians over {seeds} seeds at each of its {len(points)} minimum performances: "
        + "; ".join(parts)
        + ".\n"
    )


def _study_budget(study: Path) -> tuple[int, int]:
    """(evaluations at the last record, most seeds of any container) of a study's
    records.csv."""
    evaluations, seeds = _study_size(study)
    return evaluations, max(seeds.values())


def _study_size(study: Path) -> tuple[int, dict[str, int]]:
    """(evaluations at the last record, seeds of each container) of a study's records.csv."""
    with open(study / "records.csv") as handle:
        rows = list(csv.DictReader(handle))
    runs = {(row["container"], row["seed"]) for row in rows}
    seeds = {container: sum(1 for c, _ in runs if c == container) for container, _ in runs}
    return max(int(row["evaluations"]) for row in rows), seeds


def study_heading(study: Path) -> str:
    """A study's budget and size as a verdict column names them: "64,256 evaluations, 27
    runs, 3 seeds", or "..., 11 runs, 1 to 2 seeds" while some containers have fewer."""
    evaluations, seeds = _study_size(study)
    fewest, most = min(seeds.values()), max(seeds.values())
    spread = f"{fewest} to {most}" if fewest != most else str(most)
    spread += " seed" if most == 1 else " seeds"
    runs = sum(seeds.values())
    return f"{number(evaluations)} evaluations, {runs} run{'s' if runs != 1 else ''}, {spread}"


def verdict_cell(rows: list[dict[str, str]]) -> str:
    """A claim's verdict in one study from its cells' readings: held is a reading that
    starts with "holds" (for an equivalence cell: significantly below or within the
    margin), significant one without "not"; an equivalence cell that no one-sided test
    decides is undecided, and a claim whose other cells all hold is undecided too."""
    held = [row["reading"].startswith("holds") for row in rows]
    significant = [" significantly" in row["reading"] and "not significantly" not in row["reading"] for row in rows]
    cells, holding = len(rows), sum(held)
    if holding == cells:
        strong = sum(significant)
        how = (
            "every cell significantly"
            if strong == cells
            else f"{strong} significantly"
            if strong
            else "none significantly"
        )
        return f"holds ({holding}/{cells}; {how})"
    strong = sum(s for h, s in zip(held, significant, strict=True) if not h)
    undecided = sum(row["reading"] == "undecided" for row in rows)
    if not strong and undecided == cells - holding:
        return f"undecided ({holding}/{cells} hold; {undecided} undecided)"
    also = f", {undecided} undecided" if undecided else ""
    return f"**fails** ({holding}/{cells}; {strong} failing significantly{also})"


def _study_rows(study: Path) -> list[dict[str, str]]:
    """A study's claim cells: its claims.csv, and the readings its files give that its
    report predates (claim 2 over the curve, claim 4 as equivalence)."""
    rows = _claim_rows(study / "claims.csv")
    with open(study / "coverage.csv") as handle:
        coverage = list(csv.DictReader(handle))
    known = {row["claim"] for row in rows}
    later = [test for test in readings_from_files(coverage, rows) if str(test.claim) not in known]
    return rows + [
        {
            "claim": str(test.claim),
            "quantity": test.quantity,
            "first": test.first,
            "second": test.second,
            "first_values": ";".join(repr(v) for v in test.first_values),
            "second_values": ";".join(repr(v) for v in test.second_values),
            "p": repr(test.p),
            "p_holm": repr(test.p_holm),
            "a12": repr(test.a12),
            "reading": test.reading,
            "equivalence": ""
            if test.equivalence_holm is None
            else f"{test.equivalence_holm.margin:.3g}: {test.equivalence_holm.below:.3g}, "
            f"{test.equivalence_holm.equivalent:.3g}, {test.equivalence_holm.above_margin:.3g}",
        }
        for test in later
    ]


def readings_table(study: Path) -> str:
    """The cells of the readings a study's report predates, from its files."""
    with open(study / "claims.csv") as handle:
        known = {row["claim"] for row in csv.DictReader(handle)}
    lines = [
        "| claim | quantity | first | median [IQR] | second | median [IQR] | p | Holm p | A12 "
        "| margin: Holm p below, equivalent, above it | reading |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [_test_line(row, row["equivalence"]) for row in _study_rows(study) if row["claim"] not in known]
    return "\n".join(lines) + "\n"


def _studies_by_budget(folder: Path, corrected_only: bool = False) -> list[Path]:
    """A folder's studies with claims.csv (and, with ``corrected_only``, corrected claims
    too), by budget: evaluations, then the most seeds of any container, then name."""
    return sorted(
        (
            study
            for study in folder.iterdir()
            if (study / "claims.csv").is_file() and (not corrected_only or any(study.glob(f"{CLAIMS_CORRECTED}*.csv")))
        ),
        key=lambda study: (_study_budget(study), study.name),
    )


def paper_column(folder: Path, paper: dict[str, tuple[Path, list[dict]]]) -> tuple[str, dict[str, str]] | None:
    """A folder of paper-budget runs (``paper``: model.paper_runs of ``folder``) as a
    verdict column: its heading, and per claim reading its runs decide, how many of the
    cells hold on the medians over its seeds, each cell at the last record its two runs
    share, with those medians (no test: one seed each); None when they decide none."""
    runs, under_way = [], []
    for container, (run, records) in paper.items():
        config = json.loads((run / "config.json").read_text())
        variant, task = container.split("-", 1)
        runs.append(RunResult({}, records, {}, task, run_dir=run, variant=variant, seed=int(config["seed"])))
        if records[-1]["iteration"] < config["iterations"]:
            under_way.append(
                f"{container_label(container)} under way, at iteration "
                f"{number(records[-1]['iteration'])} of {number(config['iterations'])}"
            )
    read = untested_readings(runs)
    if not read:
        return None
    budgets = sorted({evaluations for evaluations, _, _ in read})
    seeds = len({run.seed for run in runs})
    seed_text = f"{seeds} seed{'s' if seeds != 1 else ''}"
    shared = (
        f"{number(budgets[0])} evaluations"
        if len(budgets) == 1
        else f"{number(budgets[0])} to {number(budgets[-1])} evaluations, each pair of runs at its last shared record"
    )
    heading = (
        f"[{folder.name}](#the-papers-budget-record-by-record): {shared}, "
        f"{len(runs)} runs, {seed_text}" + "".join(f"; {text}" for text in under_way)
    )
    on = "at one seed" if seeds == 1 else f"on the medians of {seed_text}"
    by_claim: dict[str, list[tuple[int, CellTest, bool]]] = {}
    for evaluations, test, holds in read:
        by_claim.setdefault(str(test.claim), []).append((evaluations, test, holds))
    cells = {}
    for claim, found in by_claim.items():
        holding = sum(holds for _, _, holds in found)
        values = "; ".join(
            f"{test.quantity.rpartition('/')[2].replace('_', ' ')}: {container_label(test.first)} "
            f"{number(np.median(test.first_values))} against {container_label(test.second)} "
            f"{number(np.median(test.second_values))}" + (f" at {number(evaluations)}" if len(budgets) > 1 else "")
            for evaluations, test, _ in found
        )
        verdict = "holds" if holding == len(found) else "**fails**"
        cells[claim] = f"{verdict} {on} ({holding}/{len(found)}; no test): {values}"
    return heading, cells


def verdicts_table(folder: Path) -> str:
    studies = _studies_by_budget(folder)
    tested = {study: _study_rows(study) for study in studies}
    columns: list[tuple[str, dict[str, str]]] = []
    notes = []
    for study in studies:
        if not tested[study]:
            evaluations, _ = _study_budget(study)
            with open(study / "records.csv") as handle:
                runs = len({row["run_dir"] for row in csv.DictReader(handle)})
            notes.append(
                f"{study.name}: no claim cell yet ({runs} run(s) reported, {number(evaluations)} evaluations each)"
            )
            continue
        claims = dict.fromkeys(row["claim"] for row in tested[study])
        cells = {claim: verdict_cell([row for row in tested[study] if row["claim"] == claim]) for claim in claims}
        columns.append((f"[{study.name}]({folder.name}/{study.name}/summary.md): {study_heading(study)}", cells))
    for paper in sorted({metrics.parents[1] for metrics in folder.glob("*/*/metrics.jsonl")} - set(studies)):
        runs = paper_runs(paper)
        column = paper_column(paper, runs)
        if column is not None:
            columns.append(column)
            continue
        for run, records in runs.values():
            total = json.loads((run / "config.json").read_text())["iterations"]
            notes.append(
                f"{paper.name}/{run.name}: one run, recorded to iteration "
                f"{number(records[-1]['iteration'])} of {number(total)}, no claim read"
            )
    claims = list(dict.fromkeys(claim for _, cells in columns for claim in cells))
    lines = ["| claim | " + " | ".join(heading for heading, _ in columns) + " |", "|---" * (len(columns) + 1) + "|"]
    lines += [
        f"| {claim} | " + " | ".join(cells.get(claim, "not read") for _, cells in columns) + " |" for claim in claims
    ]
    return "\n".join(lines) + "\n" + "".join(f"\n- {note}" for note in notes) + ("\n" if notes else "")


def coprimary_table(folder: Path) -> str:
    """Each study with corrected claims (``claims-corrected-LABEL.csv``): every claim's
    verdict on raw coverage and on the corrected coverage of each perturbation, and
    whether it holds on all of them, the registration's rule for a claim to hold."""
    studies = _studies_by_budget(folder, corrected_only=True)
    labels = sorted(
        {
            path.stem.removeprefix(CLAIMS_CORRECTED)
            for study in studies
            for path in study.glob(f"{CLAIMS_CORRECTED}*.csv")
        }
    )
    lines = [
        "| study | claim | raw | " + " | ".join(f"corrected, {label}" for label in labels) + " | on every coverage |",
        "|---" * (len(labels) + 4) + "|",
    ]
    for study in studies:
        readings = [_study_rows(study)] + [
            _claim_rows(path) if (path := study / f"{CLAIMS_CORRECTED}{label}.csv").is_file() else []
            for label in labels
        ]
        claims = dict.fromkeys(row["claim"] for rows in readings for row in rows)
        name = f"[{study.name}]({folder.name}/{study.name}/summary.md): {study_heading(study)}"
        for claim in claims:
            cells = [
                verdict_cell(picked) if (picked := [r for r in rows if r["claim"] == claim]) else "not read"
                for rows in readings
            ]
            read = [cell for cell in cells if cell != "not read"]
            everywhere = (
                "**does not hold**"
                if not all(cell.startswith("holds") for cell in read)
                else "holds"
                if len(read) == len(cells)
                else "not read on every coverage"
            )
            lines.append(f"| {name} | {claim} | " + " | ".join(cells) + f" | {everywhere} |")
            name = ""
    return "\n".join(lines) + "\n"


# The records of a paper run that its table shows, beside its last.
TREND_ITERATIONS = (50, 500, 1_000, 2_000, 3_000, 5_000, 7_500, 10_000, 12_500, 15_000)
_GRID_FIELDS = ("coverage", "qd_score", "best_fitness", "mean_fitness")


def _replay_sentence(container: str, run: Path, records: list[dict], study: Path) -> str:
    """Whether a paper run's records equal, up to the study's end, those of the study's
    run of the same container and seed, where that run made the same evaluations at each
    iteration (the long preset is the paper's, shortened); "" where there is none."""
    seed = str(json.loads((run / "config.json").read_text())["seed"])
    with open(study / "records.csv") as handle:
        rows = [row for row in csv.DictReader(handle) if row["container"] == container and row["seed"] == seed]
    by_iteration = {record["iteration"]: record for record in records}
    if not rows or any(
        int(row["evaluations"]) != by_iteration.get(int(row["iteration"]), {}).get("evaluations") for row in rows
    ):
        return ""  # another batch or initial population: the runs are not the same search
    compared, differences = set(), []
    for row in rows:  # each has its record: the check above
        record = by_iteration[int(row["iteration"])]
        compared.add(int(row["iteration"]))
        grid = row["grid"]
        mine = {f"{field}/{grid}": float(row[field]) for field in _GRID_FIELDS}
        mine["archive_size"] = float(row["archive_size"])
        mine |= {f"summary/{grid}/{key}": value for key, value in summaries_of(row["summaries"]).items()}
        differences += [(int(row["iteration"]), key) for key, value in mine.items() if float(record[key]) != value]
    label = f"{run.parent.name}/{run.name} ({container_label(container)} seed {seed})"
    if not differences:
        return (
            f"{label} equals {study.name}'s run of the same seed in every one of their {len(compared)} common "
            f"records (iterations {number(min(compared))} to {number(max(compared))}: the archive size, and each "
            "grid's coverage, QD score, best and mean fitness and half-roll counts).\n"
        )
    iteration, key = min(differences)
    return (
        f"{label} differs from {study.name}'s run of the same seed in {len(differences)} "
        f"value{'s' if len(differences) != 1 else ''} of their "
        f"{len(compared)} common records, first at iteration {number(iteration)} ({key}).\n"
    )


def _median_and_quartiles(values: list[float]) -> str:
    """median [IQR] over seeds; one seed's value alone."""
    return number(values[0]) if len(values) == 1 else _quartiles(values)


def budgets_table(source: Path) -> str:
    """``PAPER_FOLDER#STUDY,STUDY``: the roll grid at each budget, each paper run's
    records beside the studies' medians [IQR] over seeds at their last record."""
    folder, _, names = str(source).partition("#")
    studies = [Path(folder).parent / name for name in names.split(",")]
    paper = paper_runs(Path(folder))
    lines = [
        "| container | where | iteration | evaluations | seeds | roll coverage | half-rolls (0.5 rad) | their cells |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for container in PAPER_CONTAINERS:
        for study in studies:
            rows = final_records(study, container, BUDGET_GRID)
            if not rows:
                continue
            last = int(rows[0]["evaluations"])
            summaries = [summaries_of(row["summaries"]) for row in rows]
            cells = [
                _median_and_quartiles([float(row["coverage"]) for row in rows]),
                _median_and_quartiles([s["half_rolls"] for s in summaries]),
                _median_and_quartiles([s["half_roll_cells"] for s in summaries]),
            ]
            lines.append(
                f"| {container_label(container)} | {study.name} | {number(int(rows[0]['iteration']))} "
                f"| {number(last)} | {len(rows)} | " + " | ".join(cells) + " |"
            )
        if container not in paper:
            lines.append(f"| {container_label(container)} | {Path(folder).name} | not started | | | | | |")
            continue
        run, records = paper[container]
        shown = [r for r in records if r["iteration"] in TREND_ITERATIONS]
        if records[-1] not in shown:
            shown.append(records[-1])
        for record in shown:
            lines.append(
                f"| {container_label(container)} | {Path(folder).name}/{run.name} | {number(record['iteration'])} "
                f"| {number(record['evaluations'])} | 1 | {number(record[f'coverage/{BUDGET_GRID}'])} "
                f"| {number(record[f'summary/{BUDGET_GRID}/half_rolls'])} "
                f"| {number(record[f'summary/{BUDGET_GRID}/half_roll_cells'])} |"
            )
    sentences = [
        _replay_sentence(container, run, records, study)
        for container, (run, records) in paper.items()
        for study in studies
    ]
    return "\n".join(lines) + "\n" + "".join(f"\n{sentence}" for sentence in sentences if sentence)


def _final_totals(path: Path) -> dict[tuple[str, str, str], int]:
    """(container, seed, grid) -> total coverage, from a study's coverage.csv."""
    with open(path) as handle:
        return {
            (r["variant"], r["seed"], r["task"]): int(r["coverage"]) for r in csv.DictReader(handle) if r["f_min"] == ""
        }


def _seeds_text(seeds: list[int]) -> str:
    """Seeds as a sentence names them: seed 0, seeds 0 and 1, seeds 0 to 2."""
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"seeds {seeds[0]} to {seeds[-1]}"
    if len(seeds) == 1:
        return f"seed {seeds[0]}"
    return "seeds " + ", ".join(map(str, seeds[:-1])) + f" and {seeds[-1]}"


def conditions_table(source: Path) -> str:
    """A study's registered conditions, each read from its files:
    ``STUDY#REFERENCE#FAMILY:MODEL``. The CPU model of every reported run (cpu.csv)
    against the registered one, and the replay check per container: how many of the
    REFERENCE study's totals (its coverage.csv, each seed both studies have, each grid)
    the study gives back. HC and MeS are expected to give back every one; AURORA, whose
    encoder's sums XLA compiles for the CPU it runs on, is not."""
    path, reference, registered = str(source).split("#")
    study = Path(path)
    family, model = registered.split(":")
    with open(study / "cpu.csv") as handle:
        cpus = [(r["model_name"], r["cpu_family"], r["model"]) for r in csv.DictReader(handle)]
    found = ", ".join(
        f"{count} on the {name} of family {f}, model {m}"
        for (name, f, m), count in sorted(
            ((cpu, cpus.count(cpu)) for cpu in set(cpus)), key=lambda item: (-item[1], item[0])
        )
    )
    on_registered = all((f, m) == (family, model) for _, f, m in cpus)
    lines = [
        "| condition | registered | found | reading |",
        "|---|---|---|---|",
        f"| every run on one CPU model | family {family}, model {model} | {len(cpus)} runs: {found} | "
        + ("holds" if on_registered else "**fails**")
        + " |",
    ]
    failing = [] if on_registered else ["the CPU model"]
    mine, theirs = _final_totals(study / "coverage.csv"), _final_totals(study.parent / reference / "coverage.csv")
    shared = [key for key in mine if key in theirs]
    containers = sorted({key[0] for key in shared}, key=lambda c: (c.partition("-")[2], c))
    required = 1 + sum(not container.startswith("aurora-") for container in containers)  # the CPU, each replay
    for container in containers:
        keys = sorted((key for key in shared if key[0] == container), key=lambda k: (int(k[1]), k[2]))
        seeds, grids = sorted({int(key[1]) for key in keys}), len({key[2] for key in keys})
        compared = f"{_seeds_text(seeds)}; {grids} grid{'s' if grids != 1 else ''} each"
        differing = [key for key in keys if mine[key] != theirs[key]]
        expected = not container.startswith("aurora-")
        if not expected:
            reading = "not required"
        elif not differing:
            reading = "holds"
        else:
            reading = "**fails**: " + "; ".join(
                f"seed {seed} {grid} {number(mine[c, seed, grid])} against {number(theirs[c, seed, grid])}"
                for c, seed, grid in differing
            )
            failing.append(
                f"{container_label(container)}'s replay ({_seeds_text(sorted({int(k[1]) for k in differing}))})"
            )
        lines.append(
            f"| {container_label(container)} gives back {reference}'s totals | "
            + ("every one" if expected else "not expected")
            + f" | {len(keys) - len(differing)} of {len(keys)} ({compared}) | {reading} |"
        )
    listed = " and ".join(failing) if len(failing) < 3 else ", ".join(failing[:-1]) + f", and {failing[-1]}"
    verdict = f"{len(failing)} of the {required} required conditions fail" + (f": {listed}." if failing else ".")
    return "\n".join(lines) + "\n\n" + verdict + "\n"


KINDS = {
    "coverage": coverage_table,
    "tests": tests_table,
    "survival": survival_table,
    "reevaluations": reevaluations_table,
    "leads": leads_sentence,
    "verdicts": verdicts_table,
    "coprimary": coprimary_table,
    "readings": readings_table,
    "budgets": budgets_table,
    "conditions": conditions_table,
}


def regenerated(page: Path) -> str:
    """The page with every marked table rebuilt from its file."""
    text = page.read_text()

    def rebuild(match: re.Match) -> str:
        kind, source = match.group(2), match.group(3)
        if kind not in KINDS:
            raise ValueError(f"{page}: unknown table kind {kind!r}; kinds: {', '.join(KINDS)}")
        return match.group(1) + KINDS[kind](page.parent / source) + match.group(5)

    return MARKER.sub(rebuild, text)


PAGES = (
    "docs/reproduction.md",
    "docs/studies/*.md",
    "docs/preregistrations.md",
    "docs/reproduction-history.md",
    "docs/reevaluation.md",
)


def main(argv: list[str]) -> int:
    """Rewrite the tables of the pages named, or of every page of PAGES."""
    for name in argv or [str(page) for pattern in PAGES for page in sorted(Path().glob(pattern))]:
        page = Path(name)
        page.write_text(regenerated(page))
        print(f"rewrote the tables of {page}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

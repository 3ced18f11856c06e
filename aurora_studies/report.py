"""``aurora report``: a study's files from its run directories (aurora_studies.model):
coverage.csv, every container's coverage given minimum performance in every task's
grid (docs/experiments.md), records.csv, claims.csv, the figures and summary.md.
How a run is found and named after its container: aurora_studies.model.
"""

from __future__ import annotations

import csv
import io
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.grids import Grid
from aurora_core.runs import rundir
from aurora_studies import claims, compact, figures, tables
from aurora_studies.model import (
    CLAIMS_CORRECTED,
    CLAIMS_RAW,
    LeftOut,
    RunResult,
    summaries_cell,
    survey,
    task_grids,
    thresholds,
)

CSV_COLUMNS = ("task", "variant", "seed", "run_dir", "f_min", "coverage")


def coverage_rows(runs: list[RunResult], grids: dict[str, Grid]) -> list[dict[str, Any]]:
    """The rows of coverage.csv: for every run and every task, the total coverage
    (``f_min`` None) and the coverage at each of that task's minimum performances, in
    the task the run optimised and in every other (off-task) grid alike."""
    curves = {task: thresholds(runs, task) for task in grids}
    rows = []
    for run in runs:
        for task, grid in grids.items():
            bd, fitness = run.arrays[task_bd_key(task)], run.arrays[task_fitness_key(task)]
            base = {"task": task, "variant": run.container, "seed": run.seed, "run_dir": str(run.run_dir)}
            rows.append(
                {**base, "f_min": None, "coverage": metrics.coverage(bd, fitness, grid.low, grid.high, grid.shape)}
            )
            for f_min, value in zip(
                curves[task],
                metrics.coverage_curve(bd, fitness, grid.low, grid.high, grid.shape, curves[task]),
                strict=True,
            ):
                rows.append({**base, "f_min": float(f_min), "coverage": value})
    return rows


def write_csv(rows: list[dict[str, Any]], path: Path) -> None:
    def line(row):
        return {**row, "f_min": "" if row["f_min"] is None else repr(row["f_min"])}

    rundir.replace_atomically(path, lambda handle: handle.write(_csv_text([line(r) for r in rows]).encode()))


def _csv_text(rows: list[dict[str, Any]]) -> str:
    fields: list[str] = list(CSV_COLUMNS)
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def summary_markdown(rows: list[dict[str, Any]]) -> str:
    """Per task, every container's total coverage and, for the task's own containers,
    the coverage at five minimum performances: median [first quartile, third] over seeds."""

    def cell(values):
        low, median, high = np.percentile(np.asarray(values, float), [25, 50, 75])
        return f"{median:g} [{low:g}, {high:g}]"

    lines = []
    for task in dict.fromkeys(row["task"] for row in rows):
        mine = [row for row in rows if row["task"] == task]
        curve = sorted({row["f_min"] for row in mine if row["f_min"] is not None})
        picks = [curve[round(i * (len(curve) - 1) / 4)] for i in range(5)] if curve else []
        lines += [
            f"## {task}",
            "",
            "| container | seeds | total |" + "".join(f" f > {f:.3g} |" for f in picks),
            "|---|---|---|" + "---|" * len(picks),
        ]
        for container in dict.fromkeys(row["variant"] for row in mine):
            of = [row for row in mine if row["variant"] == container]
            totals = [row["coverage"] for row in of if row["f_min"] is None]
            at = [
                cell([row["coverage"] for row in of if row["f_min"] == f])
                if any(row["f_min"] == f for row in of)
                else ""
                for f in picks
            ]
            lines.append(f"| {container} | {len(totals)} | {cell(totals)} |" + "".join(f" {a} |" for a in at))
        lines.append("")
    return "\n".join(lines)


def left_out_markdown(left_out: list[LeftOut]) -> str:
    if not left_out:
        return ""
    lines = [
        "## Runs not reported",
        "",
        "Not finished when the report was made, so none of their numbers is above:",
        "",
    ]
    return "\n".join([*lines, *(f"- `{entry.run_dir}`: {entry.progress}" for entry in left_out), ""]) + "\n"


RECORD_COLUMNS = (
    "container",
    "seed",
    "run_dir",
    "iteration",
    "evaluations",
    "archive_size",
    "grid",
    "coverage",
    "qd_score",
    "best_fitness",
    "mean_fitness",
    "summaries",
)


def record_rows(runs: list[RunResult]) -> list[dict[str, Any]]:
    """The rows of records.csv: per run, record and task grid, what the record logged:
    the coverage, QD-score, best and mean fitness in that grid, the container's size,
    and the grid's task's declared summaries (``name=value;...``, in every container,
    on-task or not)."""
    rows = []
    for run in runs:
        for record in run.records:
            grids = [key.split("/", 1)[1] for key in record if key.startswith("coverage/")]
            for grid in grids:
                prefix = f"summary/{grid}/"
                declared = {key[len(prefix) :]: value for key, value in record.items() if key.startswith(prefix)}
                rows.append(
                    {
                        "container": run.container,
                        "seed": run.seed,
                        "run_dir": str(run.run_dir),
                        "iteration": record["iteration"],
                        "evaluations": record["evaluations"],
                        "archive_size": record["archive_size"],
                        "grid": grid,
                        "coverage": record[f"coverage/{grid}"],
                        "qd_score": record.get(f"qd_score/{grid}", ""),
                        "best_fitness": record.get(f"best_fitness/{grid}", ""),
                        "mean_fitness": record.get(f"mean_fitness/{grid}", ""),
                        "summaries": summaries_cell(declared),
                    }
                )
    return rows


def write_rows(rows: list[dict[str, Any]], columns: tuple[str, ...], path: Path) -> None:
    """A CSV of ``rows`` with ``columns``, written atomically (None as an empty field)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(columns), lineterminator="\n")
    writer.writeheader()
    writer.writerows({key: "" if value is None else value for key, value in row.items()} for row in rows)
    rundir.replace_atomically(path, lambda handle: handle.write(buffer.getvalue().encode()))


REEVALUATION_COLUMNS = (
    "container",
    "seed",
    "run_dir",
    "perturbation",
    "samples",
    "members",
    "grid",
    "coverage",
    "corrected_coverage",
    "reproducible_coverage",
    "mean_stay",
    "summaries",
    "corrected_summaries",
)


# Per run directory, its re-evaluations under perturbation by their file's label.
Reevaluations = dict[Path, dict[str, dict[str, Any]]]


def noisy_reevaluations(runs: list[RunResult]) -> Reevaluations:
    """Each run's re-evaluations under perturbation (``aurora reevaluate --noise``), by
    their file's label (``genotype=1e-07-k8-b64``), every member re-evaluated; read
    once per report."""
    from aurora_core.runs.reevaluation import file_stem, read_summaries

    return {
        run.run_dir: {
            file_stem(summary): summary
            for summary in read_summaries(run.run_dir)
            if summary.get("perturbation") and summary.get("members") == run.members
        }
        for run in runs
    }


def reevaluation_rows(runs: list[RunResult], found: Reevaluations) -> list[dict[str, Any]]:
    """The rows of reevaluation.csv: per run, re-evaluation and grid, the raw, corrected
    and reproducible total coverage, the mean stay, and the declared summaries raw and
    corrected (docs/reevaluation.md)."""
    rows = []
    for run in runs:
        for label, summary in found[run.run_dir].items():
            for grid, part in summary["tasks"].items():
                rows.append(
                    {
                        "container": run.container,
                        "seed": run.seed,
                        "run_dir": str(run.run_dir),
                        "perturbation": label,
                        "samples": summary["samples"],
                        "members": summary["members"],
                        "grid": grid,
                        "coverage": part["total"],
                        "corrected_coverage": part["corrected_total"],
                        "reproducible_coverage": part["reproducible_total"],
                        "mean_stay": part["mean_stay"],
                        "summaries": summaries_cell(part.get("summaries", {})),
                        "corrected_summaries": summaries_cell(part.get("corrected_summaries", {})),
                    }
                )
    return rows


def corrected_archive(run: RunResult, found: Reevaluations, label: str) -> dict[str, np.ndarray]:
    """``run``'s archive with the task descriptors and fitness of each grid re-evaluated
    under ``label`` replaced by its members' medians over their samples (a compact run
    keeps them); a grid the re-evaluation did not score keeps its own."""
    archive = dict(run.arrays)
    if run.compacted_members is not None:
        return {**archive, **run.corrected_archives[label]}
    from aurora_core.runs.reevaluation import FOLDER

    with np.load(run.run_dir / FOLDER / f"{label}.npz") as members:
        for grid in found[run.run_dir][label]["tasks"]:
            archive[task_bd_key(grid)] = members[f"descriptor_median/{grid}"]
            archive[task_fitness_key(grid)] = members[f"fitness_median/{grid}"]
    return archive


def corrected_runs(runs: list[RunResult], found: Reevaluations, label: str) -> list[RunResult]:
    """The runs re-evaluated under ``label``, each as its corrected container: one final
    record that holds the corrected coverage and summaries in place of its own, and an
    archive whose task descriptors and fitness are each member's medians over its
    samples. That is what the claims are read on again under perturbation."""
    from dataclasses import replace

    corrected = []
    for run in runs:
        summary = found[run.run_dir].get(label)
        if summary is None or not run.records:
            continue
        record = dict(run.records[-1])
        for grid, part in summary["tasks"].items():
            record[f"coverage/{grid}"] = part["corrected_total"]
            for name, value in part.get("corrected_summaries", {}).items():
                record[f"summary/{grid}/{name}"] = value
        corrected.append(replace(run, records=[record], arrays=corrected_archive(run, found, label)))
    return corrected


def compact_runs(runs: list[RunResult], found: Reevaluations, source: Path, destination: Path) -> list[Path]:
    """Every run compacted (aurora_studies.compact) under ``destination``, at its path
    below ``source`` (``destination`` itself for a ``source`` that is one run), with
    its re-evaluations, and the report's order of the tasks; the compact runs' directories."""
    written = []
    for run in runs:
        relative = run.run_dir.relative_to(source)
        out = destination / relative if relative.parts else destination
        out.parent.mkdir(parents=True, exist_ok=True)
        corrected = {label: corrected_archive(run, found, label) for label in found[run.run_dir]}
        compact.write_compact(run, run.members, corrected, found[run.run_dir], out)
        written.append(out)
    if written != [destination]:  # a folder of runs, not one run
        compact.write_order(destination, list(dict.fromkeys(run.task for run in runs)))
    return written


def survival_markdown(corrected_claims: Path, label: str, runs: int) -> str:
    """summary.md's section: which claim cells keep their verdict on the corrected
    coverage, against the raw reading of the same runs."""

    return "\n".join(
        [
            f"## Which verdicts survive under {label} ({runs} runs)",
            "",
            "Each cell read on the raw coverage of the re-evaluated runs and on their corrected coverage; "
            "a verdict survives when it holds (or fails) in both, equally significant.",
            "",
            tables.survival_table(corrected_claims),
        ]
    )


def write_report(source: Path, out: Path, registry, compact_to: Path | None = None) -> tuple[list[Path], list[LeftOut]]:
    """coverage.csv, records.csv (every record of every run), claims.csv (each claim's
    cells, tested), the three figures and summary.md for the finished runs at
    ``source``, in ``out``; and the runs left out (running or stopped). Given
    ``compact_to`` (absent), every reported run is also written there compacted
    (``compact_runs``), and ``aurora report compact_to`` gives this report again.

    The report is written whole or not at all: into a hidden sibling of ``out`` first,
    renamed to ``out`` (absent, or an empty directory) once every file is in it, and
    so are the compact runs. A report stopped halfway leaves nothing that looks like a
    report, or that would make the same command refuse its ``--out``."""
    # Each folder is written in a hidden sibling of its own, renamed once all are written.
    finals = [out] if compact_to is None else [out, compact_to]
    staging = [final.with_name(f".{final.name}.partial") for final in finals]
    for folder in staging:
        shutil.rmtree(folder, ignore_errors=True)  # a report stopped before this one
    try:
        written, left_out = _write_report_files(
            source, staging[0], registry, staging[1] if compact_to is not None else None
        )
        for folder, final in zip(staging, finals, strict=True):
            folder.replace(final)
    except BaseException:
        for folder in staging:
            shutil.rmtree(folder, ignore_errors=True)
        raise
    return [out / path.name for path in written], left_out


def _write_report_files(source: Path, out: Path, registry, compact_to: Path | None) -> tuple[list[Path], list[LeftOut]]:
    runs, left_out = survey(source, registry)
    grids = task_grids(runs)
    rows = coverage_rows(runs, grids)
    out.mkdir(parents=True, exist_ok=True)
    written = [
        out / "coverage.csv",
        out / "figure1-containers.png",
        out / "figure2-coverage.png",
        out / "figure3-budget.png",
        out / "summary.md",
        out / "records.csv",
        out / "claims.csv",
    ]
    write_csv(rows, written[0])
    write_rows(record_rows(runs), RECORD_COLUMNS, written[5])
    write_rows(claims.tests_rows(runs, grids), claims.TESTS_COLUMNS, written[6])
    figures.containers_figure(runs, grids, written[1])
    figures.coverage_figure(rows, grids, written[2])
    figures.budget_figure(runs, written[3])
    summary = (
        summary_markdown(rows)
        + "\n"
        + claims.verdict_markdown(runs)
        + "\n"
        + claims.tests_markdown(runs, grids=grids)
        + "\n"
        + left_out_markdown(left_out)
    )
    found = noisy_reevaluations(runs)
    reevaluated = reevaluation_rows(runs, found)
    if reevaluated:
        written.append(out / "reevaluation.csv")
        write_rows(reevaluated, REEVALUATION_COLUMNS, written[-1])
        for label in sorted({label for per_run in found.values() for label in per_run}):
            corrected = corrected_runs(runs, found, label)
            # The same runs' raw claims: what a verdict on fewer re-evaluated runs
            # than the study holds is compared with.
            corrected_dirs = {run.run_dir for run in corrected}
            raw = [run for run in runs if run.run_dir in corrected_dirs]
            written.append(out / f"{CLAIMS_RAW}{label}.csv")
            write_rows(claims.tests_rows(raw, grids), claims.TESTS_COLUMNS, written[-1])
            written.append(out / f"{CLAIMS_CORRECTED}{label}.csv")
            write_rows(claims.tests_rows(corrected, grids), claims.TESTS_COLUMNS, written[-1])
            summary += "\n" + claims.tests_markdown(
                corrected, f"Each claim's cells on the corrected coverage, under {label} ({len(corrected)} runs)", grids
            )
            summary += "\n" + survival_markdown(written[-1], label, len(raw))
    rundir.replace_atomically(written[4], lambda h: h.write(summary.encode()))
    if compact_to is not None:
        compact_runs(runs, found, Path(source), compact_to)
    return written, left_out

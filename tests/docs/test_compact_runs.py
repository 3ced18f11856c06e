"""The compact runs committed beside a study (docs/reproduction/<study>/runs/) hold that
study's committed numbers: each one's records and re-evaluations, read back as the
report reads them, are the study's rows of the same container and seed, where the
study's committed report has that run; and each stays compact."""

import csv
from pathlib import Path

import pytest

from aurora_core.runs import rundir
from aurora_studies import compact

REPRODUCTION = Path(__file__).parents[2] / "docs" / "reproduction"
STUDIES = sorted(p.parent for p in REPRODUCTION.glob("*/runs") if p.is_dir())
LARGEST_BYTES = 250_000


def committed_rows(study: Path, name: str) -> dict[tuple[str, str], list[dict[str, str]]]:
    rows: dict[tuple[str, str], list[dict[str, str]]] = {}
    with open(study / name) as handle:
        for row in csv.DictReader(handle):
            rows.setdefault((row["container"], row["seed"]), []).append(
                {k: v for k, v in row.items() if k != "run_dir"}
            )
    return rows


def as_csv_rows(rows: list[dict], columns: tuple[str, ...]) -> list[dict[str, str]]:
    """Rows as the report writes them and csv.DictReader gives them back: every value a
    string, None and a missing value empty."""
    return [{k: "" if row.get(k) is None else str(row[k]) for k in columns if k != "run_dir"} for row in rows]


@pytest.mark.parametrize("study", STUDIES, ids=[s.name for s in STUDIES])
def test_each_compact_run_holds_its_studys_committed_records_and_reevaluations(study, registry):
    from aurora_studies.model import survey
    from aurora_studies.report import (
        RECORD_COLUMNS,
        REEVALUATION_COLUMNS,
        noisy_reevaluations,
        record_rows,
        reevaluation_rows,
    )

    runs, left_out = survey(study / "runs", registry)
    assert runs and not left_out
    records, reevaluations = committed_rows(study, "records.csv"), committed_rows(study, "reevaluation.csv")
    found = noisy_reevaluations(runs)
    for run in runs:
        key = (run.container, str(run.seed))
        assert run.compacted_members is not None, run.run_dir
        # A run finished since the study was last reported (the drivers commit each as it
        # finishes, between sessions too) has no rows to compare yet.
        if key in records:
            assert as_csv_rows(record_rows([run]), RECORD_COLUMNS) == records[key], run.run_dir
            assert as_csv_rows(reevaluation_rows([run], found), REEVALUATION_COLUMNS) == reevaluations[key], run.run_dir
        else:
            assert (run.run_dir / rundir.METRICS).exists() and not (run.run_dir / rundir.ARCHIVE).exists()
        size = sum(p.stat().st_size for p in run.run_dir.rglob("*") if p.is_file())
        assert size < LARGEST_BYTES, (run.run_dir, size)
        assert (run.run_dir / compact.COMPACT).exists() and (run.run_dir / "cpu.txt").exists()

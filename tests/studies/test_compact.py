"""Compact runs: a report of the compact runs equals the report of the runs, file for
file, and the cells they keep give every coverage and minimum performance of the
archive they come from."""

import csv

import numpy as np
import pytest

from aurora_core.algorithm import metrics
from aurora_core.grids import Grid
from aurora_studies import compact
from tests.helpers import aurora

GRID = Grid((-1.0, -2.0), (1.0, 2.0), (7, 5))
# The report's files that hold numbers; the figures draw a compact run's members at
# their cells' centres, so they are not compared.
NUMBERS = (
    "coverage.csv",
    "records.csv",
    "claims.csv",
    "reevaluation.csv",
    "claims-raw-genotype=0.001-k2-b8.csv",
    "claims-corrected-genotype=0.001-k2-b8.csv",
    "summary.md",
)


def an_archive(seed, members=300):
    """Descriptors, some past the bounds, a few not finite, and fitness with ties,
    -inf and NaN, as a run's archive may hold them."""
    rng = np.random.default_rng(seed)
    descriptors = rng.uniform(-1.5, 1.5, (members, 2)) * (1.0, 2.0)
    fitness = np.round(rng.normal(0.0, 1.0, members), 1).astype(np.float32)
    descriptors[rng.choice(members, 5, replace=False)] = np.nan
    fitness[rng.choice(members, 4, replace=False)] = -np.inf
    fitness[rng.choice(members, 3, replace=False)] = np.nan
    return descriptors, fitness


@pytest.mark.parametrize("seed", range(4))
def test_the_cells_give_every_coverage_and_minimum_performance_of_their_archive(seed):
    descriptors, fitness = an_archive(seed)
    if seed == 1:  # the fittest member's descriptor is not finite: it covers no cell
        fitness[np.isnan(descriptors).any(axis=1)] = 9.0
    if seed == 2:  # one member far less fit than every other
        fitness[0] = -50.0
    rebuilt_descriptors, rebuilt_fitness = compact.members_of(compact.filled_cells(descriptors, fitness, GRID), GRID)
    assert len(rebuilt_fitness) < len(fitness)
    points = metrics.minimum_performances(fitness)
    np.testing.assert_array_equal(metrics.minimum_performances(rebuilt_fitness), points)
    bounds = (GRID.low, GRID.high, GRID.shape)
    assert metrics.coverage(rebuilt_descriptors, rebuilt_fitness, *bounds) == metrics.coverage(
        descriptors, fitness, *bounds
    )
    assert metrics.coverage_curve(rebuilt_descriptors, rebuilt_fitness, *bounds, points) == metrics.coverage_curve(
        descriptors, fitness, *bounds, points
    )


def test_cells_counted_in_another_grid_are_refused():
    descriptors, fitness = an_archive(0)
    cells = compact.filled_cells(descriptors, fitness, GRID)
    with pytest.raises(Exception, match="compact it again from its run directory"):
        compact.members_of(cells, Grid(GRID.low, GRID.high, (7, 6)))


def without_paths(path, root):
    return path.read_text().replace(str(root), "ROOT")


def test_a_report_of_the_compact_runs_equals_the_report_of_the_runs(reevaluated_tiny_sweep, tmp_path, registry):
    from aurora_studies.report import write_report

    sweep, kept = reevaluated_tiny_sweep, tmp_path / "compact"
    result = aurora("report", str(sweep), "--out", str(tmp_path / "of-runs"), "--compact-runs", str(kept))
    assert result.returncode == 0, result.stderr[-3000:]
    write_report(kept, tmp_path / "of-compact-runs", registry)
    for name in NUMBERS:
        assert without_paths(tmp_path / "of-compact-runs" / name, kept) == without_paths(
            tmp_path / "of-runs" / name, sweep
        ), name
    with open(tmp_path / "of-runs" / "reevaluation.csv") as handle:
        assert {row["run_dir"] for row in csv.DictReader(handle)}, "no re-evaluation was compared"
    for run in (sweep / "runs").iterdir():
        small = kept / "runs" / run.name
        assert sorted(p.name for p in small.iterdir()) == sorted(
            ["config.json", "metrics.jsonl", compact.COMPACT] + (["reevaluations"] if run.name != "roll-hc-0" else [])
        )
        assert (small / compact.COMPACT).stat().st_size < (run / "archive.npz").stat().st_size


def test_one_run_compacts_into_the_folder_given(reevaluated_tiny_sweep, tmp_path, registry):
    from aurora_studies.report import write_report

    run = reevaluated_tiny_sweep / "runs" / "nav-aurora-0"
    write_report(run, tmp_path / "report", registry, tmp_path / "nav-aurora-0")
    write_report(tmp_path / "nav-aurora-0", tmp_path / "again", registry)
    assert sorted(p.name for p in (tmp_path / "nav-aurora-0").iterdir()) == [
        "compact.npz",
        "config.json",
        "metrics.jsonl",
        "reevaluations",
    ]
    for name in ("records.csv", "reevaluation.csv", "claims.csv"):
        assert without_paths(tmp_path / "again" / name, tmp_path / "nav-aurora-0") == without_paths(
            tmp_path / "report" / name, run
        )

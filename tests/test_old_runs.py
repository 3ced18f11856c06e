"""Run directories written by earlier releases still load, resume and report.

tests/data/runs/<version>/ is a 2-run sweep (nav, AURORA and HC, seed 0, 4 iterations of
the suite's tiny settings) written by that version of aurora and committed as it
wrote it: 0.2.0 (the release) and 0.3.0.dev0 (this tree before 0.3's release). A new
release adds its own sweep here, written with the same command:

    aurora sweep --out tests/data/runs/<version> --tasks nav --variants aurora,hc --seeds 1
      --sim mujoco --iterations 4 --batch-size 8 --target-size 20 --checkpoint-every 2
      -o sim.episode_steps=10 -o encoder.max_epochs=2

(then delete its .lock files)."""

import csv
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

import aurora_core
from aurora_core.runs import rundir
from tests.helpers import aurora

RUNS = Path(__file__).parent / "data" / "runs"
VERSIONS = ("0.2.0", "0.3.0.dev0")  # every folder of RUNS, oldest first
RUN_NAMES = ("nav-aurora-0", "nav-hc-0")
WRITTEN_TO = 4


def written_by(run_dir: Path) -> set[str]:
    """The aurora versions config.json records for the run's components."""
    components = json.loads((run_dir / "config.json").read_text())["components"]
    return {entry["version"] for entry in components.values() if isinstance(entry, dict)}


def test_each_fixture_was_written_by_its_version():
    assert sorted(path.name for path in RUNS.iterdir()) == sorted(VERSIONS)
    for version in VERSIONS:
        for name in RUN_NAMES:
            assert written_by(RUNS / version / "runs" / name) == {version}


@pytest.mark.parametrize("version", VERSIONS)
@pytest.mark.parametrize("name", RUN_NAMES)
def test_an_old_run_loads_with_its_archive_records_and_grids(version, name):
    run_dir = RUNS / version / "runs" / name
    result = aurora_core.load_run(run_dir)
    with np.load(run_dir / "archive.npz") as stored:
        assert result.size == len(stored["fitness"]) > 0
    last = json.loads((run_dir / "metrics.jsonl").read_text().splitlines()[-1])
    assert last["iteration"] == WRITTEN_TO and result.size == last["archive_size"]
    # Each grid is rebuilt from the stored task options: its coverage is the one the
    # run logged when it wrote the archive.
    assert sorted(result.tasks) == ["forw", "nav", "roll"]
    for task in result.tasks:
        assert result.coverage(task) == last[f"coverage/{task}"], task
    # 0.2.0 wrote no `samples` (every policy was evaluated once): it reads as 1.
    stored = rundir.read_stored_config(run_dir)
    assert (stored.seed, stored.iterations, stored.batch_size, stored.samples) == (0, WRITTEN_TO, 8, 1)
    assert stored.task == "nav" and stored.component("descriptor") == name.split("-")[1].replace("aurora", "ae")


@pytest.mark.slow
@pytest.mark.parametrize("version", VERSIONS)
def test_an_old_run_resumes_from_its_checkpoint_and_keeps_its_records(version, tmp_path):
    run_dir = tmp_path / "nav-aurora-0"
    shutil.copytree(RUNS / version / "runs" / "nav-aurora-0", run_dir)
    before = (run_dir / "metrics.jsonl").read_text()

    result = aurora("run", "--resume", str(run_dir), "--iterations", str(WRITTEN_TO + 2))

    assert result.returncode == 0, result.stderr[-3000:]
    assert f"at iteration {WRITTEN_TO} of {WRITTEN_TO + 2}" in result.stderr
    after = (run_dir / "metrics.jsonl").read_text()
    assert after.startswith(before)
    assert [record["iteration"] for record in rundir.read_metrics(run_dir)][-1] == WRITTEN_TO + 2
    assert aurora_core.load_run(run_dir).size == rundir.read_metrics(run_dir)[-1]["archive_size"]


@pytest.mark.parametrize("version", VERSIONS)
def test_an_old_sweep_reports_every_run_at_every_record(version, tmp_path):
    sweep = tmp_path / "sweep"
    shutil.copytree(RUNS / version, sweep)

    result = aurora("report", str(sweep), "--out", str(tmp_path / "figures"))

    assert result.returncode == 0, result.stderr[-3000:]
    with open(tmp_path / "figures" / "records.csv", newline="") as file:
        rows = list(csv.DictReader(file))
    for name in RUN_NAMES:
        logged = rundir.read_metrics(sweep / "runs" / name)
        reported = {
            (int(row["iteration"]), row["grid"]): int(row["coverage"])
            for row in rows
            if Path(row["run_dir"]).name == name
        }
        expected = {
            (record["iteration"], task): record[f"coverage/{task}"]
            for record in logged
            for task in ("forw", "nav", "roll")
        }
        assert reported == expected, name

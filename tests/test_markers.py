"""The `slow` marker means what pyproject.toml says: every test that uses a fixture which
compiles a full-size rollout or runs the engine is marked, so `-m "not slow"` skips it,
and no other test. The README counts both sets as the collection does."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def not_slow_collection() -> str:
    """What `pytest --collect-only -q -m "not slow"` prints for the whole suite."""
    listed = subprocess.run(
        [sys.executable, "-m", "pytest", "--collect-only", "-q", "-n", "0", "-m", "not slow", "-p", "no:cacheprovider"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
    )
    assert listed.returncode == 0, listed.stdout[-3000:] + listed.stderr[-3000:]
    return listed.stdout


def test_not_slow_leaves_out_every_test_of_a_slow_fixture(not_slow_collection):
    kept = [line for line in not_slow_collection.splitlines() if "::" in line]
    assert kept, not_slow_collection[-2000:]
    for known in (
        "test_checkpoint.py::test_a_run_ends_with_a_checkpoint_of_its_exact_state",
        "test_physics.py::test_record_shapes",
        "test_rollout.py::test_batch_128_rollout_in_scan",
    ):
        assert not any(known in line for line in kept), known
    # Its own parameter `page` shares the name of tests/studies/test_show.py's slow
    # fixture, and it is not slow: fixtures are matched by definition, not by name.
    assert any("test_every_marked_table_regenerates_from_its_data[reproduction.md-3]" in line for line in kept)


def test_the_readme_counts_the_tests_and_those_not_slow_leaves_out(not_slow_collection):
    counts = re.search(r"(\d+)/(\d+) tests collected \((\d+) deselected\)", not_slow_collection)
    assert counts, not_slow_collection[-2000:]
    kept, total, left_out = map(int, counts.groups())
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert f"The suite has {total:,} tests" in readme
    assert f"({kept:,} of {total:,} tests collected, {left_out:,} left out)" in readme

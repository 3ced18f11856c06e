"""docs/reproduction.md's tables are regenerated from the committed per-study data,
and any table that differs fails, as the protocol docs' test does."""

import difflib
from pathlib import Path

import pytest

from aurora_studies import tables

PAGE = Path(__file__).resolve().parents[2] / "docs" / "reproduction.md"


def test_every_marked_table_regenerates_from_its_data():
    text = PAGE.read_text()
    assert len(tables.MARKER.findall(text)) >= 3
    regenerated = tables.regenerated(PAGE)
    difference = "".join(difflib.unified_diff(text.splitlines(True), regenerated.splitlines(True), n=1))
    assert not difference, (
        "docs/reproduction.md differs from its data; run "
        "`python -m aurora_studies.tables docs/reproduction.md`:\n" + difference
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


def test_an_unknown_kind_is_named(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("<!-- table: verdicts x.csv -->\n<!-- /table -->\n")
    with pytest.raises(ValueError, match="unknown table kind 'verdicts'; kinds: coverage, tests"):
        tables.regenerated(page)

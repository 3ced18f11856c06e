"""docs/robots.md's Ant study: every coverage it writes, and its claim-1 verdicts, are
those of the committed report files (docs/robots/ant-quick*/)."""

import csv
import re
from pathlib import Path

import numpy as np

DOCS = Path(__file__).resolve().parents[2] / "docs"


def totals(study: str, variant: str) -> list[int]:
    with open(DOCS / "robots" / study / "coverage.csv") as handle:
        rows = [r for r in csv.DictReader(handle) if r["task"] == "nav" and r["variant"] == variant and not r["f_min"]]
    return [int(r["coverage"]) for r in sorted(rows, key=lambda r: int(r["seed"]))]


def test_the_ant_studys_table_is_its_files():
    text = (DOCS / "robots.md").read_text()
    for study in ("ant-quick", "ant-quick-extent"):
        aurora, hc = totals(study, "aurora-nav"), totals(study, "hc-nav")
        [row] = [line for line in text.splitlines() if f"(`{study}`)" in line]
        cells = [cell.strip() for cell in row.strip("|").split("|")]
        assert cells[1] == ", ".join(map(str, aurora)) and cells[2] == ", ".join(map(str, hc))
        hc_above = all(h > a for h in hc for a in aurora)
        aurora_above = all(a > h for h in hc for a in aurora)
        assert hc_above or aurora_above
        assert cells[3].startswith("holds on every seed" if hc_above else "**fails** on every seed")
        medians = re.findall(r"(\d+) against (\d+) on medians", cells[3])
        first, second = (hc, aurora) if hc_above else (aurora, hc)
        assert medians == [(f"{np.median(first):g}", f"{np.median(second):g}")]
        with open(DOCS / "robots" / study / "claims.csv") as handle:
            [claim] = list(csv.DictReader(handle))
        assert claim["claim"] == "1" and float(claim["p"]) == 0.1 and claim["holds"] == str(hc_above)
    assert "covers 1.4 times AURORA's" in text
    assert (
        f"{np.median(totals('ant-quick-extent', 'hc-nav')) / np.median(totals('ant-quick-extent', 'aurora-nav')):.1f}"
        == "1.4"
    )

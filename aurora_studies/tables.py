"""docs/reproduction.md's tables, regenerated from the studies' committed data.

A table sits between ``<!-- table: KIND FILE -->`` and ``<!-- /table -->``, FILE
relative to the page. Kinds:

- ``coverage``: from a study's coverage.csv, every container's total coverage in
  every grid, median [first quartile, third] over seeds, the own task's column bold;
- ``tests``: from a study's claims.csv, every claim cell at the final budget with its
  medians, p, Holm-corrected p, A12 and reading.

``python -m aurora_studies.tables docs/reproduction.md`` rewrites them;
tests/docs/test_reproduction_tables.py fails on any table that differs.
"""

from __future__ import annotations

import csv
import re
import sys
from pathlib import Path

import numpy as np

MARKER = re.compile(r"(<!-- table: (\w+) (\S+) -->\n)(.*?)(<!-- /table -->)", re.S)
LABELS = {"aurora": "AURORA", "mes": "MeS", "hc": "HC"}


def number(value: float) -> str:
    """A count as the docs write it: thousands separated, no trailing zeros."""
    return f"{value:,.2f}".rstrip("0").rstrip(".")


def container_label(container: str) -> str:
    """``aurora-<task>`` -> ``AURORA-<task>``; likewise MeS and HC."""
    variant, _, rest = container.partition("-")
    return f"{LABELS.get(variant, variant)}-{rest}"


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


def tests_table(path: Path) -> str:
    with open(path) as handle:
        rows = list(csv.DictReader(handle))
    lines = [
        "| claim | quantity | first | median [IQR] | second | median [IQR] | p | Holm p | A12 | reading |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        first = [float(v) for v in row["first_values"].split(";")]
        second = [float(v) for v in row["second_values"].split(";")]
        lines.append(
            f"| {row['claim']} | {row['quantity']} | {container_label(row['first'])} | {_quartiles(first)} "
            f"| {container_label(row['second'])} | {_quartiles(second)} | {float(row['p']):.3g} "
            f"| {float(row['p_holm']):.3g} | {float(row['a12']):.2f} | {row['reading']} |"
        )
    return "\n".join(lines) + "\n"


KINDS = {"coverage": coverage_table, "tests": tests_table}


def regenerated(page: Path) -> str:
    """The page with every marked table rebuilt from its file."""
    text = page.read_text()

    def rebuild(match: re.Match) -> str:
        kind, source = match.group(2), match.group(3)
        if kind not in KINDS:
            raise ValueError(f"{page}: unknown table kind {kind!r}; kinds: {', '.join(KINDS)}")
        return match.group(1) + KINDS[kind](page.parent / source) + match.group(5)

    return MARKER.sub(rebuild, text)


def main(argv: list[str]) -> int:
    for name in argv or ["docs/reproduction.md"]:
        page = Path(name)
        page.write_text(regenerated(page))
        print(f"rewrote the tables of {page}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

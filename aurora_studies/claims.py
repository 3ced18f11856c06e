"""The paper's four claims, read off a study's records at every budget it reached.

Each claim compares containers (``<variant>-<task>``, docs/experiments.md) through a
quantity that every record logs: total coverage in a task's grid (``coverage/<task>``)
or a task's declared summary (``summary/<task>/<name>``). A comparison is read on the
medians over seeds, at every evaluation count that all its runs recorded. The rules
are the ones pre-registered in docs/preregistrations.md (issue 19's):

1. the hand-coded container of a task covers more of that task's grid than AURORA's;
2. AURORA's container covers at least as much of its task's grid as MeS's;
3. a task's declared summary (a count of some behaviour): AURORA's container of that task has some,
   the other tasks' hand-coded containers none (strict), or fewer (weak);
4. in each task's grid, every other task's hand-coded container covers at most as
   much as that task's AURORA container.

At the final budget each cell is also tested, and read the ways the paper states
the claims (docs/preregistrations.md): claim 2 over the whole coverage curve (its area
and its top quarter), claim 4 as equivalence within a margin, and claim 3 at every
threshold a task's summaries declare (``half_rolls@0.1rad``).

Nothing here names a task: the claims are built from the tasks and summaries that
the runs hold.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from aurora_core.algorithm import metrics
from aurora_core.algorithm.evolution import SUMMARY_PREFIX
from aurora_core.archive import task_bd_key, task_fitness_key
from aurora_core.grids import Grid
from aurora_studies import statistics
from aurora_studies.model import HAND_CODED, RunResult, thresholds

AURORA, MEAN_STREAMS = "aurora", "mes"
CLAIMS = {
    1: "HC-x beats AURORA on x's grid",
    2: "AURORA covers at least as much as MeS",
    "3 strict": "only AURORA finds any (HC-x: none)",
    "3 weak": "AURORA finds more than HC-x",
    4: "off-task HC covers at most AURORA's",
}
# Claim 3 read like for like (not one of the paper's claims): AURORA's containers of
# every task against the hand-coded container of the same task, whose fitness they
# share, and the summary's own task's AURORA against its MeS and HC containers.
LIKE_FOR_LIKE = "3 like for like"
# A summary read at another threshold than the task's own: ``half_rolls@0.1rad``.
# Each threshold's cells are claim 3's at that threshold, a Holm family of their own.
THRESHOLD_MARK = "@"
# Claim 2 over the coverage curve: its mean over the whole f_min range, and over the
# range's top quarter (the paper: the gap is "even more apparent" at high f_min).
CURVE_READINGS = {"2 area": ("coverage_area", 0.0), "2 top quarter": ("coverage_top_quarter", 0.75)}
# Claim 4 read as equivalence: "at most equivalent, if not worse", within this share
# of AURORA's median coverage.
EQUIVALENCE = "4 equivalence"
EQUIVALENCE_MARGIN = 0.10


@dataclass(frozen=True)
class Curve:
    """One container's quantity against evaluations: median and quartiles over seeds."""

    container: str
    evaluations: np.ndarray
    low: np.ndarray
    median: np.ndarray
    high: np.ndarray
    seeds: int

    def at(self, evaluations: int) -> float:
        return float(self.median[np.searchsorted(self.evaluations, evaluations)])


@dataclass(frozen=True)
class Comparison:
    """One panel of figure 3: a quantity, the container the claim is about first, and
    what it is compared with."""

    claims: tuple[int, ...]
    title: str
    quantity: str
    containers: tuple[str, ...]


def container_curve(runs: Sequence[RunResult], container: str, quantity: str) -> Curve | None:
    """``quantity`` of ``container``'s runs at the evaluation counts they all recorded."""
    series = []
    for run in runs:
        if run.container != container:
            continue
        points = {int(r["evaluations"]): float(r[quantity]) for r in run.records if quantity in r}
        if points:
            series.append(points)
    if not series:
        return None
    shared = sorted(set.intersection(*(set(points) for points in series)))
    values = np.array([[points[e] for e in shared] for points in series], float)
    low, median, high = np.percentile(values, [25, 50, 75], axis=0)
    return Curve(container, np.array(shared), low, median, high, len(series))


def _tasks(runs: Sequence[RunResult]) -> list[str]:
    return list(dict.fromkeys(run.task for run in runs))


def _summaries(runs: Sequence[RunResult], task: str, threshold: str = "") -> list[str]:
    """``task``'s summary keys at its own threshold, or, given one (``@0.1rad``), at that."""
    prefix = f"{SUMMARY_PREFIX}{task}/"
    keys = dict.fromkeys(key for run in runs for r in run.records[-1:] for key in r if key.startswith(prefix))
    return [key for key in keys if _threshold(key) == threshold]


def _threshold(key: str) -> str:
    """``@0.1rad`` for ``summary/roll/half_rolls@0.1rad``, "" for a summary at its own threshold."""
    mark = key.find(THRESHOLD_MARK)
    return "" if mark < 0 else key[mark:]


def _thresholds(runs: Sequence[RunResult]) -> list[str]:
    """Every other threshold the runs' summaries are read at, in their order."""
    found = (_threshold(key) for run in runs for r in run.records[-1:] for key in r if key.startswith(SUMMARY_PREFIX))
    return [mark for mark in dict.fromkeys(found) if mark]


def comparisons(runs: Sequence[RunResult]) -> list[Comparison]:
    """Figure 3's panels: own-task coverage (claims 1 and 2), each task's summaries
    (claim 3), and each task's grid against the off-task HC containers (claim 4)."""
    tasks, present = _tasks(runs), {run.container for run in runs}
    panels = []
    for task in tasks:
        mine = [f"{v}-{task}" for v in (AURORA, MEAN_STREAMS, HAND_CODED) if f"{v}-{task}" in present]
        panels.append(Comparison((1, 2), f"{task}: own-task coverage", f"coverage/{task}", tuple(mine)))
    for task in tasks:
        others = tuple(f"{HAND_CODED}-{t}" for t in tasks if t != task and f"{HAND_CODED}-{t}" in present)
        for key in _summaries(runs, task):
            name = key.rpartition("/")[2].replace("_", " ")
            panels.append(Comparison((3,), f"{task}: {name}", key, (f"{AURORA}-{task}", *others)))
    for task in tasks:
        others = tuple(f"{HAND_CODED}-{t}" for t in tasks if t != task and f"{HAND_CODED}-{t}" in present)
        panels.append(Comparison((4,), f"{task} grid: off-task HC", f"coverage/{task}", (f"{AURORA}-{task}", *others)))
    return [p for p in panels if p.containers and p.containers[0] in present]


@dataclass(frozen=True)
class Verdict:
    """One claim at one budget: in how many of its cells it holds."""

    claim: int | str
    holds: int
    cells: int

    @property
    def text(self) -> str:
        if self.cells == 0:
            return "n/a"
        return f"{'holds' if self.holds == self.cells else 'fails'} ({self.holds}/{self.cells})"


def _cells(runs: Sequence[RunResult]) -> dict[int | str, list[tuple[str, str, str, Callable[[float, float], bool]]]]:
    """Per claim, its cells: (quantity, the container the claim is about, the one it is
    compared with, the rule on their medians)."""
    tasks, present = _tasks(runs), {run.container for run in runs}
    cells: dict[int | str, list] = {claim: [] for claim in CLAIMS}
    for task in tasks:
        aurora, mes, hc = (f"{v}-{task}" for v in (AURORA, MEAN_STREAMS, HAND_CODED))
        coverage = f"coverage/{task}"
        if {aurora, hc} <= present:
            cells[1].append((coverage, hc, aurora, lambda a, b: a > b))
        if {aurora, mes} <= present:
            cells[2].append((coverage, aurora, mes, lambda a, b: a >= b))
        off_task = [f"{HAND_CODED}-{t}" for t in tasks if t != task and f"{HAND_CODED}-{t}" in present]
        if aurora not in present:
            continue
        for mark in ["", *_thresholds(runs)]:
            strict, weak = (f"{claim} {mark}".strip() for claim in ("3 strict", "3 weak"))
            for key in _summaries(runs, task, mark):
                for other in off_task:
                    cells.setdefault(strict, []).append((key, aurora, other, lambda a, b: a > 0 and b == 0))
                    cells.setdefault(weak, []).append((key, aurora, other, lambda a, b: a > b))
        for other in off_task:
            cells[4].append((coverage, other, aurora, lambda a, b: a <= b))
    cells[LIKE_FOR_LIKE] = []
    for task in tasks:
        for key in _summaries(runs, task):
            pairs = [(f"{AURORA}-{t}", f"{HAND_CODED}-{t}") for t in tasks if t != task]
            pairs += [(f"{AURORA}-{task}", f"{MEAN_STREAMS}-{task}"), (f"{AURORA}-{task}", f"{HAND_CODED}-{task}")]
            cells[LIKE_FOR_LIKE] += [
                (key, first, second, lambda a, b: a > b) for first, second in pairs if {first, second} <= present
            ]
    return cells


def verdicts(runs: Sequence[RunResult]) -> list[tuple[int, dict[int | str, Verdict]]]:
    """Every claim's verdict at each evaluation count that all the compared runs
    recorded, in order: [(evaluations, {claim: Verdict})]."""
    cells = _cells(runs)
    curves: dict[tuple[str, str], Curve | None] = {}

    def curve(container, quantity):
        if (container, quantity) not in curves:
            curves[container, quantity] = container_curve(runs, container, quantity)
        return curves[container, quantity]

    # A cell whose containers did not record its quantity cannot be read: left out.
    readable: dict[int | str, list[tuple[Curve, Curve, Callable[[float, float], bool]]]] = {}
    for claim, claim_cells in cells.items():
        if claim not in CLAIMS:
            continue
        readable[claim] = []
        for quantity, first, second, rule in claim_cells:
            one, other = curve(first, quantity), curve(second, quantity)
            if one is not None and other is not None:
                readable[claim].append((one, other, rule))
    involved = [c for pairs in readable.values() for one, other, _ in pairs for c in (one, other)]
    if not involved:
        return []
    budgets = sorted(set.intersection(*(set(c.evaluations.tolist()) for c in involved)))
    table = []
    for budget in budgets:
        row = {
            claim: Verdict(claim, sum(rule(one.at(budget), other.at(budget)) for one, other, rule in pairs), len(pairs))
            for claim, pairs in readable.items()
        }
        table.append((budget, row))
    return table


def crossings(first: Curve, second: Curve) -> list[tuple[float, float]]:
    """Where the two median lines cross, as (evaluations, value), interpolated linearly
    between the shared evaluation counts on either side."""
    shared = np.intersect1d(first.evaluations, second.evaluations)
    if shared.size < 2:
        return []
    a = first.median[np.searchsorted(first.evaluations, shared)]
    b = second.median[np.searchsorted(second.evaluations, shared)]
    gap = a - b
    points = []
    nonzero = np.flatnonzero(gap)
    for i, j in zip(nonzero[:-1], nonzero[1:], strict=True):
        if gap[i] * gap[j] < 0:
            t = gap[i] / (gap[i] - gap[j])
            points.append((float(shared[i] + t * (shared[j] - shared[i])), float(a[i] + t * (a[j] - a[i]))))
    return points


def verdict_markdown(runs: Sequence[RunResult]) -> str:
    """summary.md's section: each claim's verdict at every budget the study reached."""
    table = verdicts(runs)
    lines = [
        "## The claims against the budget",
        "",
        "Medians over seeds at every evaluation count that all the compared runs "
        "recorded; a verdict counts the cells where the claim holds (docs/reproduction.md).",
        "",
    ]
    if not table:
        return "\n".join(lines + ["No claim can be read: the runs lack a container it compares.", ""])
    lines += [
        "| evaluations | " + " | ".join(f"{claim}: {text}" for claim, text in CLAIMS.items()) + " |",
        "|---|" + "---|" * len(CLAIMS),
    ]
    for budget, row in table:
        lines.append(f"| {budget:,} | " + " | ".join(row[claim].text for claim in CLAIMS) + " |")
    lines.append("")
    return "\n".join(lines)


@dataclass(frozen=True)
class CellTest:
    """One cell of a claim at the study's final budget: each container's value per
    seed, whether the rule holds on their medians, the two-sided Mann-Whitney p (and
    Holm-corrected across the claim's cells) and A12 (first against second). A cell of
    claim 4 read as equivalence also carries its one-sided tests, raw and Holm-corrected."""

    claim: int | str
    quantity: str
    first: str
    second: str
    first_values: tuple[float, ...]
    second_values: tuple[float, ...]
    holds: bool
    p: float
    p_holm: float
    a12: float
    equivalence: statistics.Equivalence | None = None
    equivalence_holm: statistics.Equivalence | None = None

    @property
    def reading(self) -> str:
        """``holds`` or ``fails``, and whether the difference is significant; for an
        equivalence cell, which one-sided test decided it, or ``undecided``."""
        corrected = self.equivalence_holm
        if corrected is not None:
            if corrected.below < statistics.ALPHA:
                return "holds significantly (below)"
            if corrected.equivalent < statistics.ALPHA:
                return "holds significantly (equivalent)"
            if corrected.above_margin < statistics.ALPHA:
                return "fails significantly (above the margin)"
            return "undecided"
        significant = "significantly" if self.p_holm < statistics.ALPHA else "not significantly"
        return f"{'holds' if self.holds else 'fails'} {significant}"


def _values_at(runs: Sequence[RunResult], container: str, quantity: str, budget: int) -> tuple[float, ...]:
    """Per seed, in seed order, ``container``'s ``quantity`` at ``budget`` evaluations."""
    values = []
    for run in sorted((r for r in runs if r.container == container), key=lambda r: r.seed):
        at = [float(r[quantity]) for r in run.records if int(r["evaluations"]) == budget and quantity in r]
        if at:
            values.append(at[-1])
    return tuple(values)


def curve_mean(thresholds: np.ndarray, coverage: Sequence[float], start: float = 0.0) -> float:
    """A coverage curve's mean over its minimum performances from ``start`` of the way
    up their range: the trapezoidal area, the curve interpolated linearly at the
    lower end, divided by that part's width."""
    x, y = np.asarray(thresholds, float), np.asarray(coverage, float)
    lower = x[0] + start * (x[-1] - x[0])
    inside = x > lower
    xs = np.concatenate([[lower], x[inside]])
    ys = np.concatenate([[np.interp(lower, x, y)], y[inside]])
    return float(np.trapezoid(ys, xs) / (xs[-1] - xs[0]))


def _curve_values(runs: Sequence[RunResult], grids: dict[str, Grid], container: str, task: str, start: float):
    """Per seed, in seed order, ``container``'s curve mean in ``task``'s grid, read at
    the minimum performances of ``task``'s own containers."""
    points = thresholds(runs, task)
    grid = grids[task]
    values = []
    for run in sorted((r for r in runs if r.container == container), key=lambda r: r.seed):
        bd, fitness = run.arrays[task_bd_key(task)], run.arrays[task_fitness_key(task)]
        values.append(
            curve_mean(points, metrics.coverage_curve(bd, fitness, grid.low, grid.high, grid.shape, points), start)
        )
    return tuple(values)


def _tested(claim, found) -> list[CellTest]:
    """The cells ``found`` of one claim, (quantity, first, second, a, b, holds), tested
    and Holm-corrected together."""
    p = [statistics.mann_whitney(a, b) for *_, a, b, _ in found]
    return [
        CellTest(claim, quantity, first, second, a, b, holds, p_cell, corrected, statistics.a12(a, b))
        for (quantity, first, second, a, b, holds), p_cell, corrected in zip(found, p, statistics.holm(p), strict=True)
    ]


def _equivalence_tests(cells: list[CellTest]) -> list[CellTest]:
    """Claim 4's cells read as equivalence: each HC container against AURORA's, with
    a margin of ``EQUIVALENCE_MARGIN`` of AURORA's median, each one-sided test
    Holm-corrected across the cells."""
    found = [
        statistics.equivalence(
            c.first_values, c.second_values, EQUIVALENCE_MARGIN * statistics.median_iqr(c.second_values)[1]
        )
        for c in cells
    ]
    below, equivalent, above = (
        statistics.holm([getattr(e, name) for e in found]) for name in ("below", "equivalent", "above_margin")
    )
    return [
        replace(
            cell,
            claim=EQUIVALENCE,
            equivalence=raw,
            equivalence_holm=statistics.Equivalence(raw.margin, b, e, a),
        )
        for cell, raw, b, e, a in zip(cells, found, below, equivalent, above, strict=True)
    ]


def final_tests(runs: Sequence[RunResult], grids: dict[str, Grid] | None = None) -> tuple[int | None, list[CellTest]]:
    """Every cell of every claim (and claim 3 like for like, and at every other
    threshold the summaries declare) at the last evaluation count all the compared runs
    recorded, tested; claim 4 read as equivalence; and, given the tasks' grids, claim 2
    over the coverage curve of each run's archive. None and [] when none can be read."""
    table = verdicts(runs)
    if not table:
        return None, []
    budget = table[-1][0]
    tests: list[CellTest] = []
    for claim, claim_cells in _cells(runs).items():
        found = []
        for quantity, first, second, rule in claim_cells:
            a, b = _values_at(runs, first, quantity, budget), _values_at(runs, second, quantity, budget)
            if a and b:
                found.append(
                    (
                        quantity,
                        first,
                        second,
                        a,
                        b,
                        bool(rule(statistics.median_iqr(a)[1], statistics.median_iqr(b)[1])),
                    )
                )
        tests += _tested(claim, found)
        if claim == 2 and grids is not None:
            for reading, (name, start) in CURVE_READINGS.items():
                curves = []
                for quantity, first, second, *_ in found:
                    task = quantity.split("/", 1)[1]
                    a, b = (_curve_values(runs, grids, c, task, start) for c in (first, second))
                    curves.append(
                        (
                            f"{name}/{task}",
                            first,
                            second,
                            a,
                            b,
                            statistics.median_iqr(a)[1] >= statistics.median_iqr(b)[1],
                        )
                    )
                tests += _tested(reading, curves)
        if claim == 4:
            tests += _equivalence_tests([t for t in tests if t.claim == 4])
    return budget, tests


def untested_readings(runs: Sequence[RunResult]) -> list[tuple[int, CellTest, bool]]:
    """Every claim cell read on medians alone, for runs too few to test (the
    paper-budget runs, one seed): [(the evaluations it is read at, the cell, whether its
    rule holds on the medians)]. Each cell compares two containers, and is read at the
    last evaluation count their runs share, whatever the others reached. A claim 4 cell
    read as equivalence holds where HC's median is below AURORA's plus the margin (below
    it, or within it). [] when no cell can be read."""
    read = []
    containers = list(dict.fromkeys(run.container for run in runs))
    for index, one in enumerate(containers):
        for other in containers[index + 1 :]:
            budget, tests = final_tests([run for run in runs if run.container in (one, other)])
            if budget is None:
                continue
            for test in tests:
                holds = test.holds
                if test.equivalence is not None:  # HC below AURORA's median plus the cell's own margin
                    first, second = (statistics.median_iqr(v)[1] for v in (test.first_values, test.second_values))
                    holds = first < second + test.equivalence.margin
                read.append((budget, test, holds))
    return read


def _median_text(values: Sequence[float]) -> str:
    low, median, high = statistics.median_iqr(values)
    return f"{median:g} [{low:g}, {high:g}]"


def tests_markdown(
    runs: Sequence[RunResult],
    heading: str = "Each claim's cells at the final budget, tested",
    grids: dict[str, Grid] | None = None,
) -> str:
    """summary.md's section: each claim's cells at the final budget, with their tests,
    and claim 4's cells read as equivalence."""
    budget, tests = final_tests(runs, grids)
    lines = [f"## {heading}", ""]
    if budget is None:
        return "\n".join(lines + ["No claim can be read: the runs lack a container it compares.", ""])
    lines += [
        f"At {budget:,} evaluations. Median [first quartile, third] over seeds; p is the two-sided "
        "Mann-Whitney U test's, Holm-corrected across each claim's cells; A12 is the first "
        f"container's against the second; a cell is significant at corrected p < {statistics.ALPHA} "
        "(docs/experiments.md). Claim 2's area and top quarter are the mean coverage over the whole "
        "f_min range and over its top quarter; a claim 3 marked @ counts within that pitch margin.",
        "",
        "| claim | quantity | first | median [IQR] | second | median [IQR] | holds on medians | p | "
        "Holm p | A12 | reading |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for test in tests:
        if test.equivalence is None:
            lines.append(
                f"| {test.claim} | {test.quantity} | {test.first} | {_median_text(test.first_values)} | "
                f"{test.second} | {_median_text(test.second_values)} | {'yes' if test.holds else 'no'} | "
                f"{test.p:.3g} | {test.p_holm:.3g} | {test.a12:.2f} | {test.reading} |"
            )
    equivalence = [t for t in tests if t.equivalence is not None]
    if equivalence:
        lines += [
            "",
            f"Claim 4 as equivalence: the margin is {EQUIVALENCE_MARGIN:.0%} of AURORA's median; one-sided "
            "Mann-Whitney p-values, each Holm-corrected across the cells (below: HC under AURORA; "
            "equivalent: the larger of the two one-sided tests within the margin; above: HC over "
            "AURORA plus the margin).",
            "",
            "| quantity | HC | median | AURORA | median | margin | below (Holm) | equivalent (Holm) | "
            "above the margin (Holm) | reading |",
            "|---|---|---|---|---|---|---|---|---|---|",
        ]
        for test in equivalence:
            raw, held = test.equivalence, test.equivalence_holm
            assert raw is not None and held is not None
            lines.append(
                f"| {test.quantity} | {test.first} | {_median_text(test.first_values)} | {test.second} | "
                f"{_median_text(test.second_values)} | {raw.margin:g} | {raw.below:.3g} ({held.below:.3g}) | "
                f"{raw.equivalent:.3g} ({held.equivalent:.3g}) | {raw.above_margin:.3g} ({held.above_margin:.3g}) | "
                f"{test.reading} |"
            )
    return "\n".join([*lines, ""])


EQUIVALENCE_COLUMNS = (
    "margin",
    "p_below",
    "p_below_holm",
    "p_equivalent",
    "p_equivalent_holm",
    "p_above_margin",
    "p_above_margin_holm",
)
TESTS_COLUMNS = (
    "claim",
    "quantity",
    "first",
    "second",
    "seeds_first",
    "seeds_second",
    "first_values",
    "second_values",
    "first_median",
    "second_median",
    "holds",
    "p",
    "p_holm",
    "a12",
    "reading",
    *EQUIVALENCE_COLUMNS,
)


def _equivalence_fields(test: CellTest) -> dict[str, str]:
    raw, held = test.equivalence, test.equivalence_holm
    if raw is None or held is None:
        return dict.fromkeys(EQUIVALENCE_COLUMNS, "")
    return {
        "margin": repr(raw.margin),
        **{f"p_{name}": repr(getattr(raw, name)) for name in ("below", "equivalent", "above_margin")},
        **{f"p_{name}_holm": repr(getattr(held, name)) for name in ("below", "equivalent", "above_margin")},
    }


def tests_rows(runs: Sequence[RunResult], grids: dict[str, Grid] | None = None) -> list[dict[str, object]]:
    """claims.csv: one row per tested cell, with every seed's value."""
    budget, tests = final_tests(runs, grids)
    return [
        {
            "claim": t.claim,
            "quantity": t.quantity,
            "first": t.first,
            "second": t.second,
            "seeds_first": len(t.first_values),
            "seeds_second": len(t.second_values),
            "first_values": ";".join(repr(v) for v in t.first_values),
            "second_values": ";".join(repr(v) for v in t.second_values),
            "first_median": statistics.median_iqr(t.first_values)[1],
            "second_median": statistics.median_iqr(t.second_values)[1],
            "holds": t.holds,
            "p": repr(t.p),
            "p_holm": repr(t.p_holm),
            "a12": repr(t.a12),
            "reading": t.reading,
            **_equivalence_fields(t),
        }
        for t in tests
    ]


def readings_from_files(coverage: Sequence[Mapping[str, str]], claims: Sequence[Mapping[str, str]]) -> list[CellTest]:
    """The readings of the pre-registration that a study reported before them can still
    get from its committed files: claim 2 over the coverage curve, from coverage.csv's
    coverage at each minimum performance (the thresholds the report itself reads), and
    claim 4 as equivalence, from claims.csv's per-seed totals. The same numbers as a
    report of the runs would give (tests/studies/test_report_statistics.py)."""
    curves: dict[tuple[str, str], dict[int, list[tuple[float, float]]]] = {}
    for row in coverage:
        if row["f_min"] != "":
            per_seed = curves.setdefault((row["variant"], row["task"]), {})
            per_seed.setdefault(int(row["seed"]), []).append((float(row["f_min"]), float(row["coverage"])))
    tests: list[CellTest] = []
    plain_2 = [row for row in claims if row["claim"] == "2"]
    for reading, (name, start) in CURVE_READINGS.items():
        found = []
        for row in plain_2:
            task = row["quantity"].split("/", 1)[1]
            values = []
            for container in (row["first"], row["second"]):
                per_seed = curves.get((container, task), {})
                values.append(
                    tuple(curve_mean(*np.array(sorted(per_seed[seed])).T, start=start) for seed in sorted(per_seed))
                )
            a, b = values
            if a and b:
                holds = statistics.median_iqr(a)[1] >= statistics.median_iqr(b)[1]
                found.append((f"{name}/{task}", row["first"], row["second"], a, b, bool(holds)))
        tests += _tested(reading, found)
    plain_4 = [
        CellTest(
            4,
            row["quantity"],
            row["first"],
            row["second"],
            tuple(float(v) for v in row["first_values"].split(";")),
            tuple(float(v) for v in row["second_values"].split(";")),
            row["holds"] == "True",
            float(row["p"]),
            float(row["p_holm"]),
            float(row["a12"]),
        )
        for row in claims
        if row["claim"] == "4"
    ]
    return tests + (_equivalence_tests(plain_4) if plain_4 else [])

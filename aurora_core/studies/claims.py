"""The paper's four claims, read off a study's records at every budget it reached.

Each claim compares containers (``<variant>-<task>``, docs/experiments.md) through a
quantity that every record logs: total coverage in a task's grid (``coverage/<task>``)
or a task's declared summary (``summary/<task>/<name>``). A comparison is read on the
medians over seeds, at every evaluation count that all its runs recorded. The rules
are the ones pre-registered in docs/reproduction.md:

1. the hand-coded container of a task covers more of that task's grid than AURORA's;
2. AURORA's container covers at least as much of its task's grid as MeS's;
3. a task's declared summary (a count of some behaviour): AURORA's container of that task has some,
   the other tasks' hand-coded containers none (strict), or fewer (weak);
4. in each task's grid, every other task's hand-coded container covers at most as
   much as that task's AURORA container.

Nothing here names a task: the claims are built from the tasks and summaries that
the runs hold.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from aurora_core.algorithm.evolution import SUMMARY_PREFIX
from aurora_core.studies.report import HAND_CODED, RunResult

AURORA, MEAN_STREAMS = "aurora", "mes"
CLAIMS = {
    1: "HC-x beats AURORA on x's grid",
    2: "AURORA covers at least as much as MeS",
    "3 strict": "only AURORA finds any (HC-x: none)",
    "3 weak": "AURORA finds more than HC-x",
    4: "off-task HC covers at most AURORA's",
}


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


def _summaries(runs: Sequence[RunResult], task: str) -> list[str]:
    prefix = f"{SUMMARY_PREFIX}{task}/"
    return list(dict.fromkeys(key for run in runs for r in run.records[-1:] for key in r if key.startswith(prefix)))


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
        for key in _summaries(runs, task):
            for other in off_task:
                cells["3 strict"].append((key, aurora, other, lambda a, b: a > 0 and b == 0))
                cells["3 weak"].append((key, aurora, other, lambda a, b: a > b))
        for other in off_task:
            cells[4].append((coverage, other, aurora, lambda a, b: a <= b))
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
        row = {claim: Verdict(claim, sum(rule(one.at(budget), other.at(budget)) for one, other, rule in pairs),
                              len(pairs))
               for claim, pairs in readable.items()}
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
    lines = ["## The claims against the budget", "",
             "Medians over seeds at every evaluation count that all the compared runs "
             "recorded; a verdict counts the cells where the claim holds (docs/reproduction.md).", ""]
    if not table:
        return "\n".join(lines + ["No claim can be read: the runs lack a container it compares.", ""])
    lines += ["| evaluations | " + " | ".join(f"{claim}: {text}" for claim, text in CLAIMS.items()) + " |",
              "|---|" + "---|" * len(CLAIMS)]
    for budget, row in table:
        lines.append(f"| {budget:,} | " + " | ".join(row[claim].text for claim in CLAIMS) + " |")
    lines.append("")
    return "\n".join(lines)

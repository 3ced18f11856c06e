"""The tests a claim's cell is read with: medians and quartiles over seeds, the
Mann-Whitney U test (two-sided, or one-sided against a shifted sample), an equivalence
test of two one-sided tests against a margin, Holm-Bonferroni correction across a
claim's cells, and the Vargha-Delaney A12 effect size (docs/experiments.md says how to
read them)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

# A cell's difference counts as significant below this corrected p-value.
ALPHA = 0.05


def median_iqr(values: Sequence[float]) -> tuple[float, float, float]:
    """(first quartile, median, third quartile), numpy's linear interpolation."""
    low, median, high = np.percentile(np.asarray(values, float), [25, 50, 75])
    return float(low), float(median), float(high)


Alternative = Literal["two-sided", "less", "greater"]
# A sample: seeds' values as a sequence or an array.
Sample = Sequence[float] | np.ndarray


def mann_whitney(first: Sample, second: Sample, alternative: Alternative = "two-sided") -> float:
    """The p-value of the Mann-Whitney U test of two samples, scipy's: exact when no
    value is tied (10 seeds against 10 included), else the normal approximation with
    the tie and continuity corrections. ``less`` tests H1: ``first`` tends to be below
    ``second``; ``greater``, above. It is 1.0 when every value is the same. With 3
    seeds a side the smallest exact two-sided p is 0.1; with ties the approximation
    goes lower, to 0.047 when each side's values are all equal."""
    from scipy.stats import mannwhitneyu

    a, b = np.asarray(first, float), np.asarray(second, float)
    pooled = np.concatenate([a, b])
    if np.unique(pooled).size == 1:
        return 1.0
    method = "exact" if np.unique(pooled).size == pooled.size else "asymptotic"
    return float(mannwhitneyu(a, b, alternative=alternative, method=method).pvalue)


@dataclass(frozen=True)
class Equivalence:
    """``first`` against ``second`` with a margin d: one-sided p-values of H1 first <
    second (``below``), of the two one-sided tests H1 first > second - d and H1 first <
    second + d (``equivalent``, the larger of the two), and of H1 first > second + d
    (``above_margin``)."""

    margin: float
    below: float
    equivalent: float
    above_margin: float


def equivalence(first: Sample, second: Sample, margin: float) -> Equivalence:
    """The Mann-Whitney tests of ``first`` against ``second`` shifted by +-``margin``:
    a shift of the second sample is the null hypothesis "the two differ by the margin"
    of a two one-sided tests (TOST) procedure."""
    a, b = np.asarray(first, float), np.asarray(second, float)
    lower = mann_whitney(a, b - margin, "greater")
    upper = mann_whitney(a, b + margin, "less")
    return Equivalence(
        margin=float(margin),
        below=mann_whitney(a, b, "less"),
        equivalent=max(lower, upper),
        above_margin=mann_whitney(a, b + margin, "greater"),
    )


def holm(p_values: Sequence[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values, in the order given: the i-th smallest of m is
    multiplied by m - i (i from 0), made non-decreasing, and capped at 1."""
    order = np.argsort(np.asarray(p_values, float), kind="stable")
    m = len(order)
    adjusted = np.empty(m)
    running = 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (m - rank) * float(p_values[index])))
        adjusted[index] = running
    return adjusted.tolist()


def a12(first: Sequence[float], second: Sequence[float]) -> float:
    """Vargha and Delaney's A12: the probability that a value drawn from ``first`` is
    larger than one drawn from ``second``, ties counting half. 0.5 is no effect; 0.71 and
    above (or 0.29 and below) is conventionally a large one."""
    a, b = np.asarray(first, float)[:, None], np.asarray(second, float)[None, :]
    return float(((a > b).sum() + 0.5 * (a == b).sum()) / (a.size * b.size))

"""The tests a claim's cell is read with: medians and quartiles over seeds, a two-sided
Mann-Whitney U test, Holm-Bonferroni correction across a claim's cells, and the
Vargha-Delaney A12 effect size (docs/experiments.md says how to read them)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# A cell's difference counts as significant below this corrected p-value.
ALPHA = 0.05


def median_iqr(values: Sequence[float]) -> tuple[float, float, float]:
    """(first quartile, median, third quartile), numpy's linear interpolation."""
    low, median, high = np.percentile(np.asarray(values, float), [25, 50, 75])
    return float(low), float(median), float(high)


def mann_whitney(first: Sequence[float], second: Sequence[float]) -> float:
    """The two-sided p-value of the Mann-Whitney U test of two samples, scipy's: exact
    when no value is tied (10 seeds against 10 included), else the normal approximation
    with the tie and continuity corrections; 1.0 when every value is the same. With 3
    seeds a side the smallest exact p is 0.1: no 3-seed cell can be significant."""
    from scipy.stats import mannwhitneyu

    a, b = np.asarray(first, float), np.asarray(second, float)
    pooled = np.concatenate([a, b])
    if np.unique(pooled).size == 1:
        return 1.0
    method = "exact" if np.unique(pooled).size == pooled.size else "asymptotic"
    return float(mannwhitneyu(a, b, alternative="two-sided", method=method).pvalue)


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

"""The statistics of aurora report on synthetic samples with known outcomes."""

import pytest
from scipy.stats import mannwhitneyu

from aurora_studies import statistics


def test_separated_samples_of_ten_give_the_exact_two_sided_p_and_a12_of_one():
    high, low = list(range(10, 20)), list(range(10))
    # Exact: only 1 of the C(20, 10) orderings puts every high value above every low one.
    assert statistics.mann_whitney(high, low) == pytest.approx(2 / 184756)
    assert statistics.a12(high, low) == 1.0 and statistics.a12(low, high) == 0.0


def test_equal_samples_are_no_effect():
    assert statistics.mann_whitney([3, 3, 3], [3, 3, 3]) == 1.0
    assert statistics.a12([1, 2, 3], [1, 2, 3]) == 0.5


def test_p_values_are_scipys_with_ties():
    a, b = [5, 7, 7, 9, 12, 3], [7, 8, 2, 2, 4, 7]
    assert statistics.mann_whitney(a, b) == mannwhitneyu(a, b, alternative="two-sided", method="asymptotic").pvalue


def test_three_seeds_a_side_can_never_be_significant():
    assert statistics.mann_whitney([10, 11, 12], [1, 2, 3]) == pytest.approx(0.1)


def test_holm_multiplies_by_rank_and_keeps_the_order():
    assert statistics.holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert statistics.holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])


def test_median_iqr_is_numpys():
    assert statistics.median_iqr([1, 2, 3, 4]) == (1.75, 2.5, 3.25)

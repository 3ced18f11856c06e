"""When the encoder is retrained: iterations 10, 30, 60, 100, 150, ... (gaps grow by 10)."""

from __future__ import annotations


def encoder_update_iterations(up_to: int, first: int = 10, step: int = 10) -> list[int]:
    """Every encoder-update iteration <= ``up_to``."""
    iterations, gap, at = [], first, first
    while at <= up_to:
        iterations.append(at)
        gap += step
        at += gap
    return iterations

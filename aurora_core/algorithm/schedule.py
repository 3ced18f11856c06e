"""When the encoder is retrained: iterations 10, 30, 60, 100, 150, ... (gaps grow by 10)."""

from __future__ import annotations


def encoder_update_iterations(iterations: int, first: int = 10, step: int = 10) -> list[int]:
    """The encoder-update iterations of a run of ``iterations`` iterations.

    None falls on the last iteration: it would re-describe a container that no QD
    iteration uses, and it would end the run right after the container's drop at a
    rebuild. The paper's 15,000-iteration schedule never falls there (its last update
    is at 14,850); the quick preset's 100 would.
    """
    updates, gap, at = [], first, first
    while at < iterations:
        updates.append(at)
        gap += step
        at += gap
    return updates

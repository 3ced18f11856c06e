"""Variation operators."""

from aurora_core import hookimpl


@hookimpl
def register_variation(registry):
    registry.add(
        "polynomial",
        "aurora_plugins.variation.polynomial:PolynomialMutation",
        summary="Polynomial mutation (eta_m 10, rate 0.3), genes clipped to [0, 1]",
    )

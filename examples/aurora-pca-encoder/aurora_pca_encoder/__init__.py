"""Registers the ``pca`` encoder with aurora. Importing this module imports no jax."""

from aurora_core import hookimpl


@hookimpl
def register_encoder(registry):
    registry.add(
        "pca",
        "aurora_pca_encoder.encoder:PCAEncoder",
        summary="PCA of standardised, flattened observations (first AURORA paper)",
    )

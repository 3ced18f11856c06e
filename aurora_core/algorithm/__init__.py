"""The algorithm: AURORA's pure, jit-safe steps and their loop, the standardisation of
latent codes, the encoder schedule and the coverage metric.

It imports only the protocols, the records, jax and numpy: no plugin host, no
configuration, no files (the import contracts in pyproject.toml keep it so).
"""

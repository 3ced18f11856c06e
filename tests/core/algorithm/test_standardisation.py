"""The one masked mean and deviation (the engine's standardisation, the encoder's
input scaling and the container's spread use it) against numpy on the kept rows."""

import jax.numpy as jnp
import numpy as np

from aurora_core.algorithm.standardisation import masked_mean, masked_moments


def test_masked_moments_are_numpy_s_over_the_kept_rows_whatever_the_trailing_shape():
    rng = np.random.default_rng(0)
    mask = np.array([True, False, True, True, False, True])
    for shape in ((6, 3), (6, 4, 2)):
        values = rng.normal(size=shape).astype(np.float32)
        values[~mask] = 1e6  # dropped rows must not count
        mean, std = masked_moments(jnp.asarray(values), jnp.asarray(mask))
        np.testing.assert_allclose(mean, values[mask].mean(axis=0), rtol=1e-5)
        np.testing.assert_allclose(std, values[mask].std(axis=0), rtol=1e-5)
        np.testing.assert_array_equal(masked_mean(jnp.asarray(values), jnp.asarray(mask)), mean)


def test_no_kept_row_gives_zeros_not_nan():
    mean, std = masked_moments(jnp.ones((3, 2)), jnp.zeros(3, bool))
    assert np.asarray(mean).tolist() == [0.0, 0.0] and np.isfinite(np.asarray(std)).all()

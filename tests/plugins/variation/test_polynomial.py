import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.errors import ConfigError
from aurora_core.testing import check_variation
from aurora_plugins.variation.polynomial import PolynomialMutation


def test_mutates_about_rate_of_the_genes_and_stays_in_the_unit_box():
    parents = jax.random.uniform(jax.random.PRNGKey(0), (256, 308))
    children = PolynomialMutation().vary(jax.random.PRNGKey(1), parents)
    changed = np.asarray(children != parents).mean()
    assert 0.27 < changed < 0.33
    assert float(children.min()) >= 0.0 and float(children.max()) <= 1.0


def test_edges_are_clipped_and_steps_are_small():
    parents = jnp.full((64, 308), 1.0)
    children = PolynomialMutation(rate=1.0).vary(jax.random.PRNGKey(2), parents)
    assert float(children.max()) == 1.0
    steps = np.abs(np.asarray(PolynomialMutation(rate=1.0).vary(jax.random.PRNGKey(3), parents * 0.5) - 0.5))
    assert np.median(steps) < 0.1  # eta_m = 10 concentrates mutations near the parent


def test_same_key_same_children():
    parents = jnp.full((4, 8), 0.5)
    mutation = PolynomialMutation()
    np.testing.assert_array_equal(
        mutation.vary(jax.random.PRNGKey(5), parents), mutation.vary(jax.random.PRNGKey(5), parents)
    )


def test_rate_outside_unit_interval_is_rejected():
    with pytest.raises(ConfigError, match="rate"):
        PolynomialMutation(rate=1.5)


def test_passes_the_conformance_kit():
    parents = jax.random.uniform(jax.random.PRNGKey(0), (16, 6))
    check_variation(PolynomialMutation(), parents)

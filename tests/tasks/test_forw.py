import jax.numpy as jnp
import pytest

from aurora_core.testing import check_task
from aurora_tasks.forw import ForwardTask


def test_duty_factor_is_the_fraction_of_steps_in_contact(make_rollout):
    contacts = jnp.zeros((1, 4, 6), bool).at[0, :2, 0].set(True).at[0, :, 5].set(True)
    fitness, duty_factor = ForwardTask().evaluate(make_rollout((0.7, 0.1), contacts=contacts))
    assert duty_factor.tolist() == [[0.5, 0.0, 0.0, 0.0, 0.0, 1.0]]
    assert float(fitness[0]) == pytest.approx(0.7)


def test_grid_is_five_bins_per_leg():
    assert ForwardTask().grid_shape == (5,) * 6


def test_passes_the_conformance_kit(short_rollout):
    check_task(ForwardTask(), short_rollout, "forw")

import jax.numpy as jnp
import pytest

from aurora_tasks.roll import HalfRollTask, half_roll_angles

from .conftest import quaternion_about


def test_upright_is_pitch_plus_half_pi_and_worst(make_rollout):
    assert float(half_roll_angles(jnp.array([1.0, 0, 0, 0]))[1]) == pytest.approx(jnp.pi / 2, abs=1e-3)
    fitness, _ = HalfRollTask().evaluate(make_rollout())
    assert float(fitness[0]) == pytest.approx(-jnp.pi, abs=1e-3)


@pytest.mark.parametrize("axis", [(1, 0, 0), (0, 1, 0)])
def test_on_the_back_is_best_whichever_way_it_rolled(make_rollout, axis):
    fitness, _ = HalfRollTask().evaluate(make_rollout(final_quaternion=quaternion_about(axis, jnp.pi)))
    assert float(fitness[0]) == pytest.approx(0.0, abs=1e-3)


def test_on_the_side_is_half_way(make_rollout):
    fitness, descriptor = HalfRollTask().evaluate(
        make_rollout(final_quaternion=quaternion_about((1, 0, 0), jnp.pi / 2))
    )
    assert float(fitness[0]) == pytest.approx(-jnp.pi / 2, abs=1e-3)
    assert descriptor.shape == (1, 2)


def test_descriptor_bounds_cover_all_angles():
    task = HalfRollTask()
    assert task.descriptor_low == (-jnp.pi, -jnp.pi) and task.grid_shape == (50, 50)

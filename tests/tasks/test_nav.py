import jax.numpy as jnp
import pytest

from aurora_core.testing import check_task
from aurora_tasks.nav import NavigationTask, desired_heading, orientation_error

from .conftest import quaternion_about


@pytest.mark.parametrize(
    ("point", "heading"),
    [((1.0, 0.0), 0.0), ((0.0, 1.0), -jnp.pi), ((1.0, 1.0), jnp.pi / 2), ((1.0, -1.0), -jnp.pi / 2)],
)
def test_desired_heading_on_known_points(point, heading):
    # (0, 1) is a half circle: the heading there is pi, which wraps to -pi.
    assert float(desired_heading(jnp.array(point))) == pytest.approx(heading, abs=1e-5)


def test_orientation_error_is_zero_on_the_arc_and_minus_pi_backwards():
    assert float(orientation_error(jnp.array([1.0, 1.0]), jnp.array(jnp.pi / 2))) == pytest.approx(0.0, abs=1e-6)
    assert float(orientation_error(jnp.array([1.0, 0.0]), jnp.array(jnp.pi))) == pytest.approx(-jnp.pi, abs=1e-5)


def test_navigation_evaluates_final_position_and_heading(make_rollout):
    rollout = make_rollout((0.5, 0.5), quaternion_about((0, 0, 1), jnp.pi / 2))
    fitness, descriptor = NavigationTask().evaluate(rollout)
    assert descriptor.tolist() == [[0.5, 0.5]]
    assert float(fitness[0]) == pytest.approx(0.0, abs=1e-5)
    fitness, _ = NavigationTask().evaluate(make_rollout((0.5, 0.5)))
    assert float(fitness[0]) == pytest.approx(-jnp.pi / 2, abs=1e-5)


def test_navigation_grid_is_50_by_50_cells_of_5_cm_over_plus_minus_1_25_m():
    task = NavigationTask()
    assert task.grid_shape == (50, 50)
    assert task.descriptor_low == (-1.25, -1.25) and task.descriptor_high == (1.25, 1.25)


def test_passes_the_conformance_kit(short_rollout):
    check_task(NavigationTask(), short_rollout, "nav")

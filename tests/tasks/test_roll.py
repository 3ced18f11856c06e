"""The half-roll angles against the original's formulas (docs/original.md), on poses built by hand and at random."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from aurora_core.algorithm.metrics import coverage
from aurora_core.testing import check_task
from aurora_tasks.roll import HalfRollTask, half_roll_angles

from .conftest import compose, quaternion_about, reference_half_roll_angles

X, Y, Z = (1, 0, 0), (0, 1, 0), (0, 0, 1)
PI = np.pi
HEADINGS = np.linspace(-3.0, 3.0, 13)


def angles(quaternion):
    yaw, pitch, roll = np.asarray(half_roll_angles(jnp.asarray(quaternion)), np.float64)
    return yaw, pitch, roll


def fitness_of(quaternion, make_rollout):
    fitness, descriptor = HalfRollTask().evaluate(make_rollout(final_quaternion=quaternion))
    return float(fitness[0]), np.asarray(descriptor[0])


def wrapped(angle):
    return (angle + PI) % (2 * PI) - PI


@pytest.mark.parametrize("heading", HEADINGS)
def test_upright_has_roll_zero_yaw_the_heading_and_the_worst_fitness(heading, make_rollout):
    pose = quaternion_about(Z, heading)
    yaw, pitch, roll = angles(pose)
    assert yaw == pytest.approx(heading, abs=1e-5)
    assert pitch == pytest.approx(PI / 2, abs=1e-5)
    assert roll == pytest.approx(0.0, abs=1e-3)
    fitness, descriptor = fitness_of(pose, make_rollout)
    assert fitness == pytest.approx(-PI, abs=1e-5)
    np.testing.assert_allclose(descriptor, [yaw, roll], atol=1e-6)


@pytest.mark.parametrize("tilt_degrees", [1.0, 3.0, 10.0, 30.0])
def test_a_tilt_in_any_direction_moves_roll_by_at_most_the_tilt(tilt_degrees):
    tilt = np.radians(tilt_degrees)
    headings, directions = np.meshgrid(HEADINGS, np.linspace(0, 2 * PI, 24, endpoint=False), indexing="ij")
    poses = [
        # about a horizontal body axis
        compose(quaternion_about(Z, heading), quaternion_about((np.cos(direction), np.sin(direction), 0.0), tilt))
        for heading, direction in zip(headings.ravel(), directions.ravel(), strict=True)
    ]
    yaw, pitch, roll = np.asarray(half_roll_angles(jnp.stack(poses)), np.float64).T
    assert np.abs(roll).max() <= tilt + 1e-4, roll
    assert np.abs(pitch - PI / 2).max() <= tilt + 1e-4
    # The heading of a tilted forward axis moves by far less than the tilt.
    assert np.abs(wrapped(yaw - headings.ravel())).max() <= tilt + 1e-4


def test_near_upright_poses_fill_a_band_along_roll_zero_not_the_grid():
    # The measurement: 2,000 random headings at a 3 degree tilt filled about
    # 1,400 of the 2,500 cells under the old ZYX convention.
    rng = np.random.default_rng(0)
    headings, directions = rng.uniform(-PI, PI, 2000), rng.uniform(0, 2 * PI, 2000)
    poses = [
        compose(quaternion_about(Z, h), quaternion_about((np.cos(d), np.sin(d), 0.0), np.radians(3)))
        for h, d in zip(headings, directions, strict=False)
    ]
    yaw, _, roll = np.asarray(half_roll_angles(jnp.stack(poses))).T
    task = HalfRollTask()
    cells = coverage(
        np.stack([yaw, roll], 1), np.zeros(2000), task.descriptor_low, task.descriptor_high, task.grid_shape
    )
    assert np.abs(roll).max() <= np.radians(3) + 1e-4
    assert cells <= 2 * task.grid_shape[0], cells


@pytest.mark.parametrize("heading", HEADINGS)
@pytest.mark.parametrize("direction", [1, -1])
def test_a_sideways_half_roll_onto_the_back_ends_at_roll_pi(heading, direction, make_rollout):
    pose = compose(quaternion_about(Z, heading), quaternion_about(X, direction * PI))
    yaw, pitch, roll = angles(pose)
    assert abs(roll) == pytest.approx(PI, abs=1e-3)
    assert yaw == pytest.approx(heading, abs=1e-5)
    fitness, _ = fitness_of(pose, make_rollout)
    assert fitness == pytest.approx(0.0, abs=1e-5)


@pytest.mark.parametrize("direction", [1, -1], ids=["forward-flip", "backward-flip"])
def test_a_full_flip_onto_the_back_ends_in_a_corner(direction, make_rollout):
    # A flip turns the forward axis round: yaw and roll both end at +-pi.
    pose = quaternion_about(Y, direction * PI)
    yaw, pitch, roll = angles(pose)
    assert abs(yaw) == pytest.approx(PI, abs=1e-3) and abs(roll) == pytest.approx(PI, abs=1e-3)
    assert fitness_of(pose, make_rollout)[0] == pytest.approx(0.0, abs=1e-5)


@pytest.mark.parametrize(
    "angle, pitch_expected",
    [(2 * PI / 3, -5 * PI / 6), (-2 * PI / 3, -PI / 6), (PI / 3, 5 * PI / 6), (-PI / 3, PI / 6)],
    ids=["nose-down-past-vertical", "nose-up-past-vertical", "nose-down-60", "nose-up-60"],
)
def test_part_flips_have_the_pitch_of_the_forward_axis(angle, pitch_expected, make_rollout):
    pose = quaternion_about(Y, angle)  # a positive angle about body y lowers the nose
    yaw, pitch, roll = angles(pose)
    assert pitch == pytest.approx(pitch_expected, abs=1e-4)
    past_vertical = abs(angle) > PI / 2
    assert abs(yaw) == pytest.approx(PI if past_vertical else 0.0, abs=1e-4)
    assert abs(roll) == pytest.approx(PI if past_vertical else 0.0, abs=1e-3)
    assert fitness_of(pose, make_rollout)[0] == pytest.approx(-abs(pitch_expected + PI / 2), abs=1e-4)


@pytest.mark.parametrize("side", [1, -1], ids=["right-side-down", "left-side-down"])
def test_lying_on_a_side_has_roll_half_pi_and_pitch_switches_at_the_side(side, make_rollout):
    # The sign of pitch is that of the up axis's height, so the fitness jumps from -pi
    # to 0 as the robot passes its side: the original's definition.
    before = quaternion_about(X, side * (PI / 2 - 0.01))
    after = quaternion_about(X, side * (PI / 2 + 0.01))
    for pose, offset in ((before, -0.01), (after, 0.01)):
        yaw, pitch, roll = angles(pose)
        assert yaw == pytest.approx(0.0, abs=1e-5)
        assert roll == pytest.approx(side * (PI / 2 + offset), abs=1e-4)
    assert angles(before)[1] == pytest.approx(PI / 2, abs=1e-4)
    assert angles(after)[1] == pytest.approx(-PI / 2, abs=1e-4)
    assert fitness_of(before, make_rollout)[0] == pytest.approx(-PI, abs=1e-4)
    assert fitness_of(after, make_rollout)[0] == pytest.approx(0.0, abs=1e-4)


@pytest.mark.parametrize("heading", HEADINGS)
@pytest.mark.parametrize("nose", [-1, 1], ids=["nose-up", "nose-down"])
def test_a_vertical_forward_axis_takes_its_heading_from_the_side_it_rose_from(heading, nose):
    vertical = compose(quaternion_about(Z, heading), quaternion_about(Y, nose * PI / 2))
    nearly = compose(quaternion_about(Z, heading), quaternion_about(Y, nose * (PI / 2 - 1e-3)))
    exact, close = np.array(angles(vertical)), np.array(angles(nearly))
    assert np.all(np.isfinite(exact))
    assert exact[0] == pytest.approx(heading, abs=1e-4)
    assert exact[2] == pytest.approx(0.0, abs=1e-3)
    # |pitch| = acos(f . z): 0 nose up, pi nose down, where the sign switches.
    assert abs(exact[1]) == pytest.approx(0.0 if nose < 0 else PI, abs=1e-3)
    np.testing.assert_allclose(wrapped(exact - close)[[0, 2]], 0.0, atol=2e-3)


def test_random_rotations_match_an_independent_formulation():
    rng = np.random.default_rng(1)
    q = rng.normal(size=(5000, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    expected, clear = reference_half_roll_angles(q)
    ours = np.asarray(half_roll_angles(jnp.asarray(q, jnp.float32)), np.float64)
    assert clear.sum() > 4500
    np.testing.assert_allclose(wrapped(ours[clear] - expected[clear]), 0, atol=2e-3)


def test_real_rollouts_score_the_formulas_of_their_final_orientation(random_policy_episodes):
    rollout = random_policy_episodes
    final = np.asarray(rollout.extras["torso_quaternion"][:, -1], np.float64)
    expected, _ = reference_half_roll_angles(final / np.linalg.norm(final, axis=1, keepdims=True))
    yaw, pitch, roll = expected.T
    fitness, descriptor = HalfRollTask().evaluate(rollout)
    np.testing.assert_allclose(np.asarray(fitness), -np.abs(pitch + PI / 2), atol=2e-3)
    np.testing.assert_allclose(wrapped(np.asarray(descriptor) - np.stack([yaw, roll], 1)), 0, atol=2e-3)
    # Random policies mostly stay near upright: roll then stays near 0.
    assert np.median(np.abs(roll)) < 0.5


def test_quaternion_sign_does_not_matter():
    q = jax.random.normal(jax.random.PRNGKey(3), (200, 4))
    q = q / jnp.linalg.norm(q, axis=1, keepdims=True)
    np.testing.assert_allclose(half_roll_angles(q), half_roll_angles(-q), atol=1e-5)


def test_descriptor_bounds_cover_all_angles():
    task = HalfRollTask()
    assert task.descriptor_low == (-PI, -PI) and task.grid_shape == (50, 50)


def test_passes_the_conformance_kit(short_rollout):
    check_task(HalfRollTask(), short_rollout, "roll")


def test_summaries_count_half_rolls_at_each_pitch_margin_as_a_loop_does():
    rng = np.random.default_rng(3)
    final_pitch = rng.uniform(-PI, PI, 400)
    fitness = -np.abs(final_pitch + PI / 2)
    yaw_roll = rng.uniform(-PI, PI, (400, 2))
    found = HalfRollTask().summaries(yaw_roll, fitness)

    assert set(found) == {
        f"{name}{suffix}" for name in ("half_rolls", "half_roll_cells") for suffix in ("", "@0.1rad", "@0.25rad")
    }
    for margin, suffix in [(0.5, ""), (0.25, "@0.25rad"), (0.1, "@0.1rad")]:
        on_back = [i for i, pitch in enumerate(final_pitch) if abs(pitch + PI / 2) < margin]
        cells = {tuple(min(49, int((a + PI) / (2 * PI) * 50)) for a in yaw_roll[i]) for i in on_back}
        assert found[f"half_rolls{suffix}"] == len(on_back) > 0
        assert found[f"half_roll_cells{suffix}"] == len(cells)
    assert found["half_rolls@0.1rad"] < found["half_rolls@0.25rad"] < found["half_rolls"]

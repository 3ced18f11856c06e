"""The hexapod behaves like a robot on every simulator: it stands, walks a tripod gait,
and lies on its back. The same tests and tolerances hold for brax and mujoco."""

import jax.numpy as jnp
import numpy as np

from aurora_tasks.forw import ForwardTask
from aurora_tasks.roll import HalfRollTask


def test_all_zero_targets_stand_still_on_six_feet(scripted_rollouts):
    rollout = scripted_rollouts["stand"]
    height = np.asarray(rollout.extras["torso_position"][0, :, 2])
    assert height.min() > 0.10, "the torso sank towards the floor"
    assert 0.12 < height[-1] < 0.14, "the neutral pose stands about 0.13 m high"
    assert np.asarray(rollout.extras["foot_contact"][0]).mean(axis=0).min() > 0.95
    drift = np.linalg.norm(np.asarray(rollout.extras["torso_position"][0, -1, :2]))
    assert drift < 0.01
    assert np.abs(np.asarray(rollout.extras["torso_euler"][0, -1, 1:])).max() < 0.05
    assert bool(rollout.valid[0])


def test_tripod_gait_walks_forward_with_duty_factor_near_half(scripted_rollouts):
    rollout = scripted_rollouts["tripod"]
    forward, duty_factor = ForwardTask().evaluate(rollout)
    assert 0.7 < float(forward[0]) < 1.4, "the tripod gait walks about 1 m in 3 s"
    assert abs(float(rollout.extras["torso_position"][0, -1, 1])) < 0.25
    assert np.all(np.abs(np.asarray(duty_factor[0]) - 0.5) < 0.2), duty_factor
    assert bool(rollout.valid[0])


def test_the_torso_stays_near_its_standing_height_while_walking(scripted_rollouts):
    # The feet's own heights are not in the record; the torso is what a sinking foot would pull down.
    height = np.asarray(scripted_rollouts["tripod"].extras["torso_position"][0, :, 2])
    assert height.min() > 0.09


def test_roll_fitness_is_worst_upright_and_best_on_the_back(scripted_rollouts, upside_down_rollout):
    upright, _ = HalfRollTask().evaluate(scripted_rollouts["stand"])
    on_back, _ = HalfRollTask().evaluate(upside_down_rollout)
    assert float(upright[0]) < -jnp.pi + 0.1
    assert float(on_back[0]) > -0.1


def test_nan_actions_make_the_rollout_invalid(scripted_rollouts):
    assert not bool(scripted_rollouts["nan"].valid[0])
    assert np.all(np.isfinite(np.asarray(scripted_rollouts["nan"].observation)))


def test_record_shapes(scripted_rollouts):
    rollout = scripted_rollouts["stand"]
    assert rollout.extras["joint_angles"].shape == (1, 150, 18)
    assert rollout.extras["joint_velocities"].shape == (1, 150, 18)
    assert rollout.extras["torso_position"].shape == (1, 150, 3)
    assert rollout.extras["torso_quaternion"].shape == (1, 150, 4)
    assert rollout.extras["torso_euler"].shape == (1, 150, 3)
    assert rollout.extras["foot_contact"].shape == (1, 600, 6)
    assert rollout.observation.shape == (1, 30, 18)
    assert rollout.valid.shape == (1,)

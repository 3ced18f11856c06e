"""The mujoco factory: the options both robots share default to what both robots use."""

import dataclasses
import inspect

from aurora_plugins.mjcf_robot.simulator import MjcfRobot
from aurora_plugins.mujoco_hexapod.factory import mujoco
from aurora_plugins.mujoco_hexapod.simulator import MujocoHexapod


def default_of(cls, name):
    return {f.name: f.default for f in dataclasses.fields(cls)}[name]


def test_the_shared_options_default_to_both_robots_own_defaults():
    parameters = inspect.signature(mujoco).parameters
    for name in ("episode_steps", "observation_every"):
        assert parameters[name].default == default_of(MujocoHexapod, name) == default_of(MjcfRobot, name), name

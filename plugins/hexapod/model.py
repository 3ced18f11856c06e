"""The pexod hexapod, whatever engine simulates it: its model file, servo model,
joint mapping, episode settings and how an episode becomes a Rollout record.

Functions that both simulators call take ``xp`` (numpy or jax.numpy), because the
mujoco simulator runs them on the host between physics steps and brax inside jit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import jax
import jax.numpy as jnp

from aurora_core.plugin_api import ConfigError, Rollout, require_positive_integers
from aurora_plugins.hexapod.rotations import quaternion_to_euler_zyx

MODEL_PATH = Path(__file__).with_name("pexod.xml")
LEGS = ("front_right", "middle_right", "rear_right", "rear_left", "middle_left", "front_left")
JOINTS_PER_LEG = 3  # hip, knee, ankle; the ankle is always driven to minus the knee
JOINT_COUNT = len(LEGS) * JOINTS_PER_LEG
CONTROLLED_JOINTS = tuple(leg * JOINTS_PER_LEG + j for leg in range(len(LEGS)) for j in (0, 1))
JOINT_LIMIT = 1.5708
# The controller's target range per joint kind, (hip, knee) in rad; the ankle follows
# minus the knee. "full" spans the joint limits, this project's default; "original" is
# what the original implementation's hexapod controller used (docs/robot.md).
NAMED_AMPLITUDES = {"full": (JOINT_LIMIT, JOINT_LIMIT), "original": (math.pi / 8, math.pi / 4)}
SERVO_GAIN = 21.0  # 1/s: velocity command per radian of position error, as the real servos
SERVO_MAX_SPEED = 5.0  # rad/s, the servos' rated speed (the actuators' ctrlrange)
EXPLOSION_SPEED = 50.0  # m/s or rad/s: no servo-driven hexapod gets near this
ARENA_RADIUS = 10.0  # m: a torso farther than this from the start has been flung away
FOOT_OFFSET = (0.05000, 0.0, -0.14988)  # foot centre in the tibia frame (pexod.xml)
FOOT_RADIUS = 0.025
CONTACT_TOLERANCE = 0.002  # m: a foot this close to the floor plane touches it


def feet_touching(foot_centre_heights):
    """Foot contact on the flat floor, from the heights of the foot spheres' centres.

    Both simulators use this one geometric rule, so that the duty factor means the
    same in each: MuJoCo's own contact list misses feet that skim the floor (the
    tripod gait's front feet: 0.14 against 0.43 of the time), with the same motion.
    """
    return foot_centre_heights <= FOOT_RADIUS + CONTACT_TOLERANCE


def parse_amplitudes(text: str) -> tuple[float, float]:
    """The (hip, knee) target range of an ``amplitudes`` option: a name of
    NAMED_AMPLITUDES, or "HIP,KNEE" in rad, each in (0, JOINT_LIMIT]."""
    if text in NAMED_AMPLITUDES:
        return NAMED_AMPLITUDES[text]
    valid = f"valid: {', '.join(NAMED_AMPLITUDES)}, or HIP,KNEE in rad within (0, {JOINT_LIMIT}]"
    try:
        hip, knee = (float(part) for part in str(text).split(","))
    except ValueError:
        raise ConfigError(f"unknown amplitudes {text!r}; {valid}") from None
    if not (0 < hip <= JOINT_LIMIT and 0 < knee <= JOINT_LIMIT):
        raise ConfigError(f"amplitudes {text!r} out of range; {valid}")
    return hip, knee


def joint_targets(action, amplitudes: tuple[float, float], xp=jnp):
    """Actions [..., 12] (hip, knee per leg) to target angles [..., 18], ankle = -knee,
    each clipped to its joint kind's amplitude (hip, knee)."""
    pairs = action.reshape(*action.shape[:-1], len(LEGS), 2)
    limit = xp.asarray(amplitudes, dtype=pairs.dtype)
    pairs = xp.clip(pairs, -limit, limit)
    targets = xp.concatenate([pairs, -pairs[..., 1:2]], axis=-1)
    return targets.reshape(*action.shape[:-1], JOINT_COUNT)


def servo_velocity(targets, angles, xp=jnp):
    """The velocity command of a position servo: proportional to the error, capped at
    the rated speed. The actuators then apply it, torque-limited to 4 N m."""
    return xp.clip(SERVO_GAIN * (targets - angles), -SERVO_MAX_SPEED, SERVO_MAX_SPEED)


def controller_inputs(angles, velocities, xp=jnp):
    """The controlled joints' angles then velocities, [..., 24]."""
    controlled = list(CONTROLLED_JOINTS)
    return xp.concatenate([angles[..., controlled], velocities[..., controlled]], axis=-1)


def is_valid(q, position, quaternion, root_velocity) -> jax.Array:
    """False for an episode whose state went non-finite or exploded (one episode's arrays)."""
    finite = jnp.all(jnp.isfinite(q)) & jnp.all(jnp.isfinite(position))
    finite &= jnp.all(jnp.isfinite(quaternion)) & jnp.all(jnp.isfinite(root_velocity))
    calm = jnp.all(jnp.abs(root_velocity) < EXPLOSION_SPEED)
    calm &= jnp.all(jnp.abs(position) < ARENA_RADIUS)
    return finite & calm


@dataclass(frozen=True)
class HexapodEpisode:
    """The settings every hexapod simulator shares: 3 s at 50 Hz by default."""

    episode_steps: int = 150
    substeps: int = 4
    observation_every: int = 5
    start_height: float = 0.15
    start_upside_down: bool = False
    # The controller's target range: "full" (+-pi/2 at hip and knee, the joint limits),
    # "original" (hip +-pi/8, knee +-pi/4) or "HIP,KNEE" in rad; the MLP's output scale
    # follows it through action_scale.
    amplitudes: str = "full"

    # The robot's, not settings: unannotated, they are class constants, not fields, so not
    # options (a ClassVar would not satisfy the protocols' read-only properties in pyright).
    controller_input_size = 2 * len(CONTROLLED_JOINTS)
    action_size = len(CONTROLLED_JOINTS)
    # The extra whose first two columns are where the body is over the ground: pictures draw its path.
    position_extra = "torso_position"
    # The observation's columns of the same position (x, y): after the controlled joints.
    position_observation_columns = (len(CONTROLLED_JOINTS), len(CONTROLLED_JOINTS) + 1)

    def __post_init__(self) -> None:
        require_positive_integers(self, ("episode_steps", "substeps", "observation_every"))
        parse_amplitudes(self.amplitudes)
        if self.episode_steps % self.observation_every:
            raise ConfigError(
                f"episode_steps ({self.episode_steps}) must be a multiple of "
                f"observation_every ({self.observation_every})"
            )

    @property
    def joint_amplitudes(self) -> tuple[float, float]:
        """(hip, knee) in rad: the largest target the controller gives each joint kind."""
        return parse_amplitudes(self.amplitudes)

    @property
    def action_scale(self) -> tuple[float, ...]:
        """Per action (hip, knee of each leg in LEGS order), the largest target in rad."""
        return self.joint_amplitudes * len(LEGS)

    @property
    def observation_shape(self) -> tuple[int, int]:
        # The controlled joint angles, then torso position (3) and Euler angles (3).
        return (self.episode_steps // self.observation_every, len(CONTROLLED_JOINTS) + 6)

    @property
    def extras(self) -> dict[str, tuple[int, ...]]:
        """What the hexapod records besides the observation, per episode (docs/robot.md)."""
        steps = self.episode_steps
        return {
            "joint_angles": (steps, JOINT_COUNT),  # rad, every joint in model order
            "joint_velocities": (steps, JOINT_COUNT),  # rad/s
            "torso_position": (steps, 3),  # m, world frame
            "torso_quaternion": (steps, 4),  # (w, x, y, z), body to world
            "torso_euler": (steps, 3),  # rad, (yaw, pitch, roll) intrinsic z-y'-x''
            "foot_contact": (steps * self.substeps, len(LEGS)),  # bool, every physics step
        }

    def episode_record(self, q, qd, position, quaternion, contacts, valid) -> Rollout:
        """The Rollout of one episode ([T, ...] arrays per control step, contacts
        [T * substeps, 6]) or of a batch (the same with a leading axis B)."""
        return full_state_record(
            q, qd, position, quaternion, contacts, valid, self.observation_every, CONTROLLED_JOINTS
        )


def full_state_record(q, qd, position, quaternion, contacts, valid, observation_every: int, observed_joints=None):
    """An episode's Rollout from its record at each control step ([..., T, ...] arrays):
    the observation samples every ``observation_every``-th step of the joints
    (``observed_joints`` of them, or all), the torso position and its Euler angles, and
    the extras keep every stream whole (docs/robot.md). The hexapod and any robot from
    its file (aurora_plugins.mjcf_robot) record their episodes alike."""
    euler = quaternion_to_euler_zyx(quaternion)
    sampled = slice(observation_every - 1, None, observation_every)
    joints = q[..., sampled, :] if observed_joints is None else q[..., sampled, :][..., list(observed_joints)]
    observation = jnp.concatenate([joints, position[..., sampled, :], euler[..., sampled, :]], axis=-1)
    extras = {
        "joint_angles": q,
        "joint_velocities": qd,
        "torso_position": position,
        "torso_quaternion": quaternion,
        "torso_euler": euler,
        "foot_contact": contacts,
    }
    return Rollout(observation=jnp.nan_to_num(observation), valid=valid, extras=extras)

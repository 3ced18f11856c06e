"""The pexod hexapod in Brax: batched, deterministic 3 s episodes at 50 Hz."""

from __future__ import annotations

import functools
import importlib
from dataclasses import dataclass
from pathlib import Path

import jax
import jax.numpy as jnp

from aurora_core.config import require_positive_integers
from aurora_core.errors import ConfigError
from aurora_core.protocols import Controller, PyTree
from aurora_core.records import Rollout
from aurora_core.rotations import quaternion_to_euler_zyx, quaternion_to_matrix

MODEL_PATH = Path(__file__).with_name("pexod.xml")
PIPELINES = ("mjx", "generalized", "positional", "spring")
LEGS = ("front_right", "middle_right", "rear_right", "rear_left", "middle_left", "front_left")
JOINTS_PER_LEG = 3  # hip, knee, ankle; the ankle is always driven to minus the knee
FOOT_OFFSET = (0.05000, 0.0, -0.14988)  # foot centre in the tibia frame (pexod.xml)
FOOT_RADIUS = 0.025
CONTACT_TOLERANCE = 0.002  # m: a foot this close to the floor plane touches it
JOINT_LIMIT = 1.5708
SERVO_GAIN = 21.0  # 1/s: velocity command per radian of position error, as the real servos
SERVO_MAX_SPEED = 5.0  # rad/s, the servos' rated speed (the actuators' ctrlrange)
EXPLOSION_SPEED = 50.0  # m/s or rad/s: no servo-driven hexapod gets near this
CONTROLLED_JOINTS = tuple(leg * JOINTS_PER_LEG + j for leg in range(len(LEGS)) for j in (0, 1))


@functools.lru_cache(maxsize=None)
def load_system(pipeline: str):
    """The Brax System of pexod.xml, tuned per pipeline (cached: parsing is slow)."""
    from brax.io import mjcf

    # Concrete arrays even when first called under jit, so the cache holds no tracers.
    with jax.ensure_compile_time_eval():
        system = mjcf.load(MODEL_PATH)
    return system


def is_valid(q, position, quaternion, root_velocity) -> jax.Array:
    """False for an episode whose state went non-finite or exploded (one episode's arrays)."""
    finite = jnp.all(jnp.isfinite(q)) & jnp.all(jnp.isfinite(position))
    finite &= jnp.all(jnp.isfinite(quaternion)) & jnp.all(jnp.isfinite(root_velocity))
    calm = jnp.all(jnp.abs(root_velocity) < EXPLOSION_SPEED) & jnp.all(jnp.abs(position) < 10.0)
    return finite & calm


@dataclass(frozen=True)
class BraxHexapod:
    """Rolls MLP (or any Controller) policies out on the pexod hexapod.

    ``pipeline`` picks the Brax physics pipeline; see docs/benchmarks.md for how they
    compare here. Control runs at 1 / (timestep * substeps) Hz (50 Hz by default).
    """

    pipeline: str = "mjx"
    episode_steps: int = 150
    substeps: int = 4
    observation_every: int = 5
    start_height: float = 0.15
    start_upside_down: bool = False

    controller_input_size: int = 24
    action_size: int = 12

    def __post_init__(self) -> None:
        if self.pipeline not in PIPELINES:
            raise ConfigError(
                f"unknown Brax pipeline {self.pipeline!r}; valid pipelines: {', '.join(PIPELINES)}"
            )
        require_positive_integers(self, ("episode_steps", "substeps", "observation_every"))
        if self.episode_steps % self.observation_every:
            raise ConfigError(
                f"episode_steps ({self.episode_steps}) must be a multiple of "
                f"observation_every ({self.observation_every})"
            )

    @property
    def observation_shape(self) -> tuple[int, int]:
        # The controlled joint angles, then torso position (3) and Euler angles (3).
        return (self.episode_steps // self.observation_every, len(CONTROLLED_JOINTS) + 6)

    @property
    def control_dt(self) -> float:
        return float(load_system(self.pipeline).opt.timestep) * self.substeps

    def rollout(self, controller: Controller, params: PyTree) -> Rollout:
        simulate = functools.partial(self._simulate, controller, record_links=False)
        return jax.vmap(lambda p: simulate(p)[0])(params)

    def render_html(self, controller: Controller, params: PyTree) -> str:
        """An interactive brax.io.html page of one policy's episode (unbatched params)."""
        from types import SimpleNamespace

        from brax.base import Transform
        from brax.io import html

        simulate = jax.jit(functools.partial(self._simulate, controller, record_links=True))
        _, (positions, rotations) = simulate(params)
        frames = [
            SimpleNamespace(x=Transform(pos=positions[t], rot=rotations[t]))
            for t in range(positions.shape[0])
        ]
        return html.render(load_system(self.pipeline), frames, colab=False)

    def _pipeline_module(self):
        return importlib.import_module(f"brax.{self.pipeline}.pipeline")

    def initial_state(self):
        system = load_system(self.pipeline)
        q = system.init_q.at[2].set(self.start_height)
        if self.start_upside_down:
            q = q.at[3:7].set(jnp.array([0.0, 1.0, 0.0, 0.0]))  # half a turn about x
        return self._pipeline_module().init(system, q, jnp.zeros(system.qd_size()))

    def _simulate(self, controller: Controller, params: PyTree, record_links: bool):
        """One episode: its Rollout record, and every link's pose per control step if asked."""
        system = load_system(self.pipeline)
        pipeline = self._pipeline_module()
        tibia_links = jnp.array([system.link_names.index(f"{leg}_tibia") for leg in LEGS])
        foot_offset = jnp.array(FOOT_OFFSET)
        controlled = jnp.array(CONTROLLED_JOINTS)

        def foot_contacts(state) -> jax.Array:
            rotation = quaternion_to_matrix(state.x.rot[tibia_links])
            feet = state.x.pos[tibia_links] + rotation @ foot_offset
            return feet[:, 2] <= FOOT_RADIUS + CONTACT_TOLERANCE

        def physics_step(state, targets):
            # Position servos as the real ones work: a velocity command proportional to
            # the position error, capped at the rated speed, then torque-limited.
            error = targets - state.q[7:]
            velocity = jnp.clip(SERVO_GAIN * error, -SERVO_MAX_SPEED, SERVO_MAX_SPEED)
            state = pipeline.step(system, state, velocity)
            return state, foot_contacts(state)

        control_dt = self.control_dt

        def control_step(state, step):
            joints_q, joints_qd = state.q[7:], state.qd[6:]
            inputs = jnp.concatenate([joints_q[controlled], joints_qd[controlled]])
            action = controller.act(params, inputs, step * control_dt).reshape(6, 2)
            targets = jnp.concatenate([action, -action[:, 1:2]], axis=1).reshape(-1)
            targets = jnp.clip(targets, -JOINT_LIMIT, JOINT_LIMIT)
            state, contacts = jax.lax.scan(
                lambda s, _: physics_step(s, targets), state, None, length=self.substeps
            )
            record = (state.q[7:], state.qd[6:], state.q[:3], state.q[3:7], state.qd[:6], contacts)
            links = (state.x.pos, state.x.rot) if record_links else None
            return state, (record, links)

        _, ((q, qd, position, quaternion, root_velocity, contacts), links) = jax.lax.scan(
            control_step, self.initial_state(), jnp.arange(self.episode_steps)
        )
        euler = quaternion_to_euler_zyx(quaternion)
        sampled = slice(self.observation_every - 1, None, self.observation_every)
        observation = jnp.concatenate(
            [q[sampled][:, controlled], position[sampled], euler[sampled]], axis=1
        )
        rollout = Rollout(
            joint_angles=q,
            joint_velocities=qd,
            torso_position=position,
            torso_quaternion=quaternion,
            torso_euler=euler,
            foot_contact=contacts.reshape(-1, len(LEGS)),
            observation=jnp.nan_to_num(observation),
            valid=is_valid(q, position, quaternion, root_velocity),
        )
        return rollout, links

"""Any robot of an MJCF file, on MuJoCo's C library: ``--sim mujoco -o sim.model=PATH``.

What differs from the pexod hexapod (aurora_plugins.mujoco_hexapod), whose servo model
and joint mapping stay its own:

- control: the model's own actuators, one controller output each, scaled to the
  actuator's ctrlrange (centre +- half its width) and held for a control period; the
  physics of one control period is one ``mujoco.rollout`` call;
- the controller's inputs: the positions, then the velocities, of every joint of the
  robot (the root body's subtree, the root's own joints left out);
- what the encoder sees (the observation): the same joint positions, then the root
  body's world position and Euler angles, sampled every ``observation_every`` steps;
- the extras the tasks read keep the hexapod's names: ``torso_*`` is the root body's
  world pose (its free joint's qpos, or forward kinematics for a root carried by slide
  and hinge joints), and ``foot_contact`` whether each of ``feet`` touches the floor
  at each physics step (aurora_plugins.mjcf_robot.model's contact sensors).
"""

# mujoco's compiled bindings ship without complete type stubs.
# pyright: reportAttributeAccessIssue=false

from __future__ import annotations

import functools
import os
from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np

from aurora_core.plugin_api import ConfigError, Controller, EpisodeShapes, PyTree, Rollout, require_positive_integers
from aurora_plugins.hexapod.model import full_state_record
from aurora_plugins.hexapod.shapes import posed_shapes
from aurora_plugins.mjcf_robot.model import RobotModel, contact_addresses, load_robot
from aurora_plugins.mjcf_robot.rollout_pool import RolloutPool

# An episode whose root moves faster than this, or ends farther than ARENA_RADIUS from
# its start, has been flung by the solver, not walked: it is invalid, as on the hexapod.
EXPLOSION_SPEED = 50.0  # m/s
ARENA_RADIUS = 100.0  # m


@functools.cache
def thread_pool(path: str, root: str | None, feet: tuple[str, ...] | None, threads: int) -> RolloutPool:
    """The persistent rollout pool of ``threads`` threads for one robot: one MjData per
    thread, and one more, the host's own, for the root pose's forward kinematics."""
    return RolloutPool(load_robot(path, root, feet).model, threads, max(threads, 1) + 1)


@dataclass(frozen=True)
class RobotEpisode:
    """The episode of the robot of an MJCF file (``model``), whichever engine steps it.

    ``root`` defaults to the first body with a free joint, else the first child of the
    worldbody with a joint; ``feet`` to the robot's bodies that touch the floor after a
    second at rest. The physics step is the model's own ``<option timestep>``; one
    control period (``control_period``, rounded to whole physics steps) holds each
    action; an episode is ``episode_steps`` control periods.
    """

    model: str
    root: str | None = None
    feet: tuple[str, ...] | None = None
    episode_steps: int = 150
    control_period: float = 0.02
    observation_every: int = 5

    # Where the body is over the ground: its columns in the observation, after the joints.
    position_extra = "torso_position"

    def __post_init__(self) -> None:
        require_positive_integers(self, ("episode_steps", "observation_every"))
        if self.episode_steps % self.observation_every:
            raise ConfigError(
                f"episode_steps ({self.episode_steps}) must be a multiple of "
                f"observation_every ({self.observation_every})"
            )
        if not (isinstance(self.control_period, (int, float)) and self.control_period > 0):
            raise ConfigError(f"control_period must be a positive number of seconds, got {self.control_period!r}")
        self.robot  # noqa: B018  (loads and checks the file now, before anything compiles)

    @property
    def robot(self) -> RobotModel:
        """The checked model, with aurora's sensors."""
        return load_robot(self.model, self.root, self.feet)

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return max(1, round(self.control_period / float(self.robot.model.opt.timestep)))

    @property
    def control_dt(self) -> float:
        return float(self.robot.model.opt.timestep) * self.substeps

    @property
    def joint_count(self) -> int:
        return len(self.robot.joint_qpos)

    @property
    def controller_input_size(self) -> int:
        return len(self.robot.joint_qpos) + len(self.robot.joint_qvel)

    @property
    def action_size(self) -> int:
        return int(self.robot.model.nu)

    @property
    def action_scale(self) -> tuple[float, ...]:
        """Half of each actuator's ctrlrange: the controller's outputs go about its centre."""
        return self.robot.control_half_range

    @property
    def position_observation_columns(self) -> tuple[int, int]:
        return (self.joint_count, self.joint_count + 1)

    @property
    def observation_shape(self) -> tuple[int, int]:
        return (self.episode_steps // self.observation_every, self.joint_count + 6)

    @property
    def extras(self) -> dict[str, tuple[int, ...]]:
        steps = self.episode_steps
        return {
            "joint_angles": (steps, self.joint_count),  # the robot's joint positions (qpos)
            "joint_velocities": (steps, len(self.robot.joint_qvel)),
            "torso_position": (steps, 3),  # m, the root body's, world frame
            "torso_quaternion": (steps, 4),  # (w, x, y, z), root body to world
            "torso_euler": (steps, 3),  # rad, (yaw, pitch, roll) intrinsic z-y'-x''
            "foot_contact": (steps * self.substeps, len(self.robot.feet)),  # bool, every physics step
        }

    @property
    def initial_state_noise(self) -> dict[str, tuple[int, ...]]:
        """Re-evaluation under perturbation (aurora_core.protocols.Perturbable): noise on
        the start pose's joint positions (the controller's inputs; the root's are not
        among them), in the joints' own units (rad for a hinge)."""
        return {"initial_joint_angles": (len(self.robot.joint_qpos),)}

    def episode_record(
        self,
        q: jax.Array,
        qd: jax.Array,
        position: jax.Array,
        quaternion: jax.Array,
        contacts: jax.Array,
        valid: jax.Array,
    ) -> Rollout:
        """The Rollout of a batch of episodes from their records at every control step
        ([B, T, ...]; contacts [B, T * substeps, feet]), invalid where ``valid`` is False
        or the root was flung (moved faster than EXPLOSION_SPEED, or ended farther than
        ARENA_RADIUS from its start)."""
        step_speed = jnp.linalg.norm(jnp.diff(position, axis=1), axis=-1) / self.control_dt
        valid &= jnp.all(jnp.isfinite(q), axis=(1, 2)) & jnp.all(jnp.isfinite(position), axis=(1, 2))
        valid &= jnp.all(jnp.isfinite(quaternion), axis=(1, 2))
        valid &= jnp.all(step_speed < EXPLOSION_SPEED, axis=1)
        valid &= jnp.linalg.norm(position[:, -1] - position[:, 0], axis=-1) < ARENA_RADIUS
        return full_state_record(q, qd, position, quaternion, contacts, valid, self.observation_every)


@dataclass(frozen=True)
class MjcfRobot(RobotEpisode):
    """Rolls policies out on the robot of an MJCF file on MuJoCo's C library, ``threads``
    at once (default: every core)."""

    threads: int | None = None

    def __post_init__(self) -> None:
        if self.threads is not None:
            require_positive_integers(self, ("threads",))
        super().__post_init__()

    @property
    def thread_count(self) -> int:
        return self.threads if self.threads is not None else (os.cpu_count() or 1)

    def initial_state(self) -> np.ndarray:
        """The mjSTATE_FULLPHYSICS vector of the model's initial pose (qpos0, at rest)."""
        import mujoco

        model = self.robot.model
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        state = np.zeros(mujoco.mj_stateSize(model, spec))
        mujoco.mj_getState(model, data, state, spec)
        return state

    def rollout(self, controller: Controller, params: PyTree) -> Rollout:
        return self._episodes(controller, params)[0]

    def perturbed_rollout(self, controller: Controller, params: PyTree, noise) -> Rollout:
        """``rollout`` from start poses whose joint positions carry ``noise["initial_joint_angles"]``."""
        return self._episodes(controller, params, noise["initial_joint_angles"])[0]

    def _noisy_start(self, joint_noise: np.ndarray) -> np.ndarray:
        """The start state's bits [B, 2n] with ``joint_noise`` [B, joints] on its joint positions."""
        state = np.tile(self.initial_state(), (joint_noise.shape[0], 1))
        state[:, 1 + np.asarray(self.robot.joint_qpos)] += np.asarray(joint_noise, np.float64)
        return state.view(np.uint32)

    def _episodes(
        self, controller: Controller, params: PyTree, joint_noise: jax.Array | None = None
    ) -> tuple[Rollout, jax.Array]:
        """The Rollout of a batch of episodes, and every episode's full qpos [B, T, nq]
        at each control step (the root's joints included), which pictures pose from."""
        batch = jax.tree.leaves(params)[0].shape[0]
        robot = self.robot
        initial = np.tile(self.initial_state(), (batch, 1))
        qpos_start, qvel_start = 1 + np.asarray(robot.joint_qpos), 1 + robot.model.nq + np.asarray(robot.joint_qvel)
        qpos = jnp.asarray(initial[:, qpos_start], jnp.float32)
        qvel = jnp.asarray(initial[:, qvel_start], jnp.float32)
        start = jnp.asarray(initial.view(np.uint32))
        if joint_noise is not None:
            start = jax.pure_callback(self._noisy_start, jax.ShapeDtypeStruct(start.shape, jnp.uint32), joint_noise)
            qpos = qpos + joint_noise
        shapes = (
            jax.ShapeDtypeStruct((batch, 2 * initial.shape[1]), jnp.uint32),  # the next state
            jax.ShapeDtypeStruct((batch, len(robot.joint_qpos)), jnp.float32),
            jax.ShapeDtypeStruct((batch, len(robot.joint_qvel)), jnp.float32),
            jax.ShapeDtypeStruct((batch, 3), jnp.float32),  # root position
            jax.ShapeDtypeStruct((batch, 4), jnp.float32),  # root quaternion
            jax.ShapeDtypeStruct((batch, self.substeps, len(robot.feet)), jnp.bool_),  # contact
            jax.ShapeDtypeStruct((batch,), jnp.float32),  # simulated time
            jax.ShapeDtypeStruct((batch, robot.model.nq), jnp.float32),  # the whole qpos
        )
        act = jax.vmap(controller.act, in_axes=(0, 0, None))
        control_dt = self.control_dt

        def control_step(carry, step):
            state, qpos, qvel = carry
            action = act(params, jnp.concatenate([qpos, qvel], axis=-1), step * control_dt)
            state, *record = jax.pure_callback(self._physics_step, shapes, state, action, vmap_method="broadcast_all")
            finite_action = jnp.all(jnp.isfinite(action), axis=1)
            return (state, record[0], record[1]), (*record, finite_action)

        _, records = jax.lax.scan(control_step, (start, qpos, qvel), jnp.arange(self.episode_steps))
        q, qd, position, quaternion, contacts, clock, full_qpos, finite_action = (
            jnp.moveaxis(r, 0, 1) for r in records
        )
        # MuJoCo resets an episode whose state diverges (and warns): its clock restarts.
        duration = self.episode_steps * self.control_dt
        not_reset = jnp.abs(clock[:, -1] - duration) < 0.5 * self.control_dt / self.substeps
        contacts = contacts.reshape(batch, self.episode_steps * self.substeps, len(robot.feet))
        record = self.episode_record(q, qd, position, quaternion, contacts, finite_action.all(axis=1) & not_reset)
        return record, full_qpos

    def _physics_step(self, state_bits: np.ndarray, action: np.ndarray):
        """One control period of every episode, on the host, in one ``mujoco.rollout``
        call. Leading axes beyond the batch (replications of a run) are one larger batch."""
        robot = self.robot
        model = robot.model
        pool = thread_pool(self.model, self.root, self.feet, self.thread_count)
        leading = state_bits.shape[:-1]
        bits = np.ascontiguousarray(state_bits)
        state = bits.view(np.float64).reshape(-1, bits.shape[-1] // 2).copy()
        batch = state.shape[0]
        action = np.nan_to_num(np.asarray(action, np.float64).reshape(batch, -1))
        control = np.clip(
            np.asarray(robot.control_centre) + action,
            model.actuator_ctrlrange[:, 0],
            model.actuator_ctrlrange[:, 1],
        )
        next_state = np.zeros((batch, self.substeps, state.shape[1]))
        sensors = np.zeros((batch, self.substeps, model.nsensordata))
        with pool.lock:
            pool.runner.rollout(
                [model] * batch,
                pool.datas[:-1],
                state,
                np.repeat(control[:, None], self.substeps, axis=1),
                nstep=self.substeps,
                skip_checks=True,
                # Every call starts the solver from zero, so that a result never depends
                # on which thread's MjData simulated which episode before.
                initial_warmstart=np.zeros((batch, model.nv)),
                state=next_state,
                sensordata=sensors,
                chunk_size=max(1, batch // (4 * self.thread_count)),
            )
            final = next_state[:, -1]
            # The host's MjData is shared too: the pose is taken while the pool is held.
            position, quaternion = self._root_pose(final[:, 1 : 1 + model.nq], pool.datas[-1])
        records = (
            final.view(np.uint32),
            final[:, 1 + np.asarray(robot.joint_qpos)].astype(np.float32),
            final[:, 1 + model.nq + np.asarray(robot.joint_qvel)].astype(np.float32),
            position.astype(np.float32),
            quaternion.astype(np.float32),
            sensors[:, :, contact_addresses(model, robot.feet)] > 0,
            final[:, 0].astype(np.float32),
            final[:, 1 : 1 + model.nq].astype(np.float32),
        )
        return tuple(record.reshape(*leading, *record.shape[1:]) for record in records)

    def _root_pose(self, qpos: np.ndarray, data) -> tuple[np.ndarray, np.ndarray]:
        """The root body's world position [B, 3] and quaternion [B, 4] in states ``qpos`` [B, nq]."""
        import mujoco

        robot = self.robot
        if robot.free_root_qpos is not None:
            pose = qpos[:, robot.free_root_qpos : robot.free_root_qpos + 7]
            return pose[:, :3], pose[:, 3:]
        position, quaternion = np.zeros((len(qpos), 3)), np.zeros((len(qpos), 4))
        for episode, state in enumerate(qpos):
            data.qpos[:] = state
            mujoco.mj_kinematics(robot.model, data)
            position[episode], quaternion[episode] = data.xpos[robot.root_body], data.xquat[robot.root_body]
        return position, quaternion

    def episode_shapes(self, controller: Controller, params: PyTree) -> EpisodeShapes:
        """Every shape of the robot at every control step of a batch of episodes, posed from
        this simulation's own record through MuJoCo's forward kinematics: every geom as
        it is, a mesh as its bounding box (aurora_plugins.hexapod.shapes)."""
        import mujoco

        robot = self.robot
        model = robot.model
        rollout, full_qpos = jax.jit(self._episodes, static_argnums=0)(controller, params)
        states = np.asarray(full_qpos, np.float64)
        data = mujoco.MjData(model)
        batch, frames = states.shape[:2]
        positions, rotations = (
            np.zeros((batch, frames, model.nbody - 1, 3)),
            np.zeros((batch, frames, model.nbody - 1, 4)),
        )
        for episode in range(batch):
            for frame in range(frames):
                data.qpos[:] = states[episode, frame]
                mujoco.mj_kinematics(model, data)
                positions[episode, frame] = data.xpos[1:]
                rotations[episode, frame] = data.xquat[1:]
        return posed_shapes(model, positions, rotations, self.control_dt, rollout)

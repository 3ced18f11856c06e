"""The pexod hexapod on the MuJoCo C library: the fast simulator on a CPU.

The same pexod.xml, servo model and Rollout record as the brax simulator. The episode
is a ``lax.scan`` over control steps, so it sits in the engine's jitted program like
any other simulator:

- the controller is the run's own, called through its protocol inside the scan;
- each control step's physics runs on the host in one ``jax.pure_callback``: four
  5 ms steps with ``mujoco.rollout`` on a pool of ``threads`` threads, one call per
  physics step because the servo recomputes its velocity command from the joint
  angles at every step, as in the brax simulator;
- MuJoCo's float64 state crosses into JAX and back as its raw bytes (a uint32 view),
  so nothing is rounded between control steps;
- foot contact uses the brax simulator's geometric rule on MuJoCo's own data: the
  position sensor of each foot's site.

The callback never calls JAX: a jitted function called from inside a callback waits
behind the computation that holds the callback, and the run deadlocks (docs/hang.md).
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

from aurora_core.plugin_api import Controller, EpisodeShapes, PyTree, Rollout, require_positive_integers
from aurora_plugins.hexapod.model import (
    JOINT_COUNT,
    LEGS,
    MODEL_PATH,
    HexapodEpisode,
    controller_inputs,
    feet_touching,
    is_valid,
    joint_targets,
    servo_velocity,
)
from aurora_plugins.hexapod.shapes import posed_shapes
from aurora_plugins.mjcf_robot.rollout_pool import RolloutPool

# mjSTATE_FULLPHYSICS is time, qpos (torso position 3, quaternion 4, joints 18), qvel
# (torso 6, joints 18): the state that mujoco.rollout takes and returns.
TIME = 0
JOINT_ANGLES, JOINT_VELOCITIES = slice(8, 26), slice(32, 50)
TORSO_POSITION, TORSO_QUATERNION, TORSO_VELOCITY = slice(1, 4), slice(4, 8), slice(26, 32)


@functools.cache
def load_model():
    """pexod.xml as a MuJoCo model, with the position sensors of the six feet in LEGS order."""
    import mujoco

    model = mujoco.MjModel.from_xml_path(str(MODEL_PATH))
    names = [model.sensor(i).name for i in range(model.nsensor)]
    expected = [f"{leg}_foot_position" for leg in LEGS]
    if names != expected:
        raise RuntimeError(f"{MODEL_PATH} has sensors {names}; the mujoco simulator needs {expected}")
    return model


@functools.cache
def thread_pool(threads: int) -> RolloutPool:
    """The persistent rollout pool of ``threads`` threads, one MjData per thread."""
    return RolloutPool(load_model(), threads, max(threads, 1))


@dataclass(frozen=True)
class MujocoHexapod(HexapodEpisode):
    """Rolls policies out on the pexod hexapod with MuJoCo's C library, ``threads`` at once.

    ``threads`` defaults to the machine's cores. Results do not depend on it.
    """

    threads: int | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.threads is not None:
            require_positive_integers(self, ("threads",))

    @property
    def thread_count(self) -> int:
        return self.threads if self.threads is not None else (os.cpu_count() or 1)

    @property
    def control_dt(self) -> float:
        return float(load_model().opt.timestep) * self.substeps

    def initial_state(self) -> np.ndarray:
        """The mjSTATE_FULLPHYSICS vector of the start pose."""
        import mujoco

        model = load_model()
        data = mujoco.MjData(model)
        data.qpos[2] = self.start_height
        if self.start_upside_down:
            data.qpos[3:7] = (0.0, 1.0, 0.0, 0.0)  # half a turn about x
        mujoco.mj_forward(model, data)
        spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        state = np.zeros(mujoco.mj_stateSize(model, spec))
        mujoco.mj_getState(model, data, state, spec)
        return state

    # Re-evaluation under perturbation (aurora_core.protocols.Perturbable): noise on
    # the 18 joint angles of the start pose, in rad.
    initial_state_noise = {"initial_joint_angles": (JOINT_COUNT,)}

    def perturbed_rollout(self, controller: Controller, params: PyTree, noise) -> Rollout:
        """``rollout`` from start poses whose joint angles carry ``noise["initial_joint_angles"]`` [B, 18]."""
        return self.rollout(controller, params, noise["initial_joint_angles"])

    def _noisy_start(self, joint_noise: np.ndarray) -> np.ndarray:
        """The start state's bits [B, 2n] with ``joint_noise`` [B, 18] on its joint angles."""
        state = np.tile(self.initial_state(), (joint_noise.shape[0], 1))
        state[:, JOINT_ANGLES] += np.asarray(joint_noise, np.float64)
        return state.view(np.uint32)

    def rollout(self, controller: Controller, params: PyTree, joint_noise: jax.Array | None = None) -> Rollout:
        batch = jax.tree.leaves(params)[0].shape[0]
        initial = np.tile(self.initial_state(), (batch, 1))
        angles = jnp.asarray(initial[:, JOINT_ANGLES], jnp.float32)
        velocities = jnp.asarray(initial[:, JOINT_VELOCITIES], jnp.float32)
        start = jnp.asarray(initial.view(np.uint32))
        if joint_noise is not None:
            start = jax.pure_callback(self._noisy_start, jax.ShapeDtypeStruct(start.shape, jnp.uint32), joint_noise)
            angles = angles + joint_noise
        shapes = (
            jax.ShapeDtypeStruct((batch, 2 * initial.shape[1]), jnp.uint32),  # the next state
            jax.ShapeDtypeStruct((batch, JOINT_COUNT), jnp.float32),  # q
            jax.ShapeDtypeStruct((batch, JOINT_COUNT), jnp.float32),  # qd
            jax.ShapeDtypeStruct((batch, 3), jnp.float32),  # torso position
            jax.ShapeDtypeStruct((batch, 4), jnp.float32),  # torso quaternion
            jax.ShapeDtypeStruct((batch, 6), jnp.float32),  # torso velocity
            jax.ShapeDtypeStruct((batch, self.substeps, len(LEGS)), jnp.bool_),  # contact
            jax.ShapeDtypeStruct((batch,), jnp.float32),  # simulated time
        )
        act = jax.vmap(controller.act, in_axes=(0, 0, None))
        control_dt = self.control_dt

        def control_step(carry, step):
            state, angles, velocities = carry
            action = act(params, controller_inputs(angles, velocities), step * control_dt)
            state, *record = jax.pure_callback(self._physics_step, shapes, state, action, vmap_method="broadcast_all")
            finite_action = jnp.all(jnp.isfinite(action), axis=1)
            return (state, record[0], record[1]), (*record, finite_action)

        carry = (start, angles, velocities)
        _, records = jax.lax.scan(control_step, carry, jnp.arange(self.episode_steps))
        q, qd, position, quaternion, root_velocity, contacts, clock, finite_action = (
            jnp.moveaxis(r, 0, 1) for r in records
        )
        # MuJoCo resets an episode whose state diverges (and warns): its clock restarts.
        duration = self.episode_steps * control_dt
        not_reset = jnp.abs(clock[:, -1] - duration) < 0.5 * control_dt / self.substeps
        valid = jax.vmap(is_valid)(q, position, quaternion, root_velocity)
        valid &= finite_action.all(axis=1) & not_reset
        contacts = contacts.reshape(batch, self.episode_steps * self.substeps, len(LEGS))
        return self.episode_record(q, qd, position, quaternion, contacts, valid)

    def episode_shapes(self, controller: Controller, params: PyTree) -> EpisodeShapes:
        """Every capsule, sphere and box of the robot at every control step of a batch of
        episodes (batched params), posed from this simulation's own record: each
        frame's torso pose and joint angles, through MuJoCo's forward kinematics."""
        import mujoco

        rollout = jax.jit(self.rollout, static_argnums=0)(controller, params)
        position = np.asarray(rollout.extras["torso_position"], np.float64)
        quaternion = np.asarray(rollout.extras["torso_quaternion"], np.float64)
        joints = np.asarray(rollout.extras["joint_angles"], np.float64)
        model = load_model()
        data = mujoco.MjData(model)
        batch, frames = position.shape[:2]
        links = model.nbody - 1  # every body but the world
        positions, rotations = np.zeros((batch, frames, links, 3)), np.zeros((batch, frames, links, 4))
        for episode in range(batch):
            for frame in range(frames):
                data.qpos[:] = np.concatenate(
                    [position[episode, frame], quaternion[episode, frame], joints[episode, frame]]
                )
                mujoco.mj_kinematics(model, data)
                positions[episode, frame] = data.xpos[1:]
                rotations[episode, frame] = data.xquat[1:]
        return posed_shapes(model, positions, rotations, self.control_dt, rollout)

    def _physics_step(self, state_bits: np.ndarray, action: np.ndarray):
        """One control step of every episode, on the host: ``substeps`` physics steps.
        Leading axes beyond the batch (a vmapped rollout: replications of a run) are
        simulated as one larger batch."""
        model = load_model()
        pool = thread_pool(self.thread_count)
        leading = state_bits.shape[:-1]
        bits = np.ascontiguousarray(state_bits)
        state = bits.view(np.float64).reshape(-1, bits.shape[-1] // 2).copy()
        batch = state.shape[0]
        targets = joint_targets(
            np.nan_to_num(np.asarray(action, np.float64).reshape(batch, -1)), self.joint_amplitudes, xp=np
        )
        contacts = np.zeros((batch, self.substeps, len(LEGS)), bool)
        with pool.lock:
            state = self._step_physics(model, pool, state, targets, contacts)
        parts = (JOINT_ANGLES, JOINT_VELOCITIES, TORSO_POSITION, TORSO_QUATERNION, TORSO_VELOCITY)
        records = (
            state.view(np.uint32),
            *(state[:, part].astype(np.float32) for part in parts),
            contacts,
            state[:, TIME].astype(np.float32),
        )
        return tuple(record.reshape(*leading, *record.shape[1:]) for record in records)

    def _step_physics(self, model, pool: RolloutPool, state, targets, contacts) -> np.ndarray:
        """``substeps`` physics steps of the batch; fills ``contacts`` and returns the state."""
        batch = state.shape[0]
        next_state = np.zeros((batch, 1, state.shape[1]))
        foot_positions = np.zeros((batch, 1, model.nsensordata))
        control = np.zeros((batch, 1, model.nu))
        # Every call starts the constraint solver from zero, so that a result never
        # depends on which thread's MjData simulated which episode before.
        warmstart = np.zeros((batch, model.nv))
        # A few chunks per thread balance the load (measured: docs/benchmarks.md).
        chunk_size = max(1, batch // (4 * self.thread_count))
        for substep in range(self.substeps):
            # The actuators follow the joints in order: hip, knee, ankle per leg.
            control[:, 0] = servo_velocity(targets, state[:, JOINT_ANGLES], xp=np)
            pool.runner.rollout(
                [model] * batch,
                pool.datas,
                state,
                control,
                nstep=1,
                skip_checks=True,
                initial_warmstart=warmstart,
                state=next_state,
                sensordata=foot_positions,
                chunk_size=chunk_size,
            )
            state = next_state[:, 0].copy()
            heights = foot_positions[:, 0].reshape(batch, len(LEGS), 3)[..., 2]
            contacts[:, substep] = feet_touching(heights)
        return state

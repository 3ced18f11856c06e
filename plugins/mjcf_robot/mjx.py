"""Any robot of an MJCF file on Brax's mjx pipeline: ``--sim brax -o sim.model=PATH``.

The same episode as on MuJoCo's C library (aurora_plugins.mjcf_robot.simulator: the
model's own actuators, the same controller inputs, observation and extras), stepped in
JAX by ``brax.mjx.pipeline`` on the System that ``brax.io.mjcf`` makes of the model, so
that a batch runs on an accelerator. What differs:

- mjx supports a part of MuJoCo (no cylinder or height-field collisions, for example).
  The model is put on mjx when the simulator is made, and what mjx refuses is named in
  one line that points to ``--sim mujoco``, before anything compiles;
- a foot touches the floor when one of its geoms has a contact, within the contact
  margin, with a geom of a body fixed to the world, read from the state after each
  physics step (MuJoCo's contact sensor reads the state before it);
- the two engines' solvers differ, so their episodes of one policy differ too.
"""

# mujoco's compiled bindings ship without complete type stubs.
# pyright: reportAttributeAccessIssue=false

from __future__ import annotations

import functools
from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np

from aurora_core.plugin_api import ConfigError, Controller, EpisodeShapes, PyTree, Rollout, setting
from aurora_plugins.brax_hexapod.simulator import brax_deprecations_ignored, quiet_brax
from aurora_plugins.hexapod.shapes import posed_shapes
from aurora_plugins.mjcf_robot.model import load_robot
from aurora_plugins.mjcf_robot.simulator import RobotEpisode


@functools.cache
def mjx_system(path: str, root: str | None, feet: tuple[str, ...] | None):
    """The Brax System of the robot's model (without aurora's contact sensors, which mjx
    lacks), or a ConfigError naming what mjx does not support."""
    robot = load_robot(path, root, feet)
    with quiet_brax():
        from brax.io import mjcf

        try:
            # load_model puts the model on mjx itself: what mjx cannot step raises there.
            with jax.ensure_compile_time_eval():
                return mjcf.load_model(robot.plain_model)
        except (NotImplementedError, RuntimeError, ValueError) as error:
            raise ConfigError(
                f"sim.model {str(robot.path)!r} runs on MuJoCo, not on brax's mjx: {error} Run it on MuJoCo's C "
                f"library: {setting('sim')} mujoco {setting('options')} sim.model={path}"
            ) from None


@dataclass(frozen=True)
class MjxRobot(RobotEpisode):
    """Rolls policies out on the robot of an MJCF file in Brax's mjx pipeline, batched in JAX."""

    def __post_init__(self) -> None:
        super().__post_init__()
        self.system  # noqa: B018  (mjx's support is checked now, before anything compiles)

    @property
    def system(self):
        return mjx_system(self.model, self.root, self.feet)

    def rollout(self, controller: Controller, params: PyTree) -> Rollout:
        return self._episodes(controller, params, None)[0]

    def perturbed_rollout(self, controller: Controller, params: PyTree, noise) -> Rollout:
        """``rollout`` from start poses whose joint positions carry ``noise["initial_joint_angles"]``."""
        return self._episodes(controller, params, noise["initial_joint_angles"])[0]

    def episode_shapes(self, controller: Controller, params: PyTree) -> EpisodeShapes:
        """Every shape of the robot at every control step of a batch of episodes, posed
        from the episodes' own link transforms: every geom as it is, a mesh as its
        bounding box (aurora_plugins.hexapod.shapes)."""
        rollout, (positions, rotations) = jax.jit(self._episodes, static_argnums=0)(controller, params, None)
        return posed_shapes(
            self.system, np.asarray(positions, float), np.asarray(rotations, float), self.control_dt, rollout
        )

    def _episodes(self, controller: Controller, params: PyTree, joint_noise: jax.Array | None):
        """The Rollout of a batch of episodes, and every link's world position [B, T, L, 3]
        and quaternion [B, T, L, 4] at each control step."""
        batch = jax.tree.leaves(params)[0].shape[0]
        noise = jnp.zeros((batch, self.joint_count)) if joint_noise is None else joint_noise
        (q, qd, position, quaternion, contacts, finite), links = jax.vmap(self._simulate, in_axes=(None, 0, 0))(
            controller, params, noise
        )
        contacts = contacts.reshape(batch, self.episode_steps * self.substeps, len(self.robot.feet))
        return self.episode_record(q, qd, position, quaternion, contacts, finite.all(axis=1)), links

    @brax_deprecations_ignored()
    def _simulate(self, controller: Controller, params: PyTree, joint_noise: jax.Array):
        """One episode's records at every control step, and its links' poses."""
        with quiet_brax():
            from brax.mjx import pipeline

        robot, system = self.robot, self.system
        joint_qpos, joint_qvel = jnp.asarray(robot.joint_qpos), jnp.asarray(robot.joint_qvel)
        low, high = jnp.asarray(system.actuator_ctrlrange[:, 0]), jnp.asarray(system.actuator_ctrlrange[:, 1])
        centre = jnp.asarray(robot.control_centre)
        geom_body = np.asarray(system.geom_bodyid)
        # A contact counts for a foot when one geom is the foot's and the other's body is
        # fixed to the world (the floor, or anything welded to it).
        feet = [robot.plain_model.body(foot).id for foot in robot.feet]
        foot_geoms = jnp.asarray(np.stack([geom_body == foot for foot in feet]))  # [feet, G]
        fixed_geoms = jnp.asarray(np.asarray(system.body_weldid)[geom_body] == 0)  # [G]
        control_dt = self.control_dt

        def feet_touching(state) -> jax.Array:
            contact = state.contact
            touching = contact.dist < contact.includemargin
            first, second = contact.geom1, contact.geom2
            touches = (foot_geoms[:, first] & fixed_geoms[second]) | (foot_geoms[:, second] & fixed_geoms[first])
            return jnp.any(touches & touching, axis=1)

        def root_pose(state) -> tuple[jax.Array, jax.Array]:
            if robot.free_root_qpos is not None:
                pose = state.q[robot.free_root_qpos : robot.free_root_qpos + 7]
                return pose[:3], pose[3:]
            return state.x.pos[robot.root_body - 1], state.x.rot[robot.root_body - 1]

        def physics_step(state, control):
            state = pipeline.step(system, state, control)
            return state, feet_touching(state)

        def control_step(state, step):
            inputs = jnp.concatenate([state.q[joint_qpos], state.qd[joint_qvel]])
            action = controller.act(params, inputs, step * control_dt)
            control = jnp.clip(centre + jnp.nan_to_num(action), low, high)
            state, contacts = jax.lax.scan(lambda s, _: physics_step(s, control), state, None, length=self.substeps)
            position, quaternion = root_pose(state)
            record = (state.q[joint_qpos], state.qd[joint_qvel], position, quaternion, contacts)
            return state, (record, jnp.all(jnp.isfinite(action)), (state.x.pos, state.x.rot))

        q0 = jnp.asarray(system.qpos0).at[joint_qpos].add(joint_noise)
        start = pipeline.init(system, q0, jnp.zeros(system.nv))
        _, (record, finite, links) = jax.lax.scan(control_step, start, jnp.arange(self.episode_steps))
        return (*record, finite), links

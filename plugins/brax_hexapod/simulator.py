"""The pexod hexapod in Brax: batched, deterministic 3 s episodes at 50 Hz."""

from __future__ import annotations

import contextlib
import functools
import importlib
import io
import logging
import warnings
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from aurora_core.plugin_api import ConfigError, Controller, EpisodeShapes, PyTree, Rollout
from aurora_plugins.hexapod.model import (
    FOOT_OFFSET,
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
from aurora_plugins.hexapod.rotations import quaternion_to_matrix
from aurora_plugins.hexapod.shapes import posed_shapes

PIPELINES = ("mjx", "generalized", "positional", "spring")
logger = logging.getLogger(__name__)


@contextlib.contextmanager
def quiet_brax():
    """Brax's import prints "Failed to import warp" twice (mujoco.mjx probing for an
    optional GPU backend we never use), and loading a model warns that Brax is not
    actively maintained; users take both for errors. Both go to the debug log."""
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), warnings.catch_warnings(record=True) as caught:
        warnings.filterwarnings("always", message=".*not actively being maintained", category=UserWarning)
        yield
    for line in printed.getvalue().splitlines() + [str(w.message) for w in caught]:
        logger.debug("brax: %s", line)


@contextlib.contextmanager
def brax_deprecations_ignored():
    """brax 0.14's mjx pipeline reads ``data.contact`` and ``data.ncon``, which mjx
    deprecates, so every trace of it warned from brax's code, not aurora's or the user's
    (and failed under ``-W error``). Decorates what traces the pipeline."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"Accessing `\w+` directly from `Data`", category=DeprecationWarning)
        yield


@functools.cache
def load_system(pipeline: str):
    """The Brax System of pexod.xml, tuned per pipeline (cached: parsing is slow)."""
    with quiet_brax():
        from brax.io import mjcf

        # Concrete arrays even when first called under jit, so the cache holds no tracers.
        with jax.ensure_compile_time_eval():
            system = mjcf.load(str(MODEL_PATH))
    return system


@functools.cache
def _recorded_links(simulator: BraxHexapod, controller: Controller):
    """Batched episodes' Rollout and link poses, [B, T, L, 3] and [B, T, L, 4], compiled once per pair."""
    return jax.jit(jax.vmap(lambda p: simulator._simulate(controller, p, record_links=True)))


@dataclass(frozen=True)
class BraxHexapod(HexapodEpisode):
    """Rolls MLP (or any Controller) policies out on the pexod hexapod.

    ``pipeline`` picks the Brax physics pipeline; see docs/benchmarks.md for how they
    compare here. Control runs at 1 / (timestep * substeps) Hz (50 Hz by default).
    """

    pipeline: str = "mjx"

    def __post_init__(self) -> None:
        if self.pipeline not in PIPELINES:
            raise ConfigError(f"unknown Brax pipeline {self.pipeline!r}; valid pipelines: {', '.join(PIPELINES)}")
        super().__post_init__()

    @property
    def control_dt(self) -> float:
        return float(load_system(self.pipeline).opt.timestep) * self.substeps

    # Re-evaluation under perturbation (aurora_core.protocols.Perturbable): noise on
    # the 18 joint angles of the start pose, in rad.
    initial_state_noise = {"initial_joint_angles": (JOINT_COUNT,)}

    def rollout(self, controller: Controller, params: PyTree) -> Rollout:
        simulate = functools.partial(self._simulate, controller, record_links=False)
        return jax.vmap(lambda p: simulate(p)[0])(params)

    def perturbed_rollout(self, controller: Controller, params: PyTree, noise) -> Rollout:
        """``rollout`` from start poses whose joint angles carry ``noise["initial_joint_angles"]`` [B, 18]."""
        simulate = functools.partial(self._simulate, controller, record_links=False)
        return jax.vmap(lambda p, n: simulate(p, joint_noise=n)[0])(params, noise["initial_joint_angles"])

    def render_html(self, controller: Controller, params: PyTree) -> str:
        """An interactive, self-contained page of one policy's episode in the Brax viewer
        (unbatched params); it plays offline (page.py)."""
        from types import SimpleNamespace

        from aurora_plugins.brax_hexapod.page import episode_page

        with quiet_brax():
            from brax.base import Transform
            from brax.io import json as brax_json

        simulate = jax.jit(functools.partial(self._simulate, controller, record_links=True))
        _, (positions, rotations) = simulate(params)
        # brax.io.json reads only each state's link transforms, x.
        frames: list[Any] = [
            SimpleNamespace(x=Transform(pos=positions[t], rot=rotations[t])) for t in range(positions.shape[0])
        ]
        return episode_page(brax_json.dumps(load_system(self.pipeline), frames), self.control_dt)

    def episode_shapes(self, controller: Controller, params: PyTree) -> EpisodeShapes:
        """Every capsule, sphere and box of the robot at every control step of a batch of
        episodes (batched params), for filmstrips and explorer pages."""
        rollout, (positions, rotations) = _recorded_links(self, controller)(params)
        return posed_shapes(
            load_system(self.pipeline),
            np.asarray(positions, float),
            np.asarray(rotations, float),
            self.control_dt,
            rollout,
        )

    def _pipeline_module(self):
        with quiet_brax():
            return importlib.import_module(f"brax.{self.pipeline}.pipeline")

    def initial_state(self, joint_noise: jax.Array | None = None):
        system = load_system(self.pipeline)
        q = system.init_q.at[2].set(self.start_height)
        if self.start_upside_down:
            q = q.at[3:7].set(jnp.array([0.0, 1.0, 0.0, 0.0]))  # half a turn about x
        if joint_noise is not None:
            q = q.at[7:].add(joint_noise)
        return self._pipeline_module().init(system, q, jnp.zeros(system.qd_size()))

    @brax_deprecations_ignored()
    def _simulate(
        self, controller: Controller, params: PyTree, record_links: bool, joint_noise: jax.Array | None = None
    ):
        """One episode: its Rollout record, and every link's pose per control step if asked."""
        system = load_system(self.pipeline)
        pipeline = self._pipeline_module()
        tibia_links = jnp.array([system.link_names.index(f"{leg}_tibia") for leg in LEGS])
        foot_offset = jnp.array(FOOT_OFFSET)

        def foot_contacts(state) -> jax.Array:
            rotation = quaternion_to_matrix(state.x.rot[tibia_links])
            feet = state.x.pos[tibia_links] + rotation @ foot_offset
            return feet_touching(feet[:, 2])

        def physics_step(state, targets):
            state = pipeline.step(system, state, servo_velocity(targets, state.q[7:]))
            return state, foot_contacts(state)

        control_dt = self.control_dt

        def control_step(state, step):
            inputs = controller_inputs(state.q[7:], state.qd[6:])
            targets = joint_targets(controller.act(params, inputs, step * control_dt), self.joint_amplitudes)
            state, contacts = jax.lax.scan(lambda s, _: physics_step(s, targets), state, None, length=self.substeps)
            record = (state.q[7:], state.qd[6:], state.q[:3], state.q[3:7], state.qd[:6], contacts)
            links = (state.x.pos, state.x.rot) if record_links else None
            return state, (record, links)

        _, ((q, qd, position, quaternion, root_velocity, contacts), links) = jax.lax.scan(
            control_step, self.initial_state(joint_noise), jnp.arange(self.episode_steps)
        )
        rollout = self.episode_record(
            q,
            qd,
            position,
            quaternion,
            contacts.reshape(-1, len(LEGS)),
            is_valid(q, position, quaternion, root_velocity),
        )
        return rollout, links

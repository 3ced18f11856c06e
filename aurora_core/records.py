"""The batched records that flow between components (pytrees, leading axis B)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import jax
import numpy as np
from flax import struct

if TYPE_CHECKING:
    from aurora_core.grids import Grid

# Add statuses, per candidate (AddInfo.status).
REJECTED, ADDED, REPLACED = 0, 1, 2


class Rollout(struct.PyTreeNode):
    """What a Simulator saw during a batch of episodes.

    ``observation`` and ``valid`` are what every simulator has. Everything else is in
    ``extras``, by the names and per-episode shapes the simulator declares in
    ``Simulator.extras`` (docs/plugins.md); a task names the extras it needs.
    """

    observation: jax.Array  # [B, samples, streams] the encoder's input
    valid: jax.Array  # [B] bool: finite and not exploded
    extras: dict[str, jax.Array] = struct.field(default_factory=dict)  # name -> [B, ...]


class Evaluation(struct.PyTreeNode):
    """What the container stores per individual so it can be re-described later.

    ``features`` caches the descriptor's raw output (AURORA's latent codes) while the
    encoder is fixed, so that the container-wide statistics that standardise them are
    cheap; the engine fills it, and refreshes it after every encoder update.
    """

    observation: jax.Array  # [B, samples, streams]
    task_fitness: dict[str, jax.Array]  # task name -> [B]
    task_descriptor: dict[str, jax.Array]  # task name -> [B, k_t]
    valid: jax.Array  # [B] bool
    features: jax.Array | None = None  # [B, d] Descriptor.describe before standardisation

    @property
    def cached_features(self) -> jax.Array:
        """``features``, which the engine fills before any container sees the evaluation."""
        if self.features is None:
            raise ValueError("this Evaluation has no features yet: Descriptor.describe has not run on it")
        return self.features


class Population(struct.PyTreeNode):
    """A container's members as the core reads them: every slot, and which are occupied.

    The selector, the engine and the run directory read only this, whatever the
    container keeps besides.
    """

    genotypes: jax.Array  # [C, G]
    descriptors: jax.Array  # [C, d] the BDs the container decided with
    fitness: jax.Array  # [C]
    evaluation: Evaluation  # leaves [C, ...]
    occupied: jax.Array  # [C] bool

    @property
    def size(self) -> jax.Array:
        return self.occupied.sum()


class AddInfo(struct.PyTreeNode):
    """What ``Container.add`` did with each candidate: REJECTED, ADDED or REPLACED."""

    status: jax.Array  # [B] int32

    @property
    def added(self) -> jax.Array:
        return (self.status == ADDED).sum()

    @property
    def replaced(self) -> jax.Array:
        return (self.status == REPLACED).sum()


@dataclass(frozen=True)
class DescriptorSpace:
    """What a container factory is told about the BDs it will hold (its
    ``descriptor_space`` argument, as a controller is told the simulator's sizes).

    ``grid`` is the grid the descriptor declares, if any: a hand-coded BD declares its
    task's bounds and cells; MeS and AURORA's latent codes declare none.
    ``standardised`` BDs are centred and scaled to unit deviation by the engine, so
    their bounds are in standard deviations, and they move when the container does.
    """

    dimension: int
    standardised: bool = False
    grid: Grid | None = None


# An EpisodeShapes field left out: no shape of that kind.
LEFT_OUT = np.zeros(0)


@dataclass(frozen=True)
class EpisodeShapes:
    """Where a body's solid shapes are at every frame of a batch of episodes (metres,
    world frame, z up, the ground the plane z = 0): what a simulator that is
    ``Drawable`` gives filmstrips and explorer pages to draw, with no renderer of its own.

    A capsule is its two end points and a radius, a sphere its centre and radius, a box
    its centre and its three half-edge vectors (each from the centre to a face), a
    cylinder the centres of its two end faces and a radius, an ellipsoid its centre and
    its three semi-axis vectors. A mesh is drawn as its bounding box: ``mesh_boxes``
    says which boxes stand for one, so that pictures can say so. A simulator with no
    cylinder, ellipsoid or mesh leaves those fields out."""

    frame_dt: float  # seconds between frames
    capsules: np.ndarray  # [B, T, C, 2, 3] end points
    capsule_radius: np.ndarray  # [C]
    spheres: np.ndarray  # [B, T, S, 3] centres
    sphere_radius: np.ndarray  # [S]
    boxes: np.ndarray  # [B, T, K, 4, 3] centre, then the three half-edge vectors
    path: np.ndarray  # [B, T, 2] where the body is over the ground (x, y), as its task sees it
    # The same episodes' Rollout, from the very simulation drawn, so that tasks can score
    # what a picture shows: a simulation run again can differ from the one evaluated
    # during the run (docs/explore.md). None when the simulator does not give it.
    rollout: Any = None
    # Left out (a size-0 array): none of that kind.
    # [B, T, Y, 2, 3] the centres of each cylinder's two end faces, and [Y] its radius
    cylinders: np.ndarray = field(default_factory=lambda: LEFT_OUT)
    cylinder_radius: np.ndarray = field(default_factory=lambda: LEFT_OUT)
    # [B, T, E, 4, 3] each ellipsoid's centre, then its three semi-axis vectors
    ellipsoids: np.ndarray = field(default_factory=lambda: LEFT_OUT)
    # [K] bool: the boxes that stand for a mesh
    mesh_boxes: np.ndarray = field(default_factory=lambda: LEFT_OUT)

    def __post_init__(self) -> None:
        batch, frames = self.path.shape[:2]
        # A field left out gets its empty shape (frozen: set through object.__setattr__).
        for name, empty in (
            ("cylinders", np.zeros((batch, frames, 0, 2, 3))),
            ("ellipsoids", np.zeros((batch, frames, 0, 4, 3))),
            ("mesh_boxes", np.zeros(self.boxes.shape[2], bool)),
        ):
            if getattr(self, name) is LEFT_OUT:
                object.__setattr__(self, name, empty)
        for name, array, tail in (
            ("capsules", self.capsules, (len(self.capsule_radius), 2, 3)),
            ("spheres", self.spheres, (len(self.sphere_radius), 3)),
            ("boxes", self.boxes, (self.boxes.shape[2], 4, 3)),
            ("cylinders", self.cylinders, (len(self.cylinder_radius), 2, 3)),
            ("ellipsoids", self.ellipsoids, (self.ellipsoids.shape[2], 4, 3)),
        ):
            if array.shape != (batch, frames, *tail):
                raise ValueError(f"EpisodeShapes.{name} has shape {array.shape}; expected {(batch, frames, *tail)}")
        if self.mesh_boxes.shape != (self.boxes.shape[2],):
            raise ValueError(
                f"EpisodeShapes.mesh_boxes has shape {self.mesh_boxes.shape}; "
                f"expected {(self.boxes.shape[2],)}, one flag per box"
            )

    @property
    def frames(self) -> int:
        return int(self.path.shape[1])

    def _framed(self, pick) -> EpisodeShapes:
        """These shapes with ``pick`` applied to every per-episode, per-frame array."""
        return replace(
            self,
            capsules=pick(self.capsules),
            spheres=pick(self.spheres),
            boxes=pick(self.boxes),
            path=pick(self.path),
            cylinders=pick(self.cylinders),
            ellipsoids=pick(self.ellipsoids),
        )

    def take(self, index) -> EpisodeShapes:
        """The episodes at ``index`` (an integer array or slice), and every frame of them."""
        rollout = None if self.rollout is None else jax.tree.map(lambda leaf: leaf[index], self.rollout)
        return replace(self._framed(lambda array: array[index]), rollout=rollout)

    def every(self, step: int) -> EpisodeShapes:
        """Every ``step``-th frame, from the first."""
        kept = np.arange(0, self.frames, step)
        return replace(self._framed(lambda array: array[:, kept]), frame_dt=self.frame_dt * step)

    def frame_values(self) -> np.ndarray:
        """[B, T, F] every frame's shapes flattened: capsules, spheres, boxes, cylinders,
        then ellipsoids."""
        batch, frames = self.path.shape[:2]
        return np.concatenate(
            [
                self.capsules.reshape(batch, frames, -1),
                self.spheres.reshape(batch, frames, -1),
                self.boxes.reshape(batch, frames, -1),
                self.cylinders.reshape(batch, frames, -1),
                self.ellipsoids.reshape(batch, frames, -1),
            ],
            axis=-1,
        )

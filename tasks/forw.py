"""Moving forward: many gaits, judged by how far forward they get."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import jax

from aurora_core.plugin_api import ConfigError, Rollout


@dataclass(frozen=True)
class ForwardTask:
    """b_T = duty factor of each foot (one axis per foot, [0, 1]); f = final x displacement (m).

    ``legs`` is the robot's foot count: 6 on the hexapod, and on a robot from its own
    file as many as the simulator's ``sim.feet`` (``fitted_to``).
    """

    name: str = "forw"
    needs = ("foot_contact", "torso_position")
    bins_per_leg: int = 5  # the duty-factor grid of Cully et al. (2014)
    legs: int = 6
    default_target_size: int = 5000
    # Final x is unbounded; the QD-score counts it from 1.5 m behind the start, past
    # the 1.02 m that no quick-preset policy exceeds in any direction (nav's extent).
    fitness_low: float = -1.5

    @property
    def descriptor_labels(self) -> tuple[str, ...]:
        return tuple(f"duty factor, leg {leg + 1}" for leg in range(self.legs))

    @property
    def descriptor_low(self) -> tuple[float, ...]:
        return (0.0,) * self.legs

    @property
    def descriptor_high(self) -> tuple[float, ...]:
        return (1.0,) * self.legs

    @property
    def grid_shape(self) -> tuple[int, ...]:
        return (self.bins_per_leg,) * self.legs

    def fitted_to(self, extras: Mapping[str, tuple[int, ...]]) -> ForwardTask:
        """This task with one duty factor per foot the simulator records."""
        feet = extras["foot_contact"][-1]
        if feet == 0:
            raise ConfigError(
                "task forw reads the duty factor of the robot's feet, and no body of this robot touches the "
                "floor at rest: name its feet with -o sim.feet=BODY,BODY"
            )
        return replace(self, legs=feet)

    def evaluate(self, rollout: Rollout) -> tuple[jax.Array, jax.Array]:
        duty_factor = rollout.extras["foot_contact"].mean(axis=1)
        position = rollout.extras["torso_position"]
        forward = position[:, -1, 0] - position[:, 0, 0]
        return forward, duty_factor

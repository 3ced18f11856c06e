"""Hand-written open-loop controllers that test the physics of the hexapod."""

from dataclasses import dataclass

import jax.numpy as jnp

# +1 where a positive hip angle swings the foot forward (+x): the right legs.
SWING_DIRECTION = jnp.array([1.0, 1.0, 1.0, -1.0, -1.0, -1.0])
TRIPOD_PHASE = jnp.array([0.0, jnp.pi, 0.0, jnp.pi, 0.0, jnp.pi])


@dataclass(frozen=True)
class StandStill:
    """All-zero targets: the neutral pose."""

    genotype_size: int = 0  # no parameters: the gait is written out
    input_size: int = 24
    output_size: int = 12

    def decode(self, genotypes):
        return genotypes

    def act(self, params, inputs, time):
        return jnp.zeros(12)


@dataclass(frozen=True)
class TripodGait:
    """Alternating tripods: each leg sweeps back on the ground and lifts to swing forward."""

    genotype_size: int = 0
    input_size: int = 24
    output_size: int = 12
    frequency: float = 2.0
    hip_amplitude: float = 0.35
    knee_lift: float = 0.5

    def decode(self, genotypes):
        return genotypes

    def act(self, params, inputs, time):
        phase = 2 * jnp.pi * self.frequency * time + TRIPOD_PHASE
        hip = self.hip_amplitude * SWING_DIRECTION * jnp.sin(phase)
        # Negative knee angles lift the foot; lift while the hip swings forward.
        knee = -self.knee_lift * jnp.maximum(0.0, jnp.cos(phase))
        return jnp.stack([hip, knee], axis=1).reshape(-1)

"""Point-mass VH-IP plant: integrates the MPC's own model exactly with the MPC's first inputs.

This is the paper's loop on its own model: the vertical dynamics (3)/(25)
under a constant f_z, the horizontal dynamics (12)/(26)-(27) under a constant
ZMP and a held lambda, ballistic in flight (7). Optionally the state is
perturbed before each tick (noise) or kicked by a velocity impulse (a push).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ismpc.fmus.mpc.controller import ComState, MpcOutput

FALL_DISTANCE_M = 1.0   # CoM this far (horizontally) from its support footstep: the point mass fell


@dataclass
class VhipPlant:
    """CoM state of the point mass, world frame."""

    position_m: np.ndarray
    velocity_mps: np.ndarray
    mass_kg: float

    def state(self) -> ComState:
        return ComState(self.position_m.copy(), self.velocity_mps.copy())

    def apply(self, out: MpcOutput) -> None:
        """Advance one MPC interval with the tick's first inputs (the MPC's own prediction is exact)."""
        self.position_m = out.com_position_m.copy()
        self.velocity_mps = out.com_velocity_mps.copy()

    def push(self, force_N: np.ndarray, duration_s: float) -> None:
        """A force on the CoM for a short time, as the equivalent velocity impulse."""
        self.velocity_mps = self.velocity_mps + np.asarray(force_N, dtype=float) * duration_s / self.mass_kg

    def fell(self, out: MpcOutput, distance_m: float = FALL_DISTANCE_M) -> bool:
        """True when the CoM is more than distance_m from the tick's support footstep."""
        return bool(np.linalg.norm(self.position_m[:2] - out.footsteps_m[0, :2]) > distance_m)

    def perturb(self, rng: np.random.Generator, position_std_m: float, velocity_std_mps: float) -> None:
        self.position_m = self.position_m + rng.normal(0.0, position_std_m, 3)
        self.velocity_mps = self.velocity_mps + rng.normal(0.0, velocity_std_mps, 3)

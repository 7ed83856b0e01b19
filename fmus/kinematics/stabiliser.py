"""Running stance stabiliser: measured centre of pressure feedback on the IK's CoM reference.

The MPC plans the CoM open loop (its own VH-IP state); on a running stance the real centre of
pressure drifts from the MPC's ZMP (toe early, heel late: the legs' pitch momentum), and the
robot rocks about its sole. A ZMP tracking term in the style of Choi et al. (kinematic CoM
control) shifts the CoM target given to the whole-body IK by an offset that integrates the
CoP error, both relative to the CoM (so the robot's drift from the MPC's world does not enter):

    d offset / dt = zmp_gain_per_s * ((p_meas - c_meas) - (p_mpc - c_mpc)) - offset / leak_s

horizontally, limited to max_offset_m. A CoP behind the MPC's ZMP moves the CoM target back,
whose deceleration pushes the real ZMP forward. The controller feeds it on every support from a
plan's first running step on (the stop after the run too); in flights the offset only decays with
leak_s, while the robot stands after the run (a stance footstep) it holds, and a walking plan, or
the standing and walking before a run, never sees it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import ConfigError


@dataclass(frozen=True)
class SupportFeedback:
    """What the plant measured at the tick (world frame) and the MPC's ZMP at the same instant."""

    com_position_m: np.ndarray
    cop_m: np.ndarray            # measured centre of pressure; NaN in flight
    zmp_ref_m: np.ndarray        # the MPC's ZMP; NaN in flight
    com_ref_position_m: np.ndarray   # the MPC's CoM at the same instant
    # measured yaw of the (left, right) sole, NaN for a sole off the ground (heading correction)
    sole_yaw_rad: tuple[float, float] = (float("nan"), float("nan"))
    # measured (left, right) sole centre (x, y in m), NaN for a sole off the ground (heading correction)
    sole_position_m: tuple[tuple[float, float], tuple[float, float]] = ((float("nan"),) * 2, (float("nan"),) * 2)
    # measured pitch of the base about the world y axis, nose-down positive, rad (flight attitude feedback)
    base_pitch_rad: float = float("nan")


@dataclass(frozen=True)
class RunStabiliser:
    zmp_gain_per_s: float        # offset rate per m of CoP error, 1/s
    leak_s: float                # the offset's decay time constant, s
    max_offset_m: float          # horizontal offset bound, m

    def __post_init__(self) -> None:
        if not (self.zmp_gain_per_s >= 0.0 and self.leak_s > 0.0 and self.max_offset_m >= 0.0):
            raise ConfigError(f"the running stabiliser needs zmp_gain_per_s >= 0, leak_s > 0 and "
                              f"max_offset_m >= 0, got {self}")

    def rate(self, offset_m: np.ndarray, feedback: SupportFeedback | None) -> np.ndarray:
        """d offset / dt (m/s, horizontal) for the current offset and the feedback (None, or a
        NaN CoP as in a flight: the offset decays)."""
        rate = -np.asarray(offset_m, dtype=float) / self.leak_s
        if feedback is None or not (np.all(np.isfinite(feedback.cop_m[:2]))
                                    and np.all(np.isfinite(feedback.zmp_ref_m[:2]))):
            return rate
        error = ((feedback.cop_m[:2] - feedback.com_position_m[:2])
                 - (feedback.zmp_ref_m[:2] - feedback.com_ref_position_m[:2]))
        return rate + self.zmp_gain_per_s * error

    def step(self, offset_m: np.ndarray, feedback: SupportFeedback | None, delta_s: float) -> np.ndarray:
        """The offset after delta_s (m, horizontal), bounded by max_offset_m."""
        offset = np.asarray(offset_m, dtype=float) + delta_s * self.rate(offset_m, feedback)
        norm = float(np.hypot(*offset))
        return offset if norm <= self.max_offset_m else offset * (self.max_offset_m / norm)

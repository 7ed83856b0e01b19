"""Parameters of the velocity-driven footstep planner (paper section 6), per robot, overridable."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

from ismpc.fmus.common.errors import ConfigError


@dataclass(frozen=True)
class PlannerParams:
    """Footstep planner parameters. Units in the names; times in s, lengths in m.

    Cruise gait (section 6): a step of length L_bar_m lasting T_bar_s, so v_bar = L_bar / T_bar.
    A commanded speed v gives T = T_bar (alpha + v_bar) / (alpha + v) and L = v T; the step is a
    running step when L > L_max_m. double_support_fraction of T is the double support (walk) or
    the flight (run); the paper recommends 0.2 .. 0.4.
    """

    alpha: float                    # alpha > 0: Delta L = alpha Delta T (m/s)
    T_bar_s: float                  # cruise step duration
    L_bar_m: float                  # cruise step length
    L_max_m: float                  # walk/run threshold on the step length
    foot_distance_m: float          # lateral distance between the two feet (centre to centre)
    foot_length_m: float            # footprint along the foot's x axis
    foot_width_m: float             # footprint along the foot's y axis
    com_height_m: float             # default reference CoM height h over the ZMP
    head_clearance_m: float         # top of the head above the CoM, plus a safety margin
    min_com_height_m: float         # lowest reference CoM height the robot can crouch to
    double_support_fraction: float = 0.25   # part of each step in double support / flight
    initial_double_support_s: float = 1.0   # first weight shift from standing to the first support foot
    preview_horizon_s: float = 2.0          # the plan covers at least [t, t + this]
    overhang_margin_steps: int = 2          # steps over which the CoM goes down before an overhang and up after
    first_support_side: str = "right"       # support foot of the first step from standing
    time_quantum_s: float = 0.0             # > 0: phase durations rounded to multiples (e.g. the MPC delta)
    max_step_height_m: float = math.inf     # largest rise or drop between footsteps (the MPC's Delta z_f^max)
    friction_coefficient: float = math.inf  # friction the planner assumes: ramps with tan(slope) > this stop it
    max_command_accel_mps2: float = 0.0     # fastest change of the commanded (vx, vy) the plan follows; 0: none

    def __post_init__(self) -> None:
        for name in ("alpha", "T_bar_s", "L_max_m", "foot_distance_m", "foot_length_m",
                     "foot_width_m", "com_height_m", "min_com_height_m",
                     "initial_double_support_s", "preview_horizon_s"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ConfigError(f"planner.{name} must be a positive number, got {value!r}")
        if not self.L_bar_m >= 0:
            raise ConfigError(f"planner.L_bar_m must be >= 0, got {self.L_bar_m!r}")
        if not 0.0 < self.double_support_fraction < 1.0:
            raise ConfigError(
                f"planner.double_support_fraction must be in (0, 1) (the paper uses 0.2 .. 0.4), "
                f"got {self.double_support_fraction!r}")
        if not self.head_clearance_m >= 0:
            raise ConfigError(f"planner.head_clearance_m must be >= 0, got {self.head_clearance_m!r}")
        if self.min_com_height_m > self.com_height_m:
            raise ConfigError(
                f"planner.min_com_height_m ({self.min_com_height_m}) must not exceed "
                f"planner.com_height_m ({self.com_height_m})")
        if not (isinstance(self.overhang_margin_steps, int) and self.overhang_margin_steps >= 0):
            raise ConfigError(
                f"planner.overhang_margin_steps must be an integer >= 0, got {self.overhang_margin_steps!r}")
        if self.first_support_side not in ("left", "right"):
            raise ConfigError(
                f"planner.first_support_side must be 'left' or 'right', got {self.first_support_side!r}")
        if not (isinstance(self.max_command_accel_mps2, (int, float))
                and math.isfinite(self.max_command_accel_mps2) and self.max_command_accel_mps2 >= 0):
            raise ConfigError("planner.max_command_accel_mps2 must be a number >= 0 (m/s^2; 0: no "
                              f"limit), got {self.max_command_accel_mps2!r}")
        for name in ("max_step_height_m", "friction_coefficient"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value > 0):
                raise ConfigError(f"planner.{name} must be a positive number, got {value!r}")
        if not self.time_quantum_s >= 0:
            raise ConfigError(f"planner.time_quantum_s must be >= 0, got {self.time_quantum_s!r}")

    @property
    def v_bar_mps(self) -> float:
        """Cruise speed v_bar = L_bar / T_bar (section 6)."""
        return self.L_bar_m / self.T_bar_s

    @property
    def foot_size_m(self) -> tuple[float, float]:
        """Footprint (length along the foot's x, width along its y)."""
        return (self.foot_length_m, self.foot_width_m)

    def with_overrides(self, overrides: dict[str, Any]) -> "PlannerParams":
        """A copy with some fields replaced; unknown names raise ConfigError listing the valid ones."""
        names = {f.name for f in fields(self)}
        unknown = sorted(set(overrides) - names)
        if unknown:
            raise ConfigError(f"unknown planner parameter(s) {unknown}; valid: {sorted(names)}")
        return replace(self, **overrides)


def hrp4_planner_params(**overrides: Any) -> PlannerParams:
    """HRP-4 defaults (paper section 7.3: alpha 0.4, T_bar 0.9 s, L_bar 0.3 m, L_max 0.35 m).

    The head top is about 0.70 m above the CoM in the walking posture (1.51 m tall, CoM about
    0.81 m above the soles with straight legs); head_clearance_m adds a 0.05 m margin.
    max_command_accel_mps2 is about the CoM acceleration that the ZMP's moving region allows,
    g (d_z / 2) / h = 9.81 * 0.04 / 0.70 = 0.56 m/s^2: a command's step (a stop from running) is
    planned as a ramp the MPC can follow.
    """
    values: dict[str, Any] = dict(
        alpha=0.4, T_bar_s=0.9, L_bar_m=0.3, L_max_m=0.35, double_support_fraction=0.25,
        foot_distance_m=0.25, foot_length_m=0.22, foot_width_m=0.12, com_height_m=0.70,
        head_clearance_m=0.75, min_com_height_m=0.50, initial_double_support_s=1.0,
        preview_horizon_s=2.0, time_quantum_s=0.01, max_step_height_m=0.25, friction_coefficient=1.0,
        max_command_accel_mps2=0.5,
    )
    values.update(overrides)
    return PlannerParams(**values)


def op3_planner_params(**overrides: Any) -> PlannerParams:
    """OP3 defaults (paper section 8: alpha 0.4, T_bar 0.6 s, L_bar 0.07 m, L_max 0.15 m, h 0.22 m).

    The head top is about 0.242 m above the CoM in the model; head_clearance_m adds a 0.013 m margin
    (the knee limit lets the OP3 crouch to about 0.19 m). max_command_accel_mps2: g (d_z / 2) / h =
    9.81 * 0.025 / 0.22 = 1.1 m/s^2, rounded down.
    """
    values: dict[str, Any] = dict(
        alpha=0.4, T_bar_s=0.6, L_bar_m=0.07, L_max_m=0.15, double_support_fraction=0.25,
        foot_distance_m=0.09, foot_length_m=0.127, foot_width_m=0.078, com_height_m=0.22,
        head_clearance_m=0.255, min_com_height_m=0.19, initial_double_support_s=0.6,
        preview_horizon_s=2.0, time_quantum_s=0.025, max_step_height_m=0.08, friction_coefficient=1.0,
        max_command_accel_mps2=1.0,
    )
    values.update(overrides)
    return PlannerParams(**values)

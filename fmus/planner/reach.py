"""Terrain the robot cannot take, found before it steps there.

A footstep from `prev` to (x, y) is refused when
- riser: its surface lies more than max_step_height_m above or below prev, or the ground within
  half a foot length ahead of or behind it does (the MPC's step-height bound Delta z_f^max: a
  step beyond it is outside the kinematic constraint, and a shin against a wall trips);
- overhang: an overhang over the step (or within a foot length of it, where the trunk and arms
  reach) leaves the CoM less room than min_com_height_m (the lowest height the robot crouches to)
  once the head's clearance is taken off;
- ramp: its surface is steeper than friction holds, tan(slope) > friction_coefficient (a foot at
  rest on it slides whatever the normal force);
- gap: no ground under its centre, and no footstep fits between it and the support foot.

The velocity planner moves such a footstep back toward the previous one until it is admissible
(the robot then steps in place there) and reports the first refusal of each plan as a TerrainStop; `ismpc validate` runs the
same checks over a scenario before anything is simulated.

The C++ core runs the checks (fmus/native/src/planner/reach.cpp, through ismpc._native).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ismpc.fmus.common.plan import Footstep
from ismpc.fmus.planner._convert import core, footstep_in, params_in
from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.params import PlannerParams

STOP_KINDS = ("none", "riser", "overhang", "ramp", "gap")   # index: the planner FMU's terrain_stop code


@dataclass(frozen=True)
class TerrainStop:
    """Where and why the planner refused a footstep.

    value and limit: the riser height against max_step_height_m (m); the CoM height left under
    the overhang against min_com_height_m (m); the ramp slope against atan(friction) (deg); NaN
    for a gap.
    """

    kind: str
    x_m: float
    y_m: float
    value: float = math.nan
    limit: float = math.nan

    @property
    def code(self) -> int:
        return STOP_KINDS.index(self.kind)

    @classmethod
    def from_code(cls, code: int, x_m: float, y_m: float, value: float, limit: float) -> "TerrainStop | None":
        """The stop a planner FMU reports by its outputs; None for code 0."""
        if not 0 < int(code) < len(STOP_KINDS):
            return None
        return cls(STOP_KINDS[int(code)], float(x_m), float(y_m), float(value), float(limit))

    def message(self) -> str:
        at = f"at x = {self.x_m:.2f} m, y = {self.y_m:.2f} m"
        if self.kind == "riser":
            return (f"a riser of {self.value:.3f} m {at} exceeds the step-height bound "
                    f"{self.limit:.3f} m (mpc.kin_max_step_height_m): the planner stops before it")
        if self.kind == "overhang":
            return (f"an overhang {at} leaves the CoM {self.value:.3f} m, below the lowest crouch "
                    f"{self.limit:.3f} m (planner min_com_height_m): the planner stops before it")
        if self.kind == "ramp":
            return (f"a ramp of {self.value:.1f} deg {at} is steeper than friction holds "
                    f"({self.limit:.1f} deg = atan(mpc.friction_coefficient)): the planner stops "
                    f"before it")
        return f"no ground {at} and no footstep fits before it: the planner stops at the edge"


def footstep_stop(prev: Footstep, x_m: float, y_m: float, yaw_rad: float,
                  elevation: ElevationMap, params: PlannerParams) -> TerrainStop | None:
    """Why the footstep after prev may not go to (x_m, y_m, yaw_rad); None when it may (or when
    its foot does not fit one surface: the caller's fitting handles that)."""
    stop = core.footstep_stop(footstep_in(prev), x_m, y_m, yaw_rad, elevation.core, params_in(params))
    return None if stop is None else TerrainStop(*stop)


def last_admissible_m(prev: Footstep, target: tuple[float, float], back: tuple[float, float],
                      yaw_rad: float, elevation: ElevationMap, params: PlannerParams,
                      resolution_m: float = 0.005) -> tuple[float, float]:
    """Where the footstep goes instead of target: the first point from target toward back (the
    foot beside prev) where it fits one surface and is not refused, sampled every resolution_m;
    back when no point is."""
    point = core.last_admissible_m(footstep_in(prev), tuple(target), tuple(back), yaw_rad,
                                   elevation.core, params_in(params), resolution_m)
    return (point[0], point[1])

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
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ismpc.fmus.common.plan import Footstep
from ismpc.fmus.planner.elevation import ElevationMap, footprint_corners_m
from ismpc.fmus.planner.params import PlannerParams

STOP_KINDS = ("none", "riser", "overhang", "ramp", "gap")   # index: the planner FMU's terrain_stop code
_TOL_M = 1e-9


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
    surface = elevation.footprint_surface(x_m, y_m, yaw_rad, params.foot_size_m)
    if surface is None:
        return None
    z_m = surface.height_at_m(x_m)
    rise_m = max((abs(top - z_m) for top in _tops_around_m(x_m, y_m, yaw_rad, elevation, params)),
                 default=0.0)
    rise_m = max(rise_m, abs(z_m - prev.z_m))
    if rise_m > params.max_step_height_m + _TOL_M:
        return TerrainStop("riser", x_m, y_m, rise_m, params.max_step_height_m)
    max_slope_rad = math.atan(params.friction_coefficient)
    if abs(surface.slope_rad) > max_slope_rad + 1e-12:
        return TerrainStop("ramp", x_m, y_m, math.degrees(abs(surface.slope_rad)),
                           math.degrees(max_slope_rad))
    # the body reaches about a foot length ahead of and behind the feet (trunk, arms, knees): an
    # overhang there must leave the lowest crouch room above the ground under it
    reach_x_m, reach_y_m = params.foot_length_m, params.foot_width_m
    box = (min(prev.x_m, x_m) - reach_x_m, max(prev.x_m, x_m) + reach_x_m,
           min(prev.y_m, y_m) - reach_y_m, max(prev.y_m, y_m) + reach_y_m)
    for o in elevation.overhangs:
        if o.x_m[0] > box[1] or o.x_m[1] < box[0] or o.y_m[0] > box[3] or o.y_m[1] < box[2]:
            continue
        # the ground under the part of the overhang the body reaches (the footsteps' where none)
        gx_m = min(max(0.5 * (o.x_m[0] + o.x_m[1]), box[0], o.x_m[0]), box[1], o.x_m[1])
        gy_m = min(max(0.5 * (o.y_m[0] + o.y_m[1]), box[2], o.y_m[0]), box[3], o.y_m[1])
        under = elevation.surface_at(gx_m, gy_m)
        ground_m = under.height_at_m(gx_m) if under is not None else max(z_m, prev.z_m)
        room_m = o.z_m[0] - ground_m - params.head_clearance_m   # as com_height.py caps it
        if room_m < params.min_com_height_m - _TOL_M:
            return TerrainStop("overhang", x_m, y_m, room_m, params.min_com_height_m)
    return None


def _tops_around_m(x_m: float, y_m: float, yaw_rad: float, elevation: ElevationMap,
                   params: PlannerParams) -> list[float]:
    """Ground heights around a foot, up to half a foot length ahead of and behind it: with the
    knees bent the shin reaches past the toe, so a foot flush with a wall puts the shin on it."""
    reach = (2.0 * params.foot_length_m, params.foot_width_m)
    corners = footprint_corners_m(x_m, y_m, yaw_rad, reach)
    points = list(corners) + [0.5 * (corners[0] + corners[1]), 0.5 * (corners[2] + corners[3])]
    tops = []
    for px, py in points:
        surface = elevation.surface_at(float(px), float(py))
        if surface is not None:
            tops.append(surface.height_at_m(float(px)))
    return tops


def last_admissible_m(prev: Footstep, target: tuple[float, float], back: tuple[float, float],
                      yaw_rad: float, elevation: ElevationMap, params: PlannerParams,
                      resolution_m: float = 0.005) -> tuple[float, float]:
    """Where the footstep goes instead of target: the first point from target toward back (the
    foot beside prev) where it fits one surface and is not refused, sampled every resolution_m;
    back when no point is."""
    dx, dy = back[0] - target[0], back[1] - target[1]
    n = max(1, int(math.ceil(math.hypot(dx, dy) / resolution_m)))
    for i in range(1, n):
        x_m, y_m = target[0] + dx * i / n, target[1] + dy * i / n
        if (elevation.fits(x_m, y_m, yaw_rad, params.foot_size_m)
                and footstep_stop(prev, x_m, y_m, yaw_rad, elevation, params) is None):
                    return (float(x_m), float(y_m))
    return back

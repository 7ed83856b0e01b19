"""Standing start and stance footsteps (side "both": the midpoint of two feet side by side).

A stance footstep at (x, y) with yaw stands for the two feet at (x, y) +/- foot_distance / 2
along the heading's left axis. Plans from standing begin with one (single_support_s = 0, a
double support of params.initial_double_support_s toward the first support foot, mode walk).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ismpc.fmus.common.plan import Footstep, Side

from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.params import PlannerParams


@dataclass(frozen=True)
class StartFeet:
    """Where the robot stands at the start: the midpoint of its feet (m) and its heading (rad)."""

    x_m: float = 0.0
    y_m: float = 0.0
    yaw_rad: float = 0.0


def side_sign(side: Side) -> float:
    """+1 for the left foot, -1 for the right one, 0 for a stance."""
    return {"left": 1.0, "right": -1.0}.get(side, 0.0)


def other_side(side: Side) -> Side:
    return "left" if side == "right" else "right"


def foot_of_centre_m(x_m: float, y_m: float, yaw_rad: float, side: Side,
                     foot_distance_m: float) -> tuple[float, float]:
    """Position of the foot `side` whose pair is centred at (x, y) with heading yaw_rad."""
    offset = 0.5 * side_sign(side) * foot_distance_m
    return (x_m - offset * math.sin(yaw_rad), y_m + offset * math.cos(yaw_rad))


def centre_of_foot_m(x_m: float, y_m: float, yaw_rad: float, side: Side,
                     foot_distance_m: float) -> tuple[float, float]:
    """Centre line point of a foot at (x, y): inverse of foot_of_centre_m."""
    offset = 0.5 * side_sign(side) * foot_distance_m
    return (x_m + offset * math.sin(yaw_rad), y_m - offset * math.cos(yaw_rad))


def stance_footstep(t_s: float, start: StartFeet, elevation: ElevationMap, params: PlannerParams,
                    com_height_m: float) -> Footstep:
    """The first footstep of a plan from standing, at the feet midpoint, starting at t_s.

    Its height is the mean of the ground heights under the two feet.
    """
    z_m = 0.5 * sum(elevation.height_at_m(*foot_of_centre_m(start.x_m, start.y_m, start.yaw_rad, s,
                                                           params.foot_distance_m))
                    for s in ("left", "right"))
    return Footstep(
        x_m=start.x_m, y_m=start.y_m, z_m=z_m, yaw_rad=start.yaw_rad, start_s=t_s,
        single_support_s=0.0, transition_s=params.initial_double_support_s, mode="walk",
        com_height_m=com_height_m, side="both",
        region=elevation.footstep_region(start.x_m, start.y_m, start.yaw_rad, params.foot_size_m),
        slope_rad=elevation.slope_at_rad(start.x_m, start.y_m),
    )


def foot_footstep(stance: Footstep, side: Side, elevation: ElevationMap, params: PlannerParams,
                  start_s: float, single_support_s: float, transition_s: float, mode: str,
                  com_height_m: float) -> Footstep:
    """Footstep of the foot `side` of a stance, where it stands, with the given step timing."""
    x_m, y_m = foot_of_centre_m(stance.x_m, stance.y_m, stance.yaw_rad, side, params.foot_distance_m)
    return Footstep(
        x_m=x_m, y_m=y_m, z_m=elevation.height_at_m(x_m, y_m), yaw_rad=stance.yaw_rad,
        start_s=start_s, single_support_s=single_support_s, transition_s=transition_s,
        mode=mode, com_height_m=com_height_m, side=side,  # type: ignore[arg-type]
        region=elevation.footstep_region(x_m, y_m, stance.yaw_rad, params.foot_size_m),
        slope_rad=elevation.slope_at_rad(x_m, y_m),
    )

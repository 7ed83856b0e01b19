"""Standing start and stance footsteps (side "both": the midpoint of two feet side by side).

A stance footstep at (x, y) with yaw stands for the two feet at (x, y) +/- foot_distance / 2
along the heading's left axis. Plans from standing begin with one (single_support_s = 0, a
double support of params.initial_double_support_s toward the first support foot, mode walk).

The C++ core computes them (fmus/native/src/planner/stance.cpp, through ismpc._native).
"""
from __future__ import annotations

from dataclasses import dataclass

from ismpc.fmus.common.plan import Footstep, Side
from ismpc.fmus.planner._convert import core, footstep_in, footstep_out, params_in, start_in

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
    return core.side_sign(side)


def other_side(side: Side) -> Side:
    return core.other_side(side)  # type: ignore[return-value]


def foot_of_centre_m(x_m: float, y_m: float, yaw_rad: float, side: Side,
                     foot_distance_m: float) -> tuple[float, float]:
    """Position of the foot `side` whose pair is centred at (x, y) with heading yaw_rad."""
    return tuple(core.foot_of_centre_m(x_m, y_m, yaw_rad, side, foot_distance_m))  # type: ignore[return-value]


def centre_of_foot_m(x_m: float, y_m: float, yaw_rad: float, side: Side,
                     foot_distance_m: float) -> tuple[float, float]:
    """Centre line point of a foot at (x, y): inverse of foot_of_centre_m."""
    return tuple(core.centre_of_foot_m(x_m, y_m, yaw_rad, side, foot_distance_m))  # type: ignore[return-value]


def stance_footstep(t_s: float, start: StartFeet, elevation: ElevationMap, params: PlannerParams,
                    com_height_m: float) -> Footstep:
    """The first footstep of a plan from standing, at the feet midpoint, starting at t_s.

    Its height is the mean of the ground heights under the two feet.
    """
    return footstep_out(core.stance_footstep(t_s, start_in(start), elevation.core, params_in(params),
                                             com_height_m))


def foot_footstep(stance: Footstep, side: Side, elevation: ElevationMap, params: PlannerParams,
                  start_s: float, single_support_s: float, transition_s: float, mode: str,
                  com_height_m: float) -> Footstep:
    """Footstep of the foot `side` of a stance, where it stands, with the given step timing."""
    return footstep_out(core.foot_footstep(footstep_in(stance), side, elevation.core, params_in(params),
                                           start_s, single_support_s, transition_s, mode, com_height_m))

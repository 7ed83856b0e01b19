"""Reference CoM height per step, lowered under overhangs (paper sections 6 and 7.3).

During step j the CoM travels from about footstep j to about footstep j + 1. If an overhang
covers that stretch, the head (head_clearance_m above the CoM, margin included) must pass
below it: h^j <= bottom - z_ground - head_clearance, with z_ground the higher of the two
footsteps. Around it the height blends back to the nominal one over overhang_margin_steps
steps before and after, so the robot crouches ahead of the overhang and stands up once past.
The C++ core computes them (fmus/native/src/planner/com_height.cpp, through ismpc._native).
"""
from __future__ import annotations

from typing import Sequence

from ismpc.fmus.common.plan import Footstep
from ismpc.fmus.planner._convert import core, footsteps_in, params_in

from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.params import PlannerParams


def overhang_caps_m(footsteps: Sequence[Footstep], elevation: ElevationMap,
                    params: PlannerParams) -> list[float]:
    """Highest admissible h (m) for each step from the overhangs over its path (inf: none)."""
    return core.overhang_caps_m(footsteps_in(footsteps), elevation.core, params_in(params))


def com_heights_m(footsteps: Sequence[Footstep], nominal_m: Sequence[float],
                  elevation: ElevationMap, params: PlannerParams) -> list[float]:
    """Reference CoM height per step: the nominal one, lowered under overhangs.

    nominal_m[j] is the commanded (or default) h of step j. A step under an overhang gets its
    cap; the n = overhang_margin_steps steps before and after it blend linearly from the cap
    back to the nominal height (k steps away: cap + k / (n + 1) (nominal - cap)), so the robot
    crouches gradually ahead of the overhang and stands up gradually after it. An overhang
    never lowers h below params.min_com_height_m (if it asks for less, the robot cannot pass).
    """
    return core.com_heights_m(footsteps_in(footsteps), [float(h) for h in nominal_m],
                              elevation.core, params_in(params))

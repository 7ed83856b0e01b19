"""Reference CoM height per step, lowered under overhangs (paper sections 6 and 7.3).

During step j the CoM travels from about footstep j to about footstep j + 1. If an overhang
covers that stretch, the head (head_clearance_m above the CoM, margin included) must pass
below it: h^j <= bottom - z_ground - head_clearance, with z_ground the higher of the two
footsteps. Around it the height blends back to the nominal one over overhang_margin_steps
steps before and after, so the robot crouches ahead of the overhang and stands up once past.
"""
from __future__ import annotations

from typing import Sequence

from ismpc.fmus.common.plan import Footstep

from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.params import PlannerParams


def overhang_caps_m(footsteps: Sequence[Footstep], elevation: ElevationMap,
                    params: PlannerParams) -> list[float]:
    """Highest admissible h (m) for each step from the overhangs over its path (inf: none)."""
    caps = []
    half_foot_m = 0.5 * params.foot_length_m
    for j, f in enumerate(footsteps):
        nxt = footsteps[j + 1] if j + 1 < len(footsteps) else f
        bottom_m = elevation.overhang_bottom_m(
            min(f.x_m, nxt.x_m) - half_foot_m, max(f.x_m, nxt.x_m) + half_foot_m,
            min(f.y_m, nxt.y_m), max(f.y_m, nxt.y_m))
        if bottom_m is None:
            caps.append(float("inf"))
        else:
            caps.append(bottom_m - max(f.z_m, nxt.z_m) - params.head_clearance_m)
    return caps


def com_heights_m(footsteps: Sequence[Footstep], nominal_m: Sequence[float],
                  elevation: ElevationMap, params: PlannerParams) -> list[float]:
    """Reference CoM height per step: the nominal one, lowered under overhangs.

    nominal_m[j] is the commanded (or default) h of step j. A step under an overhang gets its
    cap; the n = overhang_margin_steps steps before and after it blend linearly from the cap
    back to the nominal height (k steps away: cap + k / (n + 1) (nominal - cap)), so the robot
    crouches gradually ahead of the overhang and stands up gradually after it. An overhang
    never lowers h below params.min_com_height_m (if it asks for less, the robot cannot pass).
    """
    caps = overhang_caps_m(footsteps, elevation, params)
    n = params.overhang_margin_steps
    heights = []
    for j, h_m in enumerate(nominal_m):
        bound_m = h_m
        for k in range(max(0, j - n), min(len(caps), j + n + 1)):
            cap_m = max(params.min_com_height_m, caps[k])
            if cap_m < h_m:
                bound_m = min(bound_m, cap_m + abs(j - k) / (n + 1) * (h_m - cap_m))
        heights.append(bound_m)
    return heights

"""Footstep plans of the paper's experiments, built directly (no planner) for the MPC tests."""
from __future__ import annotations

import math

from ismpc.fmus.common.plan import Footstep, Plan


def build_plan(steps, foot_y_m=0.09, stance_ds_s=1.0, z_of=lambda x: 0.0, slope_of=lambda x: 0.0,
               region_of=None, h0_m=0.70, final_s=4.0, yaw_rate_radps=0.0):
    """steps: list of (dx_m, single_support_s, transition_s, mode, h_m), left foot first.

    Standing start with the feet at +/- foot_y_m: a stance footstep at the midpoint, the right
    foot as the first support, the listed steps, then a final long stand. Each step advances a
    centre line by dx_m along the heading, which turns by yaw_rate_radps * step duration.
    """
    def foot(cx, cy, yaw, side):
        s = 1.0 if side == "left" else -1.0
        return cx - s * foot_y_m * math.sin(yaw), cy + s * foot_y_m * math.cos(yaw)

    fs = []
    t = 0.0
    fs.append(Footstep(0.0, 0.0, z_of(0.0), 0.0, t, 0.0, stance_ds_s, "walk", h0_m, "both"))
    t += stance_ds_s
    cx = cy = yaw = 0.0
    side = "right"
    seq = [(0.0,) + tuple(steps[0][1:])] + list(steps[1:]) + [(steps[-1][0], final_s, 0.0, "walk", steps[-1][4])]
    for n, (dx, ss, tr, mode, h) in enumerate(seq):
        if n > 0:
            side = "left" if side == "right" else "right"
            yaw += yaw_rate_radps * (seq[n - 1][1] + seq[n - 1][2])
            cx += dx * math.cos(yaw)
            cy += dx * math.sin(yaw)
        x, y = foot(cx, cy, yaw, side)
        fs.append(Footstep(x, y, z_of(x), yaw, t, ss, tr, mode, h if n > 0 else h0_m, side,
                           region_of(x, y) if region_of else None, slope_of(x)))
        t += ss + tr
    return Plan(tuple(fs))


def walk_variable_height():
    """Paper 7.1: 0.15 m steps, 0.5 s single + 0.2 s double support, h 0.70 (4) -> 0.77 (4) -> -0.02 x 5 to 0.58? (0.77 - 5*0.02 = 0.67; the text's 0.58 needs more steps: we follow the
    text's sequence 0.70 x4, 0.77 x4, then -0.02 per step down to 0.58)."""
    hs = [0.70] * 4 + [0.77] * 4
    h = 0.77
    while h > 0.58 + 1e-9:
        h = round(h - 0.02, 4)
        hs.append(max(h, 0.58))
    hs += [0.58] * 4
    return build_plan([(0.15, 0.5, 0.2, "walk", h) for h in hs], foot_y_m=0.09, h0_m=0.70)


def run_flat(n_steps=30, step_m=0.3):
    """Paper 7.2: one walking step, then 0.3 m running steps, 0.3 s single support, 0.15 s flight."""
    steps = [(0.15, 0.5, 0.2, "walk", 0.70)] + [(step_m, 0.3, 0.15, "run", 0.70)] * n_steps
    steps[-1] = (step_m, 0.3, 0.15, "walk", 0.70)
    return build_plan(steps, foot_y_m=0.09, h0_m=0.70)

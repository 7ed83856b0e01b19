"""Compile every kernel of the MPC tick ahead of use (see jit.py).

A few ticks of a short plan that walks, runs, turns and crosses a tilted patch
with a region, a swing foot and a landed footstep reach every compiled
function with the argument types of a real run. The FMU build calls this, so
that an FMU carries its compiled kernels.
"""
from __future__ import annotations

import math

import numpy as np

from ismpc.fmus.common.plan import Footstep, Plan, Region
from ismpc.fmus.mpc.controller import ComState, IsMpc
from ismpc.fmus.mpc.params import MpcParams


def _plan(yaw_per_step_rad: float, slope_rad: float) -> Plan:
    steps = [Footstep(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.6, "walk", 0.70, "both")]
    t, x, yaw, side = 0.6, 0.0, 0.0, "right"
    for n in range(10):
        mode = "run" if 2 <= n < 8 else "walk"
        ss, tr = (0.3, 0.15) if mode == "run" else (0.5, 0.2)
        s = 1.0 if side == "left" else -1.0
        fx, fy = x - s * 0.09 * math.sin(yaw), s * 0.09 * math.cos(yaw)
        region = Region(fx - 0.2, fx + 0.2, fy - 0.2, fy + 0.2) if n == 1 else None
        steps.append(Footstep(fx, fy, 0.0, yaw, t, ss, tr, mode, 0.70, side, region,
                              slope_rad if n == 1 else 0.0))
        t += ss + tr
        x += 0.2
        yaw += yaw_per_step_rad
        side = "left" if side == "right" else "right"
    return Plan(tuple(steps))


def compile_kernels() -> list:
    """Run the MPC for a few ticks on each kind of plan (compiling, or loading, its kernels).
    Returns the ticks' outputs."""
    outs = []
    params = MpcParams(mass_kg=40.0, delta_s=0.01, control_horizon_s=0.7, preview_horizon_s=1.8,
                       f_min_N=100.0, zmp_box_x_m=0.08, zmp_box_y_m=0.08, kin_box_x_m=1.0,
                       kin_box_y_m=0.12, lateral_displacement_m=0.18)
    for yaw, slope in ((0.0, 0.0), (0.2, 0.0), (0.0, 0.1)):
        plan = _plan(yaw, slope)
        mpc = IsMpc(params)
        com = ComState(np.array([0.0, 0.0, 0.70]), np.zeros(3))
        for k in range(3):   # the types, not the values, select what is compiled
            out = mpc.step(k * params.delta_s, com, plan, np.array([0.0, -0.09]))
            com = ComState(out.com_position_m, out.com_velocity_mps)
            outs.append(out)
    return outs


if __name__ == "__main__":
    compile_kernels()

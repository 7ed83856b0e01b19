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


def stairs_walk(step_h_m=0.1, n_up=3, n_flat=2, step_dx_m=0.25):
    """Walking up n_up stairs of step_h_m, n_flat steps on top, then down again (0.25 m treads)."""
    edges_up = [0.125 + step_dx_m * i for i in range(n_up)]
    top_end = edges_up[-1] + step_dx_m * (n_flat + 1)

    def z_of(x):
        up = sum(step_h_m for e in edges_up if x > e)
        down = sum(step_h_m for i in range(n_up) if x > top_end + step_dx_m * i)
        return up - down

    n_steps = 2 * n_up + n_flat + 6
    steps = [(step_dx_m, 0.6, 0.3, "walk", 0.70)] * n_steps
    return build_plan(steps, foot_y_m=0.09, z_of=z_of, h0_m=0.70), z_of


def run_ramps(slope_deg=8.0, step_m=0.3):
    """Running over a ramp rising by slope_deg then one falling by slope_deg (paper 9.1)."""
    t = math.tan(math.radians(slope_deg))
    up0, up1, down1 = 1.5, 2.7, 3.9   # rise on [1.5, 2.7], flat top, fall on [2.7, 3.9]

    def z_of(x):
        if x < up0:
            return 0.0
        if x < up1:
            return (x - up0) * t
        if x < down1:
            return (up1 - up0) * t - (x - up1) * t
        return 0.0

    def slope_of(x):
        if up0 <= x < up1:
            return math.radians(slope_deg)
        if up1 <= x < down1:
            return -math.radians(slope_deg)
        return 0.0

    steps = [(0.15, 0.5, 0.2, "walk", 0.70)] + [(step_m, 0.3, 0.15, "run", 0.70)] * 24
    steps[-1] = (step_m, 0.3, 0.15, "walk", 0.70)
    return build_plan(steps, foot_y_m=0.09, z_of=z_of, slope_of=slope_of, h0_m=0.70), z_of


def turning_walk(yaw_rate_radps=0.3, n_steps=20):
    steps = [(0.15, 0.5, 0.2, "walk", 0.70)] * n_steps
    return build_plan(steps, foot_y_m=0.09, h0_m=0.70, yaw_rate_radps=yaw_rate_radps)


def closed_loop(plan, params, duration_s, pushes=(), noise=None, seed=0):
    """The paper's loop: the MPC drives the VH-IP plant; returns per-tick outputs and plant states.

    pushes: (t_s, force_N (3,), duration_s) applied as velocity impulses; noise: (pos_std_m,
    vel_std_mps) added to the plant state before each tick. The loop stops early when the point
    mass falls (VhipPlant.fell, the rule of the model plant of `ismpc run --plant model`).
    """
    import numpy as np

    from ismpc.fmus.mpc import IsMpc, VhipPlant

    mpc = IsMpc(params)
    z0 = plan.footsteps[0].z_m + plan.footsteps[0].com_height_m
    plant = VhipPlant(np.array([plan.footsteps[0].x_m, plan.footsteps[0].y_m, z0]), np.zeros(3),
                      params.mass_kg)
    rng = np.random.default_rng(seed)
    outs, states = [], []
    for k in range(int(round(duration_s / params.delta_s))):
        t = k * params.delta_s
        for t_p, f, d in pushes:
            if abs(t - t_p) < params.delta_s / 2:
                plant.push(np.asarray(f, float), d)
        if noise is not None:
            plant.perturb(rng, *noise)
        states.append(plant.state())
        out = mpc.step(t, states[-1], plan)
        outs.append(out)
        plant.apply(out)
        if plant.fell(out):
            break
    return outs, states, mpc


def moving_region_violation_m(out, plan, params):
    """How far the applied ZMP is outside the moving constraint region (13); 0 inside. NaN in flight."""
    import numpy as np

    from ismpc.fmus.mpc.timeline import FLIGHT, sample_plan

    tl = sample_plan(plan, out.t_s, params.delta_s, 0)
    if tl.phase[0] == FLIGHT:
        return float("nan")
    j = tl.first_index + int(tl.step[0])
    rows = {int(i): r for i, r in zip(out.footstep_indices, out.footsteps_m)}
    s = float(tl.slide[0])
    mc = (1 - s) * rows[j][:2] + s * rows[j + 1][:2]
    yaw = float(tl.yaw_rad[0])
    rot = np.array([[np.cos(yaw), np.sin(yaw)], [-np.sin(yaw), np.cos(yaw)]])
    local = rot @ (out.zmp_m[:2] - mc)
    half = np.array([params.zmp_box_x_m, params.zmp_box_y_m]) / 2
    return float(np.max(np.maximum(np.abs(local) - half, 0.0)))

"""The footsteps of QP-xy: which ones the QP moves, and their constraints (14), (15), (16).

Footstep j of the window is fixed once it has touched the ground (j < next), when it is a
double-support stance ("both") or the last one; the next F others are decision variables.
Ground patch (14) and swing foot (16) bound the variables in the world frame; the kinematic
constraint (15) bounds each one in the frame of the footstep before it. The loops over the
window are compiled (see jit.py).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ismpc.fmus.mpc.jit import kernel
from ismpc.fmus.mpc.params import MpcParams
from ismpc.fmus.mpc.qp import INF
from ismpc.fmus.mpc.timeline import SIDE_BOTH, SIDE_LEFT, Timeline

_EPS_S = 1e-9


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class FootstepVars:
    """Which plan footsteps the QP may move, and their fixed or candidate positions."""

    indices: np.ndarray       # window footstep indices covered by the timeline (J)
    var_slot: np.ndarray      # for each index in J: slot 0..F-1, or -1 when fixed
    xy_m: np.ndarray          # (len(J), 2) plan positions (candidates for variable ones); a fixed
                              # footstep that has landed: where it landed
    next_index: int           # first footstep that has not touched the ground


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class FootstepRows:
    """Bounds (lb, ub) of the 2F footstep coordinates [x_f, y_f] and the 2F kinematic rows as
    (row, column, value) entries over the 2 (C + F) variables of QP-xy, with bounds (lk, uk)."""

    lb: np.ndarray
    ub: np.ndarray
    rows: np.ndarray
    cols: np.ndarray
    vals: np.ndarray
    lk: np.ndarray
    uk: np.ndarray


@kernel
def _touchdown_s(w_start, w_ss, w_run, j):
    """Time at which footstep j touches the ground (j >= 1)."""
    return w_start[j] if w_run[j - 1] else w_start[j - 1] + w_ss[j - 1]


@kernel
def _liftoff_s(w_start, w_ss, w_run, w_side, j):
    """Time at which the foot that lands as footstep j leaves the ground."""
    if j >= 2 and w_side[j - 2] != SIDE_BOTH and w_run[j - 2]:
        return w_start[j - 2] + w_ss[j - 2]
    return w_start[j - 1]


@kernel
def _footstep_terms(j_lo, j_hi, t_k_s, F, C, w_start, w_ss, w_run, w_side, w_x, w_y, w_z, w_yaw,
                    w_region, landed, landed_xy, swing_xy, has_swing, delta_s, swing_speed_mps,
                    adaptation, kin_sigma, kin_max_step_height_m, kin_box_x_m, kin_box_y_m,
                    lateral_m):
    J = j_hi - j_lo + 1
    n_steps = w_start.shape[0]
    nxt = j_lo + 1
    if nxt < n_steps and _touchdown_s(w_start, w_ss, w_run, nxt) <= t_k_s + _EPS_S:
        nxt += 1
    slot = -np.ones(J, np.int64)
    xy = np.empty((J, 2))
    count = 0
    for n in range(J):
        j = j_lo + n
        fixed = j < nxt or w_side[j] == SIDE_BOTH or j == n_steps - 1
        if not fixed and count < F:
            slot[n] = count
            count += 1
        if slot[n] < 0 and landed[n]:
            xy[n, 0], xy[n, 1] = landed_xy[n, 0], landed_xy[n, 1]
        else:
            xy[n, 0], xy[n, 1] = w_x[j], w_y[j]
    n1 = C + F
    bounds = np.empty((4, 2 * F))   # lb, ub, lk, uk (packed: each array returned costs ~1 us)
    lb, ub, lk, uk = bounds[0], bounds[1], bounds[2], bounds[3]
    lb[:] = lk[:] = -INF
    ub[:] = uk[:] = INF
    entries = np.empty((2, 8 * F), np.int64)
    rows, cols = entries[0], entries[1]
    vals = np.empty(8 * F)
    e = 0
    for n in range(J):
        s = slot[n]
        if s < 0:
            continue
        j = j_lo + n
        lo_x, hi_x, lo_y, hi_y = w_region[j, 0], w_region[j, 1], w_region[j, 2], w_region[j, 3]
        if j == nxt and has_swing and t_k_s >= _liftoff_s(w_start, w_ss, w_run, w_side, j) - _EPS_S:
            reach = max(_touchdown_s(w_start, w_ss, w_run, j) - t_k_s, delta_s) * swing_speed_mps
            lo_x, lo_y = max(lo_x, swing_xy[0] - reach), max(lo_y, swing_xy[1] - reach)
            hi_x, hi_y = min(hi_x, swing_xy[0] + reach), min(hi_y, swing_xy[1] + reach)
        if not adaptation:
            lo_x = hi_x = w_x[j]
            lo_y = hi_y = w_y[j]
        # an empty intersection keeps the patch side; an unbounded side is INF
        lb[s], lb[F + s] = max(lo_x, -INF), max(lo_y, -INF)
        ub[s], ub[F + s] = min(max(hi_x, lo_x), INF), min(max(hi_y, lo_y), INF)
        if w_side[j - 1] == SIDE_BOTH or w_side[j] == SIDE_BOTH:
            continue
        scale = 1.0 - kin_sigma * min(abs(w_z[j] - w_z[j - 1]) / kin_max_step_height_m, 1.0)
        lat = lateral_m * (1.0 if w_side[j] == SIDE_LEFT else -1.0)
        c, sn = np.cos(w_yaw[j - 1]), np.sin(w_yaw[j - 1])
        s_prev = slot[n - 1]
        for axis in range(2):
            r = s if axis == 0 else F + s
            ax, ay = (c, sn) if axis == 0 else (-sn, c)
            center = 0.0 if axis == 0 else lat
            hw = scale * (kin_box_x_m if axis == 0 else kin_box_y_m) / 2
            rows[e], cols[e], vals[e] = r, C + s, ax
            rows[e + 1], cols[e + 1], vals[e + 1] = r, n1 + C + s, ay
            e += 2
            const = 0.0
            if s_prev >= 0:
                rows[e], cols[e], vals[e] = r, C + s_prev, -ax
                rows[e + 1], cols[e + 1], vals[e + 1] = r, n1 + C + s_prev, -ay
                e += 2
            else:
                const = ax * xy[n - 1, 0] + ay * xy[n - 1, 1]
            lk[r] = center - hw + const
            uk[r] = center + hw + const
    return nxt, slot, xy, bounds, entries[:, :e].copy(), vals[:e].copy()


def footstep_terms(params: MpcParams, tl: Timeline, t_k_s: float,
                   swing_foot_xy: np.ndarray | None = None,
                   landed_xy: dict[float, tuple[float, float]] | None = None
                   ) -> tuple[FootstepVars, FootstepRows]:
    """The footstep variables of the tick and their rows. landed_xy: adapted positions of
    footsteps already on the ground, keyed by their start_s; they replace the plan's
    candidates (the feet are where they landed, not where planned). swing_foot_xy: where the
    swinging foot is, for (16)."""
    w = tl.window
    j_lo, j_hi = int(tl.step[0]), int(tl.step[-1]) + 1
    J = j_hi - j_lo + 1
    landed = np.zeros(J, bool)
    at = np.zeros((J, 2))
    if landed_xy:
        for n, start in enumerate(w.start[j_lo:j_hi + 1].tolist()):
            hit = landed_xy.get(start)
            if hit is not None:
                landed[n] = True
                at[n] = hit
    swing = np.zeros(2) if swing_foot_xy is None else np.asarray(swing_foot_xy, dtype=float)[:2]
    nxt, slot, xy, bounds, entries, kv = _footstep_terms(
        j_lo, j_hi, float(t_k_s), params.max_footsteps, params.C, w.start, w.ss, w.run, w.side,
        w.x, w.y, w.z, w.yaw_plan, w.region, landed, at, swing, swing_foot_xy is not None,
        params.delta_s, params.swing_speed_max_mps, params.footstep_adaptation, params.kin_sigma,
        params.kin_max_step_height_m, params.kin_box_x_m, params.kin_box_y_m,
        params.lateral_displacement_m)
    fv = FootstepVars(indices=np.arange(j_lo, j_hi + 1), var_slot=slot, xy_m=xy, next_index=int(nxt))
    return fv, FootstepRows(bounds[0], bounds[1], entries[0], entries[1], kv, bounds[2], bounds[3])

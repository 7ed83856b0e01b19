"""QP-xy: ZMP samples and footstep adaptation (paper section 5.3, turning and section 9).

Decision vector (one QP): [x_z (C), x_f (F), y_z (C), y_f (F)], the ZMP over
the control horizon and the next F footsteps that have not touched the ground.
Flight samples and unused footstep slots are pinned by a unit cost and carry
no active row, so the workspace has a fixed size. When every orientation in
the problem is zero the x and y parts share no row, and the problem splits
into the paper's QP-x and QP-y, built directly.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .dynamics import interval_matrices, stability_row, tail_weights
from .params import MpcParams
from .qp import INF, Problem
from .timeline import FLIGHT, Timeline, touchdown_s

_EPS_S = 1e-9


@dataclass(frozen=True)
class FootstepVars:
    """Which plan footsteps the QP may move, and their fixed or candidate positions."""

    indices: np.ndarray       # plan footstep indices covered by the timeline (J)
    var_slot: np.ndarray      # for each index in J: slot 0..F-1, or -1 when fixed
    xy_m: np.ndarray          # (len(J), 2) plan positions (candidates for variable ones)
    next_index: int           # first footstep that has not touched the ground


def footstep_vars(tl: Timeline, t_k_s: float, max_footsteps: int,
                  landed_xy: dict[float, tuple[float, float]] | None = None) -> FootstepVars:
    """landed_xy: adapted positions of footsteps already on the ground, keyed by their start_s;
    they replace the plan's candidates (the feet are where they landed, not where planned)."""
    steps = tl.footsteps
    j_lo, j_hi = int(tl.step[0]), int(tl.step[-1]) + 1
    idx = np.arange(j_lo, j_hi + 1)
    slot = -np.ones(len(idx), dtype=int)
    nxt = j_lo + 1
    if nxt < len(steps) and touchdown_s(steps, nxt) <= t_k_s + _EPS_S:
        nxt += 1
    count = 0
    for n, j in enumerate(idx):
        fixed = j < nxt or steps[j].side == "both" or j == len(steps) - 1
        if not fixed and count < max_footsteps:
            slot[n] = count
            count += 1
    xy = np.array([[steps[j].x_m, steps[j].y_m] for j in idx])
    if landed_xy:
        for n, j in enumerate(idx):
            if slot[n] < 0 and steps[j].start_s in landed_xy:
                xy[n] = landed_xy[steps[j].start_s]
    return FootstepVars(indices=idx, var_slot=slot, xy_m=xy, next_index=nxt)


@dataclass(frozen=True)
class HorizontalProblem:
    problem: Problem | None                    # the coupled QP-xy (some orientation non-zero)
    axes: tuple[Problem, Problem] | None       # QP-x and QP-y when no row couples the axes
    fvars: FootstepVars
    coupled: bool             # False: x and y share no row (yaw zero everywhere)
    omega_lip: float
    first_interval: tuple     # (Phi, B, D) of the interval [t_k, t_k + delta], for the prediction


def _rotated(tl: Timeline, support: np.ndarray, footstep_indices: np.ndarray) -> bool:
    """True when some region of the problem is rotated off the world axes (x and y couple)."""
    if not any(f.yaw_rad for f in tl.footsteps):
        return False     # every orientation of the window (and so every sample's) is exactly zero
    yaws = np.concatenate([tl.yaw_rad[:len(support)][support],
                           [tl.footsteps[j].yaw_rad for j in footstep_indices]])
    return bool(np.any(np.abs(np.sin(yaws)) > 1e-12))


@dataclass(frozen=True)
class _Layout:
    """Index arrays and constant rows of one problem size (built once per size)."""

    rows: np.ndarray        # 0..P
    diag: np.ndarray        # flat indices into (n1, n1) of the ZMP diagonal
    upper: np.ndarray       # ... of its super- and sub-diagonal
    lower: np.ndarray
    f_diag: np.ndarray      # ... of the footstep diagonal
    axis_rows: np.ndarray   # (C + 2F, n1): the ZMP identity and the footstep identity of one axis


_layouts: dict[tuple[int, int, int], _Layout] = {}


def _layout(C: int, F: int, P: int) -> _Layout:
    key = (C, F, P)
    lay = _layouts.get(key)
    if lay is None:
        n1 = C + F
        ar = np.arange(C)
        axis_rows = np.zeros((C + 2 * F, n1))
        axis_rows[ar, ar] = 1.0
        axis_rows[C + np.arange(F), C + np.arange(F)] = 1.0
        lay = _layouts[key] = _Layout(rows=np.arange(P + 1), diag=ar * (n1 + 1),
                                      upper=ar[:-1] * n1 + ar[1:], lower=ar[1:] * n1 + ar[:-1],
                                      f_diag=(C + np.arange(F)) * (n1 + 1), axis_rows=axis_rows)
    return lay


def _footstep_rows(params: MpcParams, fv: FootstepVars, steps, t_k_s: float,
                   swing_foot_xy: np.ndarray | None) -> tuple:
    """Ground patch (14) and swing foot (16) as world-frame bounds on the footsteps, and the
    kinematic constraints (15) in the frame of the previous footstep.

    Returns (lb, ub) of the 2F footstep coordinates [x_f, y_f], and the 2F kinematic rows as
    (row, column, value) entries over the 2 (C + F) variables with their bounds (lk, uk)."""
    C, F, d = params.C, params.max_footsteps, params.delta_s
    n1 = C + F
    lb, ub = [-INF] * (2 * F), [INF] * (2 * F)
    lk, uk = [-INF] * (2 * F), [INF] * (2 * F)
    r_idx, c_idx, vals = [], [], []
    slots = fv.var_slot.tolist()
    xy = fv.xy_m.tolist()
    for n_j, j in enumerate(fv.indices.tolist()):
        s = slots[n_j]
        if s < 0:
            continue
        f = steps[j]
        lo_x, lo_y, hi_x, hi_y = -INF, -INF, INF, INF
        if f.region is not None:
            lo_x, lo_y = f.region.x_min_m, f.region.y_min_m
            hi_x, hi_y = f.region.x_max_m, f.region.y_max_m
        if j == fv.next_index and swing_foot_xy is not None:
            if t_k_s >= _liftoff_s(steps, j) - _EPS_S:
                reach = max(touchdown_s(steps, j) - t_k_s, d) * params.swing_speed_max_mps
                sx, sy = float(swing_foot_xy[0]), float(swing_foot_xy[1])
                lo_x, lo_y = max(lo_x, sx - reach), max(lo_y, sy - reach)
                hi_x, hi_y = min(hi_x, sx + reach), min(hi_y, sy + reach)
        if not params.footstep_adaptation:
            lo_x = hi_x = f.x_m
            lo_y = hi_y = f.y_m
        # an empty intersection keeps the patch side
        lb[s], lb[F + s], ub[s], ub[F + s] = lo_x, lo_y, max(hi_x, lo_x), max(hi_y, lo_y)
        prev = steps[j - 1]
        if prev.side == "both" or f.side == "both":
            continue
        scale = 1.0 - params.kin_sigma * min(abs(f.z_m - prev.z_m) / params.kin_max_step_height_m, 1.0)
        hx, hy = scale * params.kin_box_x_m / 2, scale * params.kin_box_y_m / 2
        lat = params.lateral_displacement_m * (1.0 if f.side == "left" else -1.0)
        c, sn = math.cos(prev.yaw_rad), math.sin(prev.yaw_rad)
        s_prev = slots[n_j - 1]
        for r, ax, ay, center, hw in ((s, c, sn, 0.0, hx), (F + s, -sn, c, lat, hy)):
            r_idx += (r, r)
            c_idx += (C + s, n1 + C + s)
            vals += (ax, ay)
            const = 0.0
            if s_prev >= 0:
                r_idx += (r, r)
                c_idx += (C + s_prev, n1 + C + s_prev)
                vals += (-ax, -ay)
            else:
                px, py = xy[n_j - 1]
                const = ax * px + ay * py
            lk[r] = center - hw + const
            uk[r] = center + hw + const
    return (np.array(lb), np.array(ub)), (r_idx, c_idx, vals), (np.array(lk), np.array(uk))


def build_qp_xy(params: MpcParams, tl: Timeline, lambda_1ps2: np.ndarray, h_end_m: float,
                x0: np.ndarray, y0: np.ndarray, t_k_s: float,
                prev_zmp_xy: np.ndarray | None = None,
                swing_foot_xy: np.ndarray | None = None,
                landed_xy: dict[float, tuple[float, float]] | None = None) -> HorizontalProblem:
    """Build the horizontal QP. x0, y0: (position, velocity) of the CoM at t_k.

    Variable layout: [x_z (C), x_f (F), y_z (C), y_f (F)]: the cost never couples the axes,
    only rotated constraint rows do.
    """
    C, P, F, d = params.C, params.P, params.max_footsteps, params.delta_s
    g = params.gravity_mps2
    lay = _layout(C, F, P)
    fv = footstep_vars(tl, t_k_s, F, landed_xy)
    steps = tl.footsteps
    n1 = C + F

    # moving constraint centre, eq. (8): mc = Wv f + c (per axis); row i weighs footsteps
    # col_i (1 - slide_i) and col_i + 1 (slide_i)
    col = tl.step - fv.indices[0]
    var = fv.var_slot >= 0
    W = np.zeros((P + 1, len(fv.indices)))
    W[lay.rows, col] = 1.0 - tl.slide
    W[lay.rows, col + 1] += tl.slide
    Wv = np.zeros((P + 1, F))
    Wv[:, fv.var_slot[var]] = W[:, var]
    c_xy = W[:, ~var] @ fv.xy_m[~var]          # (P+1, 2)

    support = tl.phase[:C] != FLIGHT
    sup = support.astype(float)
    WvC = Wv[:C]
    sWvC = sup[:, None] * WvC
    # per-axis cost: ||X_z - X_mc||^2 (support samples) + alpha ||Delta X_z||^2 + beta ||X_f - X^_f||^2
    # 2 (I + alpha D' diag(keep) D), D the difference matrix: tridiagonal. Flight samples get
    # the unit pin instead of the tracking term.
    first_kept = prev_zmp_xy is not None and bool(support[0])
    keep = np.empty(C)
    keep[0] = 1.0 if first_kept else 0.0
    np.logical_and(support[1:], support[:-1], out=keep[1:])
    alpha = params.alpha_xy
    diag_z = keep.copy()
    diag_z[:-1] += keep[1:]
    H1 = np.zeros((n1, n1))
    flat = H1.reshape(-1)
    flat[lay.diag] = 2.0 + (2.0 * alpha) * diag_z
    flat[lay.upper] = flat[lay.lower] = (-2.0 * alpha) * keep[1:]
    H1[:C, C:] = -2.0 * sWvC
    H1[C:, :C] = H1[:C, C:].T
    slot_used = np.zeros(F, dtype=bool)
    slot_used[fv.var_slot[var]] = True
    diag_f = np.where(slot_used, 2.0 * params.beta_xy, 1.0)
    H1[C:, C:] = 2.0 * (WvC.T @ sWvC)
    flat[lay.f_diag] += diag_f
    cand = np.zeros((F, 2))
    cand[fv.var_slot[var]] = fv.xy_m[var]
    res = sup[:, None] * c_xy[:C]                 # (C, 2)
    q2 = np.empty((n1, 2))
    q2[:C] = -2.0 * res
    q2[C:] = 2.0 * (WvC.T @ res) - diag_f[:, None] * cand
    if first_kept:
        q2[0] -= (2.0 * alpha) * np.asarray(prev_zmp_xy, dtype=float)
    qs = (q2[:, 0].copy(), q2[:, 1].copy())

    half = (params.zmp_box_x_m / 2, params.zmp_box_y_m / 2)
    coupled = _rotated(tl, support, fv.indices)
    (lb, ub), (kr, kc, kv), (lk, uk) = _footstep_rows(params, fv, steps, t_k_s, swing_foot_xy)
    Ck = np.zeros((2 * F, 2 * n1))
    Ck[kr, kc] = kv

    # stability constraint (22)/(24), with the gravity disturbance of (29)-(30)
    phi, B, D = interval_matrices(lambda_1ps2[:C], d)
    omega = math.sqrt(g / max(h_end_m, 1e-3))   # lambda_LIP = g / h^{k+C} (see NOTES)
    c_zmp, c_state, c_dist = stability_row(phi, B, D, omega)
    tw = tail_weights(omega, d, P - C)
    tail_var = tw @ Wv[C:]
    tail_c = tw @ c_xy[C:]                      # (2,)
    A = np.zeros((2, 2 * n1))
    A[0, :C] = c_zmp
    A[0, C:n1] = -tail_var
    A[1, n1:n1 + C] = c_zmp
    A[1, n1 + C:] = -tail_var
    b = tail_c - c_state @ np.array([x0, y0], dtype=float).T
    if tl.slope_rad.any():     # tangential gravity along +x on a ramp
        g_tan_x = -g * np.sin(tl.slope_rad)
        b[0] -= (tw @ g_tan_x[C:]) / omega**2 + c_dist @ g_tan_x[:C]

    if not coupled:   # the paper's QP-x and QP-y
        axes = []
        for k in (0, 1):
            sl = slice(k * n1, (k + 1) * n1)
            rk = slice(k * F, (k + 1) * F)
            rows_k = lay.axis_rows.copy()
            rows_k[:C, C:] = -WvC
            rows_k[C + F:] = Ck[rk, sl]
            lo_k = np.empty(C + 2 * F)
            hi_k = np.empty(C + 2 * F)
            mid = c_xy[:C, k]
            np.subtract(mid, half[k], out=lo_k[:C])
            np.add(mid, half[k], out=hi_k[:C])
            lo_k[:C][~support] = -INF
            hi_k[:C][~support] = INF
            lo_k[C:C + F], lo_k[C + F:] = lb[rk], lk[rk]
            hi_k[C:C + F], hi_k[C + F:] = ub[rk], uk[rk]
            axes.append(Problem(H=H1, g=qs[k], A=A[k:k + 1, sl], b=b[k:k + 1],
                                C=rows_k, l=lo_k, u=hi_k))
        return HorizontalProblem(None, tuple(axes), fv, False, omega, (phi[0], B[0], D[0]))
    # ZMP constraints (13) in the frame of the moving region: rows R(yaw)^T (p_z - p_mc)
    M = lay.axis_rows[:C].copy()
    M[:, C:] = -WvC
    Cb = np.zeros((2 * F, 2 * n1))
    Cb[np.arange(F), C + np.arange(F)] = 1.0
    Cb[F + np.arange(F), n1 + C + np.arange(F)] = 1.0
    cz, sz = np.cos(tl.yaw_rad[:C]), np.sin(tl.yaw_rad[:C])
    Cz = np.block([[cz[:, None] * M, sz[:, None] * M], [-sz[:, None] * M, cz[:, None] * M]])
    shift = np.concatenate([cz * c_xy[:C, 0] + sz * c_xy[:C, 1], -sz * c_xy[:C, 0] + cz * c_xy[:C, 1]])
    halves = np.concatenate([np.full(C, half[0]), np.full(C, half[1])])
    active = np.concatenate([support, support])
    H = np.zeros((2 * n1, 2 * n1))
    H[:n1, :n1] = H1
    H[n1:, n1:] = H1
    problem = Problem(H=H, g=np.concatenate(qs), A=A, b=b, C=np.vstack([Cz, Cb, Ck]),
                      l=np.concatenate([np.where(active, shift - halves, -INF), lb, lk]),
                      u=np.concatenate([np.where(active, shift + halves, INF), ub, uk]))
    return HorizontalProblem(problem, None, fv, True, omega, (phi[0], B[0], D[0]))


def _liftoff_s(steps, j: int) -> float:
    """Time at which the foot that lands as footstep j leaves the ground."""
    if j >= 2 and steps[j - 2].side != "both" and steps[j - 2].mode == "run":
        return steps[j - 2].start_s + steps[j - 2].single_support_s
    return steps[j - 1].start_s


def relax_stability(p: Problem, weight: float = 1e4) -> Problem:
    """Fallback: the stability equality becomes a heavily weighted cost term."""
    H = p.H + 2.0 * weight * p.A.T @ p.A
    g = p.g - 2.0 * weight * p.A.T @ p.b
    return Problem(H=H, g=g, A=np.zeros((0, p.n)), b=np.zeros(0), C=p.C, l=p.l, u=p.u)

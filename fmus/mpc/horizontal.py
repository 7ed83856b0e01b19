"""QP-xy: ZMP samples and footstep adaptation (paper section 5.3, turning and section 9).

Decision vector (one QP): [x_z (C), x_f (F), y_z (C), y_f (F)], the ZMP over
the control horizon and the next F footsteps that have not touched the ground.
Flight samples and unused footstep slots are pinned by a unit cost and carry
no active row, so the workspace has a fixed size. When every orientation in
the problem is zero the x and y parts share no row, and the problem splits
into the paper's QP-x and QP-y, built directly.
"""
from __future__ import annotations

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


def _rotated(tl: Timeline, support: np.ndarray, footstep_yaws: list[float]) -> bool:
    """True when some region of the problem is rotated off the world axes (x and y couple)."""
    if not any(footstep_yaws) and not any(f.yaw_rad for f in tl.footsteps):
        return False     # every orientation is exactly zero
    yaws = np.concatenate([tl.yaw_rad[:len(support)][support], footstep_yaws])
    return bool(np.any(np.abs(np.sin(yaws)) > 1e-12))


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
    fv = footstep_vars(tl, t_k_s, F, landed_xy)
    steps = tl.footsteps
    nJ = len(fv.indices)
    n1 = C + F

    # moving constraint centre, eq. (8): mc = Wv f + c (per axis)
    rows = np.arange(P + 1)
    col = tl.step - fv.indices[0]
    W = np.zeros((P + 1, nJ))
    W[rows, col] = 1.0 - tl.slide
    W[rows, col + 1] += tl.slide
    var = fv.var_slot >= 0
    Wv = np.zeros((P + 1, F))
    Wv[:, fv.var_slot[var]] = W[:, var]
    c_xy = W[:, ~var] @ fv.xy_m[~var]          # (P+1, 2)

    support = tl.phase[:C] != FLIGHT
    sup = support.astype(float)
    WvC = Wv[:C]
    # per-axis cost: ||X_z - X_mc||^2 (support samples) + alpha ||Delta X_z||^2 + beta ||X_f - X^_f||^2
    keep = np.concatenate([[1.0 if (prev_zmp_xy is not None and support[0]) else 0.0],
                           (support[1:] & support[:-1]).astype(float)])
    # 2 (I + alpha D' diag(keep) D), D the difference matrix: tridiagonal. Flight samples get
    # the unit pin instead of the tracking term.
    H1 = np.zeros((n1, n1))
    ar = np.arange(C)
    H1[ar, ar] = 2.0 * (1.0 + params.alpha_xy * (keep + np.append(keep[1:], 0.0)))
    H1[ar[1:], ar[:-1]] = H1[ar[:-1], ar[1:]] = -2.0 * params.alpha_xy * keep[1:]
    H1[:C, C:] = -2.0 * sup[:, None] * WvC
    H1[C:, :C] = H1[:C, C:].T
    slot_used = np.zeros(F, dtype=bool)
    slot_used[fv.var_slot[var]] = True
    diag_f = np.where(slot_used, 2.0 * params.beta_xy, 1.0)
    H1[C:, C:] = 2.0 * WvC.T @ (sup[:, None] * WvC) + np.diag(diag_f)
    cand = np.zeros((F, 2))
    cand[fv.var_slot[var]] = fv.xy_m[var]
    qs = []
    for k in (0, 1):
        q = np.zeros(n1)
        res = sup * c_xy[:C, k]
        q[:C] = -2.0 * res
        q[C:] = 2.0 * WvC.T @ res - diag_f * cand[:, k]
        if prev_zmp_xy is not None and support[0]:
            q[0] -= 2.0 * params.alpha_xy * prev_zmp_xy[k]
        qs.append(q)
    # ZMP constraints (13) in the frame of the moving region: rows R(yaw)^T (p_z - p_mc)
    M = np.zeros((C, n1))
    M[ar, ar] = 1.0
    M[:, C:] = -WvC
    half = (params.zmp_box_x_m / 2, params.zmp_box_y_m / 2)
    coupled = _rotated(tl, support, [steps[j].yaw_rad for j in fv.indices])

    # ground patch (14) and swing foot (16) as bounds on the footsteps (world frame)
    Cb = np.zeros((2 * F, 2 * n1))
    Cb[np.arange(F), C + np.arange(F)] = 1.0
    Cb[F + np.arange(F), n1 + C + np.arange(F)] = 1.0
    lb = np.full(2 * F, -INF)
    ub = np.full(2 * F, INF)
    # kinematic constraints (15) in the frame of the previous footstep
    Ck = np.zeros((2 * F, 2 * n1))
    lk = np.full(2 * F, -INF)
    uk = np.full(2 * F, INF)
    for n_j, j in enumerate(fv.indices):
        s = fv.var_slot[n_j]
        if s < 0:
            continue
        f = steps[j]
        lo = np.array([-INF, -INF])
        hi = np.array([INF, INF])
        if f.region is not None:
            lo = np.maximum(lo, [f.region.x_min_m, f.region.y_min_m])
            hi = np.minimum(hi, [f.region.x_max_m, f.region.y_max_m])
        if j == fv.next_index and swing_foot_xy is not None:
            if t_k_s >= _liftoff_s(steps, j) - _EPS_S:
                reach = max(touchdown_s(steps, j) - t_k_s, d) * params.swing_speed_max_mps
                lo = np.maximum(lo, np.asarray(swing_foot_xy) - reach)
                hi = np.minimum(hi, np.asarray(swing_foot_xy) + reach)
        if not params.footstep_adaptation:
            lo = hi = np.array([f.x_m, f.y_m])
        hi = np.maximum(hi, lo)   # an empty intersection keeps the patch side
        lb[[s, F + s]], ub[[s, F + s]] = lo, hi
        prev = steps[j - 1]
        if prev.side == "both" or f.side == "both":
            continue
        scale = 1.0 - params.kin_sigma * min(abs(f.z_m - prev.z_m) / params.kin_max_step_height_m, 1.0)
        hx, hy = scale * params.kin_box_x_m / 2, scale * params.kin_box_y_m / 2
        lat = params.lateral_displacement_m * (1.0 if f.side == "left" else -1.0)
        c, sn = np.cos(prev.yaw_rad), np.sin(prev.yaw_rad)
        s_prev = fv.var_slot[n_j - 1]
        for r, (ax, ay), center, hw in ((s, (c, sn), 0.0, hx), (F + s, (-sn, c), lat, hy)):
            Ck[r, C + s] += ax
            Ck[r, n1 + C + s] += ay
            const = 0.0
            if s_prev >= 0:
                Ck[r, C + s_prev] -= ax
                Ck[r, n1 + C + s_prev] -= ay
            else:
                px, py = fv.xy_m[n_j - 1]
                const = ax * px + ay * py
            lk[r] = center - hw + const
            uk[r] = center + hw + const

    # stability constraint (22)/(24), with the gravity disturbance of (29)-(30)
    phi, B, D = interval_matrices(lambda_1ps2[:C], d)
    omega = float(np.sqrt(g / max(h_end_m, 1e-3)))   # lambda_LIP = g / h^{k+C} (see NOTES)
    c_zmp, c_state, c_dist = stability_row(phi, B, D, omega)
    tw = tail_weights(omega, d, P - C)
    g_tan_x = -g * np.sin(tl.slope_rad)      # tangential gravity along +x on a ramp
    A = np.zeros((2, 2 * n1))
    b = np.zeros(2)
    tail_var = tw @ Wv[C:]
    for r, x_0, gt in ((0, x0, g_tan_x), (1, y0, np.zeros(P + 1))):
        A[r, r * n1:r * n1 + C] = c_zmp
        A[r, r * n1 + C:(r + 1) * n1] = -tail_var
        b[r] = (tw @ c_xy[C:, r] - (tw @ gt[C:]) / omega**2
                - c_state @ np.asarray(x_0, dtype=float) - c_dist @ gt[:C])

    if not coupled:   # the paper's QP-x and QP-y
        Cb_Ck = [np.vstack([Cb[k * F:(k + 1) * F], Ck[k * F:(k + 1) * F]]) for k in (0, 1)]
        axes = []
        for k in (0, 1):
            sl = slice(k * n1, (k + 1) * n1)
            rk = slice(k * F, (k + 1) * F)
            rows_k = np.zeros((C + 2 * F, n1))
            rows_k[:C] = M
            rows_k[C:] = Cb_Ck[k][:, sl]
            lo_k = np.empty(C + 2 * F)
            hi_k = np.empty(C + 2 * F)
            lo_k[:C] = c_xy[:C, k] - half[k]
            hi_k[:C] = c_xy[:C, k] + half[k]
            lo_k[:C][~support] = -INF
            hi_k[:C][~support] = INF
            lo_k[C:C + F], lo_k[C + F:] = lb[rk], lk[rk]
            hi_k[C:C + F], hi_k[C + F:] = ub[rk], uk[rk]
            axes.append(Problem(H=H1, g=qs[k], A=A[k:k + 1, sl], b=b[k:k + 1],
                                C=rows_k, l=lo_k, u=hi_k))
        return HorizontalProblem(None, tuple(axes), fv, False, omega, (phi[0], B[0], D[0]))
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

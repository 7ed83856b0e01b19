"""QP-xy: ZMP samples and footstep adaptation (paper section 5.3, turning and section 9).

On tilted patches (section 9) the paper writes the VH-IP in the patch frame, where gravity has a
tangential part, a known disturbance in (29)-(30). In the world coordinates used here the same
point mass obeys x'' = lambda (x - x_z) with vertical gravity and no disturbance (the line of
force runs from the ZMP on the patch to the CoM in either frame): the patch enters through the
ZMP's height (the footstep's, z_z in lambda) and the CoM height reference (vertical.py).
Adding the patch frame's disturbance to world coordinates would put the ZMP h sin(slope)
behind where the physics puts the centre of pressure (9.7 cm at 8 deg, h = 0.7 m).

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

from ismpc.fmus.mpc.dynamics import interval_matrices, stability_row, tail_weights
from ismpc.fmus.mpc.footsteps import FootstepVars, footstep_terms
from ismpc.fmus.mpc.jit import kernel
from ismpc.fmus.mpc.params import MpcParams
from ismpc.fmus.mpc.qp import INF, Problem, scaled_equalities
from ismpc.fmus.mpc.swing_momentum import swing_zmp_offset
from ismpc.fmus.mpc.timeline import Timeline

@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class HorizontalProblem:
    problem: Problem | None                    # the coupled QP-xy (some orientation non-zero)
    axes: tuple[Problem, Problem] | None       # QP-x and QP-y when no row couples the axes
    fvars: FootstepVars
    coupled: bool             # False: x and y share no row (yaw zero everywhere)
    omega_lip: float
    first_interval: tuple     # (Phi, B) of the interval [t_k, t_k + delta], for the prediction


def _rotated(tl: Timeline, C: int, footstep_indices: np.ndarray) -> bool:
    """True when some region of the problem is rotated off the world axes (x and y couple)."""
    plan_yaw = tl.window.yaw_plan
    if not plan_yaw.any():
        return False     # every orientation of the window (and so every sample's) is exactly zero
    support = ~tl.flight[:C]
    yaws = np.concatenate([tl.yaw_rad[:C][support], plan_yaw[footstep_indices]])
    return bool(np.any(np.abs(np.sin(yaws)) > 1e-12))


@kernel
def _cost_and_stability(C, F, col, slide, var_slot, xy, support, first_kept, prev_zmp, alpha, beta,
                        c_zmp, tw, c_state, x0, y0, zmp_offset):
    """Moving-constraint weights, the per-axis cost and the stability row (no rotation needed).

    Returns Wv (P+1, F), c_xy (P+1, 2): the moving constraint centre mc = Wv f + c_xy (eq. (8)),
    row i weighing window footstep col_i by 1 - slide_i and col_i + 1 by slide_i, plus the swing's
    offset zmp_offset_i (swing_momentum.py); H1 (n1, n1)
    and q (2, n1): the cost of one axis ||X_z - X_mc||^2 (support samples) + alpha ||Delta X_z||^2
    + beta ||X_f - X^_f||^2 (flight samples and unused footstep slots get a unit pin); a (n1,)
    and b (2,): the stability row a . [X_z, X_f] = b of each axis (same a for both)."""
    P1 = col.shape[0]
    n1 = C + F
    Wv = np.zeros((P1, F))
    c_xy = np.zeros((P1, 2))
    for i in range(P1):
        for t in range(2):
            jj = col[i] + t
            w = slide[i] if t else 1.0 - slide[i]
            s = var_slot[jj]
            if s >= 0:
                Wv[i, s] += w
            else:
                c_xy[i, 0] += w * xy[jj, 0]
                c_xy[i, 1] += w * xy[jj, 1]
        c_xy[i, 0] += zmp_offset[i, 0]
        c_xy[i, 1] += zmp_offset[i, 1]
    # 2 (I + alpha D' diag(keep) D), D the difference matrix (tridiagonal), the first
    # difference against the previous tick's ZMP when it is kept
    keep = np.zeros(C)
    keep[0] = 1.0 if first_kept else 0.0
    for i in range(1, C):
        keep[i] = 1.0 if support[i] and support[i - 1] else 0.0
    H1 = np.zeros((n1, n1))
    for i in range(C):
        nxt = keep[i + 1] if i + 1 < C else 0.0
        H1[i, i] = 2.0 + 2.0 * alpha * (keep[i] + nxt)
        if i > 0:
            H1[i - 1, i] = H1[i, i - 1] = -2.0 * alpha * keep[i]
    diag_f = np.ones(F)
    cand = np.zeros((F, 2))
    for jj in range(var_slot.shape[0]):
        s = var_slot[jj]
        if s >= 0:
            diag_f[s] = 2.0 * beta
            cand[s, 0], cand[s, 1] = xy[jj, 0], xy[jj, 1]
    q = np.zeros((2, n1))
    for i in range(C):
        if not support[i]:
            continue
        for s in range(F):
            H1[i, C + s] = H1[C + s, i] = -2.0 * Wv[i, s]
            for s2 in range(F):
                H1[C + s, C + s2] += 2.0 * Wv[i, s] * Wv[i, s2]
            for k in range(2):
                q[k, C + s] += 2.0 * Wv[i, s] * c_xy[i, k]
        q[0, i] = -2.0 * c_xy[i, 0]
        q[1, i] = -2.0 * c_xy[i, 1]
    for s in range(F):
        H1[C + s, C + s] += diag_f[s]
        for k in range(2):
            q[k, C + s] -= diag_f[s] * cand[s, k]
    if first_kept:
        q[0, 0] -= 2.0 * alpha * prev_zmp[0]
        q[1, 0] -= 2.0 * alpha * prev_zmp[1]
    # stability constraint (22)/(24): c_zmp . X_z + c_state . x0 = tail . (Wv f + c)
    a = np.zeros(n1)
    a[:C] = c_zmp
    b = np.zeros(2)
    for i in range(tw.shape[0]):
        for s in range(F):
            a[C + s] -= tw[i] * Wv[C + i, s]
        b[0] += tw[i] * c_xy[C + i, 0]
        b[1] += tw[i] * c_xy[C + i, 1]
    b[0] -= c_state[0] * x0[0] + c_state[1] * x0[1]
    b[1] -= c_state[0] * y0[0] + c_state[1] * y0[1]
    return Wv, c_xy, H1, q, a, b


@kernel
def _axis_rows(C, F, Wv, c_xy, support, half_x, half_y, lb, ub, kr, kc, kv, lk, uk):
    """Inequality rows of QP-x and QP-y when no row couples the axes: ZMP (13) in the moving
    region, the footstep bounds (14)/(16) and the kinematic rows (15) of each axis.
    Returns rows (2, C + 2F, n1), lo (2, C + 2F), hi (2, C + 2F)."""
    n1 = C + F
    m = C + 2 * F
    rows = np.zeros((2, m, n1))
    lo = np.empty((2, m))
    hi = np.empty((2, m))
    for k in range(2):
        half = half_x if k == 0 else half_y
        for i in range(C):
            rows[k, i, i] = 1.0
            for s in range(F):
                rows[k, i, C + s] = -Wv[i, s]
            if support[i]:
                lo[k, i] = c_xy[i, k] - half
                hi[k, i] = c_xy[i, k] + half
            else:
                lo[k, i] = -INF
                hi[k, i] = INF
        for s in range(F):
            rows[k, C + s, C + s] = 1.0
            lo[k, C + s], hi[k, C + s] = lb[k * F + s], ub[k * F + s]
            lo[k, C + F + s], hi[k, C + F + s] = lk[k * F + s], uk[k * F + s]
    for e in range(kr.shape[0]):
        r, c = kr[e], kc[e]
        k = r // F
        if c // n1 == k:     # the other axis' entries are zero when nothing is rotated
            rows[k, C + F + r - k * F, c - k * n1] = kv[e]
    return rows, lo, hi


@kernel
def _qp_xy(C, F, delta_s, lambda_1ps2, omega, step, first_step, slide, var_slot, xy, flight,
           have_prev, prev_x, prev_y, alpha, beta, x0, vx0, y0, vy0, half_x,
           half_y, lb, ub, kr, kc, kv, lk, uk, with_axis_rows, zmp_offset):
    """Every array of QP-xy that does not depend on the orientations (see _cost_and_stability
    and _axis_rows), the stability row, and the first interval's (Phi, B)."""
    support = ~flight[:C]
    first_kept = have_prev and support[0]
    prev_zmp = np.array([prev_x, prev_y])
    col = step - first_step
    phi, B = interval_matrices(lambda_1ps2[:C], delta_s)
    c_zmp, c_state = stability_row(phi, B, omega)
    tw = tail_weights(omega, delta_s, col.shape[0] - 1 - C)
    Wv, c_xy, H1, q, a, b = _cost_and_stability(C, F, col, slide, var_slot, xy, support, first_kept,
                                                prev_zmp, alpha, beta, c_zmp, tw, c_state,
                                                np.array([x0, vx0]), np.array([y0, vy0]), zmp_offset)
    bounds = np.empty((2, 2, C + 2 * F))      # [lo, hi] of each axis
    if with_axis_rows:
        rows, bounds[0], bounds[1] = _axis_rows(C, F, Wv, c_xy, support, half_x, half_y, lb, ub,
                                                kr, kc, kv, lk, uk)
    else:
        rows = np.zeros((2, 0, C + F))
    # packed outputs (each array returned costs about a microsecond): [a, b], the first
    # interval's (Phi, B) flat, the moving constraint [Wv, c_xy]
    ab = np.concatenate((a, b))
    first = np.concatenate((phi[0].ravel(), B[0]))
    centre = np.concatenate((Wv, c_xy), axis=1)
    return H1, q, ab, rows, bounds, first, centre


def build_qp_xy(params: MpcParams, tl: Timeline, lambda_1ps2: np.ndarray, h_end_m: float,
                x0: np.ndarray, y0: np.ndarray, t_k_s: float,
                prev_zmp_xy: np.ndarray | None = None,
                swing_foot_xy: np.ndarray | None = None,
                landed_xy: dict[float, tuple[float, float]] | None = None,
                previous_support: tuple[float, float, int, bool] | None = None) -> HorizontalProblem:
    """Build the horizontal QP. x0, y0: (position, velocity) of the CoM at t_k.

    Variable layout: [x_z (C), x_f (F), y_z (C), y_f (F)]: the cost never couples the axes,
    only rotated constraint rows do.
    """
    C, F, d = params.C, params.max_footsteps, params.delta_s
    g = params.gravity_mps2
    fv, fr = footstep_terms(params, tl, t_k_s, swing_foot_xy, landed_xy)
    n1 = C + F

    have_prev = prev_zmp_xy is not None
    prev_x, prev_y = (float(prev_zmp_xy[0]), float(prev_zmp_xy[1])) if have_prev else (0.0, 0.0)
    omega = math.sqrt(g / max(h_end_m, 1e-3))   # lambda_LIP = g / h^{k+C} (see NOTES)
    half = (params.zmp_box_x_m / 2, params.zmp_box_y_m / 2)
    lb, ub, kr, kc, kv, lk, uk = fr.lb, fr.ub, fr.rows, fr.cols, fr.vals, fr.lk, fr.uk
    coupled = _rotated(tl, C, fv.indices)
    offset = swing_zmp_offset(tl, params.swing_zmp_gain_m_per_mps2, fv.xy_m, previous_support)
    if offset is None:
        offset = np.zeros((tl.t_s.shape[0], 2))
    H1, q, ab, rows, (lo, hi), first, centre = _qp_xy(
        C, F, d, np.ascontiguousarray(lambda_1ps2, dtype=float), omega, tl.step, int(fv.indices[0]),
        tl.slide, fv.var_slot, fv.xy_m, tl.flight, have_prev, prev_x, prev_y, params.alpha_xy,
        params.beta_xy, float(x0[0]), float(x0[1]), float(y0[0]), float(y0[1]),
        half[0], half[1], lb, ub, kr, kc, kv, lk, uk, not coupled, offset)
    a, b = ab[:n1], ab[n1:]
    first = (first[:4].reshape(2, 2), first[4:6])
    if not coupled:   # the paper's QP-x and QP-y
        A = a.reshape(1, n1)
        axes = tuple(Problem(H=H1, g=q[k], A=A, b=b[k:k + 1], C=rows[k], l=lo[k], u=hi[k])
                     for k in (0, 1))
        return HorizontalProblem(None, axes, fv, False, omega, first)
    # ZMP constraints (13) in the frame of the moving region: rows R(yaw)^T (p_z - p_mc)
    WvC, c_xy = centre[:C, :F], centre[:, F:]
    support = ~tl.flight[:C]
    M = np.zeros((C, n1))
    M[np.arange(C), np.arange(C)] = 1.0
    M[:, C:] = -WvC
    Cb = np.zeros((2 * F, 2 * n1))
    Cb[np.arange(F), C + np.arange(F)] = 1.0
    Cb[F + np.arange(F), n1 + C + np.arange(F)] = 1.0
    Ck = np.zeros((2 * F, 2 * n1))
    Ck[kr, kc] = kv
    cz, sz = np.cos(tl.yaw_rad[:C]), np.sin(tl.yaw_rad[:C])
    Cz = np.block([[cz[:, None] * M, sz[:, None] * M], [-sz[:, None] * M, cz[:, None] * M]])
    shift = np.concatenate([cz * c_xy[:C, 0] + sz * c_xy[:C, 1], -sz * c_xy[:C, 0] + cz * c_xy[:C, 1]])
    halves = np.concatenate([np.full(C, half[0]), np.full(C, half[1])])
    active = np.concatenate([support, support])
    H = np.zeros((2 * n1, 2 * n1))
    H[:n1, :n1] = H1
    H[n1:, n1:] = H1
    A = np.zeros((2, 2 * n1))
    A[0, :n1] = a
    A[1, n1:] = a
    problem = Problem(H=H, g=q.reshape(-1), A=A, b=b, C=np.vstack([Cz, Cb, Ck]),
                      l=np.concatenate([np.where(active, shift - halves, -INF), lb, lk]),
                      u=np.concatenate([np.where(active, shift + halves, INF), ub, uk]))
    return HorizontalProblem(problem, None, fv, True, omega, first)


def relax_stability(p: Problem, weight: float = 1e4) -> Problem:
    """Fallback: the stability equality becomes a heavily weighted cost term (a row of huge
    coefficients scaled first, see qp.ROW_SCALE_ABOVE: squared, 1e21 would swamp the cost)."""
    A, b = scaled_equalities(p.A, p.b)
    H = p.H + 2.0 * weight * A.T @ A
    g = p.g - 2.0 * weight * A.T @ b
    return Problem(H=H, g=g, A=np.zeros((0, p.n)), b=np.zeros(0), C=p.C, l=p.l, u=p.u)

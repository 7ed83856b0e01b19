"""QP-xy: ZMP samples and footstep adaptation (paper section 5.3, turning and section 9).

Decision vector (one QP): [x_z (C), y_z (C), x_f (F), y_f (F)], the ZMP over
the control horizon and the next F footsteps that have not touched the ground.
Flight samples and unused footstep slots are pinned by a unit cost and carry
no active row, so the workspace has a fixed size. When every orientation in
the problem is zero the x and y parts share no row, and the problem splits
into the paper's QP-x and QP-y (see split_xy).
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


def footstep_vars(tl: Timeline, t_k_s: float, max_footsteps: int) -> FootstepVars:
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
    return FootstepVars(indices=idx, var_slot=slot, xy_m=xy, next_index=nxt)


@dataclass(frozen=True)
class HorizontalProblem:
    problem: Problem
    fvars: FootstepVars
    coupled: bool             # False: x and y share no row (yaw zero everywhere)
    omega_lip: float


def _rot_rows(yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.cos(yaw), np.sin(yaw)


def build_qp_xy(params: MpcParams, tl: Timeline, lambda_1ps2: np.ndarray, h_end_m: float,
                x0: np.ndarray, y0: np.ndarray, t_k_s: float,
                prev_zmp_xy: np.ndarray | None = None,
                swing_foot_xy: np.ndarray | None = None) -> HorizontalProblem:
    """Build the horizontal QP. x0, y0: (position, velocity) of the CoM at t_k."""
    C, P, F, d = params.C, params.P, params.max_footsteps, params.delta_s
    g = params.gravity_mps2
    fv = footstep_vars(tl, t_k_s, F)
    steps = tl.footsteps
    nJ = len(fv.indices)
    n = 2 * C + 2 * F
    ix_zx, ix_zy, ix_fx, ix_fy = 0, C, 2 * C, 2 * C + F

    # moving constraint centre, eq. (8): mc = Wv f + c (per axis)
    rows = np.arange(P + 1)
    col = tl.step - fv.indices[0]
    W = np.zeros((P + 1, nJ))
    W[rows, col] = 1.0 - tl.slide
    W[rows, col + 1] += tl.slide
    var = fv.var_slot >= 0
    Wv = np.zeros((P + 1, F))
    Wv[:, fv.var_slot[var]] = W[:, var]
    c_x = W[:, ~var] @ fv.xy_m[~var, 0]
    c_y = W[:, ~var] @ fv.xy_m[~var, 1]

    support = tl.phase[:C] != FLIGHT
    H = np.zeros((n, n))
    q = np.zeros(n)

    # cost term 1: ||X_z - X_mc||^2 over support samples
    E = np.zeros((C, n))
    for off_z, off_f, c in ((ix_zx, ix_fx, c_x), (ix_zy, ix_fy, c_y)):
        E[:] = 0.0
        E[np.arange(C), off_z + np.arange(C)] = 1.0
        E[:, off_f:off_f + F] = -Wv[:C]
        Es = E[support]
        H += 2.0 * Es.T @ Es
        q -= 2.0 * Es.T @ c[:C][support]
    # cost term 2: alpha ||Delta X_z||^2 between consecutive support samples
    pair = support[1:] & support[:-1]
    i1 = np.nonzero(pair)[0] + 1
    for off_z, k in ((ix_zx, 0), (ix_zy, 1)):
        Dd = np.zeros((len(i1), n))
        Dd[np.arange(len(i1)), off_z + i1] = 1.0
        Dd[np.arange(len(i1)), off_z + i1 - 1] = -1.0
        H += 2.0 * params.alpha_xy * Dd.T @ Dd
        if prev_zmp_xy is not None and support[0]:
            H[off_z, off_z] += 2.0 * params.alpha_xy
            q[off_z] -= 2.0 * params.alpha_xy * prev_zmp_xy[k]
    # cost term 3: beta ||X_f - X_f^hat||^2 ; pins for unused slots and flight samples
    slot_used = np.zeros(F, dtype=bool)
    slot_used[fv.var_slot[var]] = True
    cand = np.zeros((F, 2))
    cand[fv.var_slot[var]] = fv.xy_m[var]
    for off_f, k in ((ix_fx, 0), (ix_fy, 1)):
        diag = np.where(slot_used, 2.0 * params.beta_xy, 1.0)
        H[off_f + np.arange(F), off_f + np.arange(F)] += diag
        q[off_f:off_f + F] -= diag * cand[:, k]
    flight_idx = np.nonzero(~support)[0]
    for off_z in (ix_zx, ix_zy):
        H[off_z + flight_idx, off_z + flight_idx] += 1.0

    # ZMP constraints (13) in the frame of the moving region
    half_zx, half_zy = params.zmp_box_x_m / 2, params.zmp_box_y_m / 2
    cz, sz = _rot_rows(tl.yaw_rad[:C])
    Cz = np.zeros((2 * C, n))
    ar = np.arange(C)
    for r0, (a_x, a_y), half in ((0, (cz, sz), half_zx), (C, (-sz, cz), half_zy)):
        Cz[r0 + ar, ix_zx + ar] = a_x
        Cz[r0 + ar, ix_zy + ar] = a_y
        Cz[r0:r0 + C, ix_fx:ix_fx + F] = -a_x[:, None] * Wv[:C]
        Cz[r0:r0 + C, ix_fy:ix_fy + F] = -a_y[:, None] * Wv[:C]
    shift = np.concatenate([cz * c_x[:C] + sz * c_y[:C], -sz * c_x[:C] + cz * c_y[:C]])
    half = np.concatenate([np.full(C, half_zx), np.full(C, half_zy)])
    active = np.concatenate([support, support])
    lz = np.where(active, shift - half, -INF)
    uz = np.where(active, shift + half, INF)

    # ground patch (14) and swing foot (16) as bounds on the footsteps (world frame)
    Cb = np.zeros((2 * F, n))
    Cb[np.arange(2 * F), ix_fx + np.arange(2 * F)] = 1.0
    lb = np.full(2 * F, -INF)
    ub = np.full(2 * F, INF)
    # kinematic constraints (15) in the frame of the previous footstep
    Ck = np.zeros((2 * F, n))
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
            lift = _liftoff_s(steps, j)
            if t_k_s >= lift - _EPS_S:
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
        n_prev = n_j - 1
        s_prev = fv.var_slot[n_prev] if n_prev >= 0 else -1
        for r, (ax, ay), center, hw in ((s, (c, sn), 0.0, hx), (F + s, (-sn, c), lat, hy)):
            Ck[r, ix_fx + s] += ax
            Ck[r, ix_fy + s] += ay
            const = 0.0
            if s_prev >= 0:
                Ck[r, ix_fx + s_prev] -= ax
                Ck[r, ix_fy + s_prev] -= ay
            else:
                px, py = fv.xy_m[n_prev] if n_prev >= 0 else (prev.x_m, prev.y_m)
                const = ax * px + ay * py
            lk[r] = center - hw + const
            uk[r] = center + hw + const

    # stability constraint (22)/(24), with the gravity disturbance of (29)-(30)
    lam = lambda_1ps2[:C]
    phi, B, D = interval_matrices(lam, d)
    omega = float(np.sqrt(g / max(h_end_m, 1e-3)))   # lambda_LIP = g / h^{k+C} (see NOTES)
    c_zmp, c_state, c_dist = stability_row(phi, B, D, omega)
    tw = tail_weights(omega, d, P - C)
    g_tan_x = -g * np.sin(tl.slope_rad)      # tangential gravity along +x on a ramp
    A = np.zeros((2, n))
    b = np.zeros(2)
    tail_var = tw @ Wv[C:]
    for r, off_z, off_f, c, x_0, gt in ((0, ix_zx, ix_fx, c_x, x0, g_tan_x),
                                         (1, ix_zy, ix_fy, c_y, y0, np.zeros(P + 1))):
        A[r, off_z:off_z + C] = c_zmp
        A[r, off_f:off_f + F] = -tail_var
        b[r] = (tw @ c[C:] - (tw @ gt[C:]) / omega**2
                - c_state @ np.asarray(x_0) - c_dist @ gt[:C])

    Cm = np.vstack([Cz, Cb, Ck])
    lm = np.concatenate([lz, lb, lk])
    um = np.concatenate([uz, ub, uk])
    yaws = np.concatenate([tl.yaw_rad[:C][support], [steps[j].yaw_rad for j in fv.indices]])
    coupled = bool(np.any(np.abs(np.sin(yaws)) > 1e-12))
    return HorizontalProblem(Problem(H=H, g=q, A=A, b=b, C=Cm, l=lm, u=um), fv, coupled, omega)


def _liftoff_s(steps, j: int) -> float:
    """Time at which the foot that lands as footstep j leaves the ground."""
    if j >= 2 and steps[j - 2].side != "both" and steps[j - 2].mode == "run":
        return steps[j - 2].start_s + steps[j - 2].single_support_s
    return steps[j - 1].start_s


def axis_indices(params: MpcParams, axis: int) -> tuple[np.ndarray, np.ndarray, int]:
    """Variable, inequality-row and equality-row indices of one axis (0: x, 1: y)."""
    C, F = params.C, params.max_footsteps
    var = np.concatenate([axis * C + np.arange(C), 2 * C + axis * F + np.arange(F)])
    rows = np.concatenate([axis * C + np.arange(C), 2 * C + axis * F + np.arange(F),
                           2 * C + 2 * F + axis * F + np.arange(F)])
    return var, rows, axis


def split_xy(params: MpcParams, hp: HorizontalProblem) -> tuple[Problem, Problem]:
    """QP-x and QP-y of an uncoupled problem (all orientations zero)."""
    p = hp.problem
    out = []
    for axis in (0, 1):
        var, rows, eq = axis_indices(params, axis)
        out.append(Problem(H=p.H[np.ix_(var, var)], g=p.g[var], A=p.A[[eq]][:, var], b=p.b[[eq]],
                           C=p.C[np.ix_(rows, var)], l=p.l[rows], u=p.u[rows]))
    return out[0], out[1]


def relax_stability(p: Problem, weight: float = 1e6) -> Problem:
    """Fallback: the stability equality becomes a heavily weighted cost term."""
    H = p.H + 2.0 * weight * p.A.T @ p.A
    g = p.g - 2.0 * weight * p.A.T @ p.b
    return Problem(H=H, g=g, A=np.zeros((0, p.n)), b=np.zeros(0), C=p.C, l=p.l, u=p.u)

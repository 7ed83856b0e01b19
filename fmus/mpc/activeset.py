"""Exact solver for QP-xy by active sets, checked by the KKT conditions (ProxQP when it fails).

min 1/2 x'Hx + g'x  s.t.  A x = b,  l <= C x <= u, H positive definite. For a guess of the
inequality rows held at a bound (the working set), the equality-constrained problem has the
closed-form solution x = x0 - Y lam with x0 = -H^-1 g, Y = H^-1 E', lam = (E Y)^-1 (E x0 - e)
(E, e the equality rows and the working rows with their bounds). Rows found violated join the
working set, working rows whose multiplier has the wrong sign leave it, until the KKT
conditions of the convex problem hold: then x is its unique minimiser. Most ticks of the gait
have no active inequality at all, so one Cholesky factor of H (shared by QP-x and QP-y, which
have the same Hessian) and two triangular solves give the answer. A guess that does not
settle within max_iter sweeps, or a singular working set, reports failure and the caller
solves the problem with ProxQP.
"""
from __future__ import annotations

import time

import numpy as np
from scipy.linalg.lapack import dpotrf, dpotrs

from .qp import Problem, Solution


def factor_hessian(H: np.ndarray) -> np.ndarray | None:
    """Upper Cholesky factor of H (LAPACK potrf), or None when H is not positive definite."""
    c, info = dpotrf(H, lower=0, clean=0)
    return c if info == 0 else None


def factor_solve(factor: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """H^-1 rhs from the factor of factor_hessian (rhs a vector or a matrix of columns)."""
    return dpotrs(factor, rhs, lower=0)[0]


def _small_solve(S: np.ndarray, r: np.ndarray) -> np.ndarray | None:
    """S^-1 r for the (positive definite unless the rows are dependent) Schur complement."""
    if S.shape[0] == 1:
        return r / S[0, 0] if S[0, 0] > 1e-14 else None
    c = factor_hessian(S)
    return None if c is None else factor_solve(c, r)


def solve_active_set(p: Problem, factor=None, guess_lo: np.ndarray | None = None,
                     guess_hi: np.ndarray | None = None, max_iter: int = 12, tol: float = 1e-10,
                     eq_tol: float = 1e-8
                     ) -> tuple[Solution, np.ndarray, np.ndarray]:
    """Solve p. factor: cho_factor of p.H (computed when None); guess_lo/guess_hi: rows of p.C
    guessed at their lower/upper bound. Returns the solution and the final working sets."""
    t0 = time.perf_counter()
    m = p.C.shape[0]
    factor = factor_hessian(p.H) if factor is None else factor
    at_lo = np.zeros(m, bool) if guess_lo is None else guess_lo.copy()
    at_hi = np.zeros(m, bool) if guess_hi is None else guess_hi & ~at_lo
    if factor is None:
        return Solution(None, False, "ACTIVESET_FAILED", 0.0), at_lo, at_hi
    pinned = p.l >= p.u                     # rows fixed to one value are always held
    any_pinned = bool(pinned.any())
    if any_pinned:
        at_lo |= pinned
        at_hi &= ~pinned
    x0 = -factor_solve(factor, p.g)
    n_eq = p.A.shape[0]
    l_tol, u_tol = p.l - tol, p.u + tol
    for _ in range(max_iter):
        work = at_lo | at_hi
        any_work = bool(work.any())
        E, e = (np.vstack([p.A, p.C[work]]), np.concatenate([p.b, np.where(at_lo, p.l, p.u)[work]])
                ) if any_work else (p.A, p.b)
        if E.shape[0]:
            Y = factor_solve(factor, E.T)
            lam = _small_solve(E @ Y, E @ x0 - e)
            if lam is None:   # dependent working rows
                return Solution(None, False, "ACTIVESET_FAILED", 0.0), at_lo, at_hi
            x = x0 - Y @ lam
        else:
            x = x0
        cx = p.C @ x
        out = (cx < l_tol) | (cx > u_tol)
        if any_work:
            if out[work].any():   # the working rows are not met: a near-singular working set
                return Solution(None, False, "ACTIVESET_FAILED", 0.0), at_lo, at_hi
            out &= ~work
            lam_rows = np.zeros(m)
            lam_rows[work] = lam[n_eq:]
            # multiplier signs (lam on the row C_i x - bound = 0): <= 0 at a lower bound,
            # >= 0 at an upper one; a pinned row takes either sign
            bad = (at_lo & (lam_rows > tol)) | (at_hi & (lam_rows < -tol))
            if any_pinned:
                bad &= ~pinned
        else:
            bad = None
        if not out.any() and (bad is None or not bad.any()):
            if not np.isfinite(x).all() or np.abs(p.A @ x - p.b).max(initial=0.0) > eq_tol:
                return Solution(None, False, "ACTIVESET_FAILED", 0.0), at_lo, at_hi
            ms = (time.perf_counter() - t0) * 1e3
            return Solution(x, True, "ACTIVESET_SOLVED", ms), at_lo & ~pinned, at_hi
        low = out & (cx < l_tol)
        if bad is not None:
            at_lo &= ~bad
            at_hi &= ~bad
        at_lo |= low
        at_hi |= out & ~low
    return Solution(None, False, "ACTIVESET_MAX_ITER", (time.perf_counter() - t0) * 1e3), \
        at_lo & ~pinned, at_hi

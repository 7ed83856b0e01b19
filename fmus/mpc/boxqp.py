"""Exact solver for a strictly convex QP with box constraints only (QP-z), by active sets.

min 1/2 x'Hx + g'x  s.t.  l <= x <= u, H positive definite. Block principal pivoting: solve on
the free variables, fix the ones that leave their box at the violated bound, release fixed ones
whose multiplier has the wrong sign, until the KKT conditions hold. A few Cholesky solves of at
most n = C variables, far cheaper than an interior or proximal method for this size; when it
does not converge in max_iter sweeps it reports failure and the caller uses ProxQP. The loop
is compiled (see jit.py).
"""
from __future__ import annotations

import time

import numpy as np

from .activeset import cho_solve
from .jit import kernel
from .qp import Problem, Solution


@kernel
def _solve(H, g, l, u, at_lo, max_iter, tol):
    """The pivoting loop. Returns (x, solved, at_lo)."""
    n = H.shape[0]
    pinned = l >= u
    at_lo = at_lo & ~pinned
    at_hi = np.zeros(n, np.bool_)
    for _ in range(max_iter):
        x = np.zeros(n)
        for i in range(n):
            if pinned[i] or at_lo[i]:
                x[i] = l[i]
            elif at_hi[i]:
                x[i] = u[i]
        free = np.nonzero(~(pinned | at_lo | at_hi))[0]
        if free.shape[0]:
            rhs = -(g + H @ x)             # x is zero on the free variables here
            Hff = np.empty((free.shape[0], free.shape[0]))
            for a in range(free.shape[0]):
                for c in range(free.shape[0]):
                    Hff[a, c] = H[free[a], free[c]]
            # a principal block of a positive definite Hessian: LAPACK (LinAlgError if not)
            x[free] = cho_solve(np.linalg.cholesky(Hff), rhs[free])
        grad = H @ x + g
        done = True
        for i in range(n):
            is_free = not (pinned[i] or at_lo[i] or at_hi[i])
            if is_free and x[i] < l[i] - tol:
                at_lo[i] = True
                done = False
            elif is_free and x[i] > u[i] + tol:
                at_hi[i] = True
                done = False
            elif at_lo[i] and grad[i] < -tol:     # multiplier of x >= l must be >= 0
                at_lo[i] = False
                done = False
            elif at_hi[i] and grad[i] > tol:
                at_hi[i] = False
                done = False
        if done:
            return x, True, at_lo
    return np.zeros(n), False, at_lo


def solve_box_qp(p: Problem, active_lo: np.ndarray | None = None, max_iter: int = 50,
                 tol: float = 1e-10) -> tuple[Solution, np.ndarray]:
    """Solve p (its C must be the identity). active_lo: a guess of the variables at their lower
    bound (e.g. the previous tick's). Returns the solution and the final lower-active set."""
    t0 = time.perf_counter()
    n = p.H.shape[0]
    guess = np.zeros(n, bool) if active_lo is None else np.asarray(active_lo, dtype=bool)
    c = np.ascontiguousarray
    try:
        x, ok, at_lo = _solve(c(p.H, dtype=float), c(p.g, dtype=float), c(p.l, dtype=float),
                              c(p.u, dtype=float), guess, max_iter, tol)
    except np.linalg.LinAlgError:     # not positive definite on a free set: the caller falls back
        ok, at_lo = False, guess
    ms = (time.perf_counter() - t0) * 1e3
    if ok:
        return Solution(x, True, "BOXQP_SOLVED", ms), at_lo
    return Solution(None, False, "BOXQP_MAX_ITER", ms), at_lo

"""Exact solver for a strictly convex QP with box constraints only (QP-z), by active sets.

min 1/2 x'Hx + g'x  s.t.  l <= x <= u, H positive definite. Block principal pivoting: solve on
the free variables, fix the ones that leave their box at the violated bound, release fixed ones
whose multiplier has the wrong sign, until the KKT conditions hold. A few Cholesky solves of at
most n = C variables, far cheaper than an interior or proximal method for this size; when it
does not converge in max_iter sweeps it reports failure and the caller uses ProxQP.
"""
from __future__ import annotations

import time

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from .qp import Problem, Solution


def solve_box_qp(p: Problem, active_lo: np.ndarray | None = None, max_iter: int = 50,
                 tol: float = 1e-10) -> tuple[Solution, np.ndarray]:
    """Solve p (its C must be the identity). active_lo: a guess of the variables at their lower
    bound (e.g. the previous tick's). Returns the solution and the final lower-active set."""
    t0 = time.perf_counter()
    H, g, l, u = p.H, p.g, p.l, p.u
    n = H.shape[0]
    pinned = l >= u
    at_lo = np.zeros(n, bool) if active_lo is None else active_lo.copy()
    at_hi = np.zeros(n, bool)
    at_lo &= ~pinned
    x = np.empty(n)
    for _ in range(max_iter):
        fixed = pinned | at_lo | at_hi
        x[pinned] = l[pinned]
        x[at_lo] = l[at_lo]
        x[at_hi] = u[at_hi]
        free = ~fixed
        if free.any():
            rhs = -(g[free] + H[np.ix_(free, fixed)] @ x[fixed])
            x[free] = cho_solve(cho_factor(H[np.ix_(free, free)]), rhs)
        lo_v = free & (x < l - tol)
        hi_v = free & (x > u + tol)
        grad = H @ x + g
        bad_lo = at_lo & (grad < -tol)      # multiplier of x >= l must be >= 0
        bad_hi = at_hi & (grad > tol)
        if not (lo_v.any() or hi_v.any() or bad_lo.any() or bad_hi.any()):
            ms = (time.perf_counter() - t0) * 1e3
            return Solution(x.copy(), True, "BOXQP_SOLVED", ms), at_lo
        at_lo |= lo_v
        at_hi |= hi_v
        at_lo &= ~bad_lo
        at_hi &= ~bad_hi
    return Solution(None, False, "BOXQP_MAX_ITER", (time.perf_counter() - t0) * 1e3), at_lo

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

from .activeset import factor_hessian, factor_solve
from .qp import Problem, Solution


_factors: dict[tuple[int, bytes], tuple] = {}   # Cholesky factors of H_FF by (id(H), free set)


def _free_factor(H: np.ndarray, free: np.ndarray):
    """Cholesky factor of H restricted to the free variables. QP-z's Hessian is the same every
    tick and its free sets repeat with the gait, so the factors are kept (the Hessian with them,
    which keeps its id from being reused)."""
    key = (id(H), free.tobytes())
    hit = _factors.get(key)
    if hit is not None and hit[0] is H:
        return hit[1]
    if len(_factors) >= 256:
        _factors.clear()
    factor = factor_hessian(H[np.ix_(free, free)])
    _factors[key] = (H, factor)
    return factor


def solve_box_qp(p: Problem, active_lo: np.ndarray | None = None, max_iter: int = 50,
                 tol: float = 1e-10) -> tuple[Solution, np.ndarray]:
    """Solve p (its C must be the identity). active_lo: a guess of the variables at their lower
    bound (e.g. the previous tick's). Returns the solution and the final lower-active set."""
    t0 = time.perf_counter()
    H, g, l, u = p.H, p.g, p.l, p.u
    n = H.shape[0]
    pinned = l >= u
    at_lo = np.zeros(n, bool) if active_lo is None else active_lo & ~pinned
    at_hi = np.zeros(n, bool)
    for _ in range(max_iter):
        fixed = pinned | at_lo | at_hi
        x = np.zeros(n)
        x[pinned] = l[pinned]
        x[at_lo] = l[at_lo]
        x[at_hi] = u[at_hi]
        free = ~fixed
        if free.any():
            rhs = -(g + H @ x)[free]       # x is zero on the free variables here
            factor = _free_factor(H, free)
            if factor is None:
                break
            x[free] = factor_solve(factor, rhs)
        grad = H @ x + g
        lo_v = free & (x < l - tol)
        hi_v = free & (x > u + tol)
        bad_lo = at_lo & (grad < -tol)      # multiplier of x >= l must be >= 0
        bad_hi = at_hi & (grad > tol)
        if not (lo_v.any() or hi_v.any() or bad_lo.any() or bad_hi.any()):
            ms = (time.perf_counter() - t0) * 1e3
            return Solution(x, True, "BOXQP_SOLVED", ms), at_lo
        at_lo = (at_lo | lo_v) & ~bad_lo
        at_hi = (at_hi | hi_v) & ~bad_hi
    return Solution(None, False, "BOXQP_MAX_ITER", (time.perf_counter() - t0) * 1e3), at_lo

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

from ismpc.fmus.mpc.activeset import cho_solve
from ismpc.fmus.mpc.jit import kernel
from ismpc.fmus.mpc.qp import Problem, Solution


@kernel
def _free_hessian(H, free):
    n_f = free.shape[0]
    Hff = np.empty((n_f, n_f))
    for a in range(n_f):
        for c in range(n_f):
            Hff[a, c] = H[free[a], free[c]]
    return Hff


@kernel
def free_factor(H, free):
    """Lower Cholesky factor of H on the variables of index array free (LAPACK; LinAlgError if
    H restricted to them is not positive definite, which a positive definite H never is)."""
    return np.linalg.cholesky(_free_hessian(H, free))


@kernel
def _shifted(active):
    """The active set one sample earlier, the last sample repeated."""
    out = active.copy()
    out[:-1] = active[1:]
    return out


@kernel
def _solve(H, g, l, u, at_lo, factor, max_iter, tol):
    """The pivoting loop; factor: the Cholesky factor of H on the free set of the guess at_lo.
    Returns (x, solved, at_lo, factor of the final free set, whether that factor is new)."""
    n = H.shape[0]
    pinned = l >= u
    at_lo = at_lo & ~pinned
    at_hi = np.zeros(n, np.bool_)
    L = factor
    new = False
    for it in range(max_iter):
        x = np.zeros(n)
        for i in range(n):
            if pinned[i] or at_lo[i]:
                x[i] = l[i]
            elif at_hi[i]:
                x[i] = u[i]
        free = np.nonzero(~(pinned | at_lo | at_hi))[0]
        if free.shape[0]:
            rhs = -(g + H @ x)             # x is zero on the free variables here
            if it > 0:   # the free set moved: a principal block of a positive definite Hessian
                L = free_factor(H, free)
                new = True
            x[free] = cho_solve(L, np.zeros(free.shape[0], np.int64), rhs[free])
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
            return x, True, at_lo, L, new
    return np.zeros(n), False, at_lo, L, new


_factors: dict[tuple[int, bytes], tuple] = {}   # Cholesky factors of H_FF by (id(H), free set)


def _cached_factor(H: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Factor of H on the free variables. QP-z's Hessian is the same every tick and its free
    sets repeat with the gait, so the factors are kept (with the Hessian, which keeps its id
    from being reused)."""
    key = (id(H), free.tobytes())
    hit = _factors.get(key)
    if hit is not None and hit[0] is H:
        return hit[1]
    factor = free_factor(H, np.flatnonzero(free)) if free.any() else np.zeros((0, 0))
    _keep(H, free, factor)
    return factor


def _keep(H: np.ndarray, free: np.ndarray, factor: np.ndarray) -> None:
    if len(_factors) >= 256:
        _factors.clear()
    _factors[(id(H), free.tobytes())] = (H, factor)


def solve_box_qp(p: Problem, active_lo: np.ndarray | None = None, max_iter: int = 50,
                 tol: float = 1e-10, shift_guess: bool = False) -> tuple[Solution, np.ndarray]:
    """Solve p (its C must be the identity). active_lo: a guess of the variables at their lower
    bound (e.g. the previous tick's; shift_guess: moved one sample earlier first). Returns the
    solution and the final lower-active set."""
    t0 = time.perf_counter()
    n = p.H.shape[0]
    c = np.ascontiguousarray
    H, g, l, u = c(p.H, dtype=float), c(p.g, dtype=float), c(p.l, dtype=float), c(p.u, dtype=float)
    pinned = l >= u
    if active_lo is None:
        guess = np.zeros(n, bool)
    else:
        guess = (_shifted(active_lo) if shift_guess else np.asarray(active_lo, dtype=bool)) & ~pinned
    try:
        factor = _cached_factor(p.H, ~(pinned | guess))
        x, ok, at_lo, final, new = _solve(H, g, l, u, guess, factor, max_iter, tol)
    except np.linalg.LinAlgError:     # not positive definite on a free set: the caller falls back
        ok, at_lo = False, guess
    else:
        if new:
            _keep(p.H, ~(pinned | at_lo), final)
    ms = (time.perf_counter() - t0) * 1e3
    if ok:
        return Solution(x, True, "BOXQP_SOLVED", ms), at_lo
    return Solution(None, False, "BOXQP_MAX_ITER", ms), at_lo

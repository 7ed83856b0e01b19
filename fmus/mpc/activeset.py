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
solves the problem with ProxQP. The loops are compiled (see jit.py).
"""
from __future__ import annotations

import time

import numpy as np

from ismpc.fmus.mpc.jit import kernel
from ismpc.fmus.mpc.qp import INF, Problem, Solution

SOLVED, FAILED, MAX_ITER = 0, 1, 2
_STATUS = ("ACTIVESET_SOLVED", "ACTIVESET_FAILED", "ACTIVESET_MAX_ITER")


@kernel
def cholesky(H):
    """(L, first, ok): lower Cholesky factor of H, the column of the first non-zero of each of
    its rows, ok False when H is not positive definite.

    Envelope (profile) Cholesky: L is zero left of each row's first non-zero of H, so only the
    envelope is computed. QP-xy's Hessian is tridiagonal in the ZMP samples with F dense
    footstep rows: its factor costs O(C F^2) instead of O(n^3)."""
    n = H.shape[0]
    L = np.zeros((n, n))
    first = np.empty(n, np.int64)
    for i in range(n):
        f = i
        for j in range(i):
            if H[i, j] != 0.0:
                f = j
                break
        first[i] = f
    for i in range(n):
        fi = first[i]
        for j in range(fi, i + 1):
            s = H[i, j]
            for k in range(max(fi, first[j]), j):
                s -= L[i, k] * L[j, k]
            if j < i:
                L[i, j] = s / L[j, j]
            elif s > 1e-14:
                L[i, i] = np.sqrt(s)
            else:
                return L, first, False
    return L, first, True


@kernel
def cho_solve(L, first, r):
    """H^-1 r for H = L L' (r a vector); first: where each row of L starts (0: dense)."""
    n = L.shape[0]
    y = r.copy()
    for i in range(n):            # L y = r
        s = y[i]
        for j in range(first[i], i):
            s -= L[i, j] * y[j]
        y[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):   # L' x = y, row by row of L
        y[i] /= L[i, i]
        xi = y[i]
        for j in range(first[i], i):
            y[j] -= L[i, j] * xi
    return y


@kernel
def _cho_solve_rows(L, first, E):
    """H^-1 E' as an (n, k) array, for the k rows of E."""
    k, n = E.shape
    Y = np.empty((n, k))
    for c in range(k):
        Y[:, c] = cho_solve(L, first, E[c])
    return Y


@kernel
def _solve(L, first, g, A, b, Cm, l, u, at_lo, at_hi, max_iter, tol, eq_tol):
    """The active-set iteration. Returns (x, status, at_lo, at_hi)."""
    m, n = Cm.shape
    n_eq = A.shape[0]
    pinned = l >= u              # rows fixed to one value are always held
    for i in range(m):
        if pinned[i]:
            at_lo[i] = True
            at_hi[i] = False
    x0 = -cho_solve(L, first, g)
    x = x0
    for _ in range(max_iter):
        work = np.nonzero(at_lo | at_hi)[0]
        k = n_eq + work.shape[0]
        lam = np.zeros(k)
        if k > 0:
            E = np.empty((k, n))
            e = np.empty(k)
            E[:n_eq] = A
            e[:n_eq] = b
            for r in range(work.shape[0]):
                i = work[r]
                E[n_eq + r] = Cm[i]
                e[n_eq + r] = l[i] if at_lo[i] else u[i]
            Y = _cho_solve_rows(L, first, E)
            Ls, first_s, ok = cholesky(E @ Y)
            if not ok:           # dependent working rows
                return x0, FAILED, at_lo, at_hi
            lam = cho_solve(Ls, first_s, E @ x0 - e)
            x = x0 - Y @ lam
        else:
            x = x0
        cx = Cm @ x
        low = cx < l - tol
        out = low | (cx > u + tol)
        bad = np.zeros(m, np.bool_)
        for r in range(work.shape[0]):
            i = work[r]
            if out[i]:           # the working rows are not met: a near-singular working set
                return x0, FAILED, at_lo, at_hi
            # multiplier signs (lam on the row C_i x - bound = 0): <= 0 at a lower bound,
            # >= 0 at an upper one; a pinned row takes either sign
            li = lam[n_eq + r]
            bad[i] = not pinned[i] and ((at_lo[i] and li > tol) or (at_hi[i] and li < -tol))
        if not out.any() and not bad.any():
            if not np.isfinite(x).all():
                return x0, FAILED, at_lo, at_hi
            if n_eq and np.abs(A @ x - b).max() > eq_tol:
                return x0, FAILED, at_lo, at_hi
            return x, SOLVED, at_lo & ~pinned, at_hi
        for i in range(m):
            if bad[i]:
                at_lo[i] = at_hi[i] = False
            if out[i]:
                at_lo[i] = low[i]
                at_hi[i] = not low[i]
    return x0, MAX_ITER, at_lo & ~pinned, at_hi


@kernel
def shifted_working_set(prev_lo, prev_hi, l, u, zmp_rows, second_axis_rows):
    """Last tick's working rows as this tick's guess: the ZMP rows (the first zmp_rows, and for
    the coupled problem also the next zmp_rows of the second axis) move one sample earlier, the
    last one repeated; the other rows stay. Rows without a finite bound are left out."""
    m = prev_lo.shape[0]
    lo = prev_lo.copy()
    hi = prev_hi.copy()
    blocks = 2 if second_axis_rows else 1
    for blk in range(blocks):
        off = blk * zmp_rows
        for i in range(zmp_rows - 1):
            lo[off + i] = prev_lo[off + i + 1]
            hi[off + i] = prev_hi[off + i + 1]
    for i in range(m):
        lo[i] = lo[i] and l[i] > -INF / 2
        hi[i] = hi[i] and u[i] < INF / 2
    return lo, hi


def factor_hessian(H: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(L, first): the lower Cholesky factor of H and where its rows start, or None when H is
    not positive definite."""
    L, first, ok = cholesky(np.ascontiguousarray(H, dtype=float))
    return (L, first) if ok else None


def factor_solve(factor: tuple[np.ndarray, np.ndarray], rhs: np.ndarray) -> np.ndarray:
    """H^-1 rhs from the factor of factor_hessian (rhs a vector or a matrix of columns)."""
    rhs = np.asarray(rhs, dtype=float)
    if rhs.ndim == 1:
        return cho_solve(*factor, np.ascontiguousarray(rhs))
    return _cho_solve_rows(*factor, np.ascontiguousarray(rhs.T))


def solve_active_set(p: Problem, factor=None, guess_lo: np.ndarray | None = None,
                     guess_hi: np.ndarray | None = None, max_iter: int = 12, tol: float = 1e-10,
                     eq_tol: float = 1e-8
                     ) -> tuple[Solution, np.ndarray, np.ndarray]:
    """Solve p. factor: factor_hessian(p.H) (computed when None); guess_lo/guess_hi: rows of p.C
    guessed at their lower/upper bound. Returns the solution and the final working sets."""
    t0 = time.perf_counter()
    m = p.C.shape[0]
    factor = factor_hessian(p.H) if factor is None else factor
    at_lo = np.zeros(m, bool) if guess_lo is None else guess_lo.copy()
    at_hi = np.zeros(m, bool) if guess_hi is None else guess_hi & ~at_lo
    if factor is None:
        return Solution(None, False, _STATUS[FAILED], 0.0), at_lo, at_hi
    c = np.ascontiguousarray
    x, code, at_lo, at_hi = _solve(factor[0], factor[1], c(p.g, dtype=float), c(p.A, dtype=float),
                                   c(p.b, dtype=float), c(p.C, dtype=float), c(p.l, dtype=float),
                                   c(p.u, dtype=float), at_lo, at_hi, max_iter, tol, eq_tol)
    ms = (time.perf_counter() - t0) * 1e3
    return Solution(x if code == SOLVED else None, code == SOLVED, _STATUS[code], ms), at_lo, at_hi

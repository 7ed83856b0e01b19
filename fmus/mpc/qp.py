"""QP problems and solvers: a built problem is data; solving it is a separate step (pink style).

The default solver keeps one warm-started ProxQP dense workspace per problem
shape for the whole run and only updates it (a new workspace per tick costs
several times more). Any other solver installed for qpsolvers can be selected
by name; it solves the same Problem.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import SolverError

INF = 1e20  # bound of an inactive inequality row
# An equality row whose largest coefficient exceeds this is divided by it before ProxQP sees it:
# the stability constraint's row grows with exp(eta T) and, for a vertical plan far off, reaches
# 1e21, where ProxQP iterates for minutes; scaled, the same problem solves in 1 ms. Rows below
# the threshold are passed as built (solutions unchanged to the bit).
ROW_SCALE_ABOVE = 1e8
# ProxQP's inner iterations per outer one (its default 1500): on problems far off (a robot
# falling) a solve could take 1-100 s; bounded, it gives up within tens of milliseconds and the
# MPC's relaxed fallback takes over.
MAX_INNER_ITERATIONS = 100
# ProxQP outer iterations that the QP-xy stage may spend in one tick, over every fallback solve
# (warm start, fresh workspace, relaxed stability; QP-x and QP-y): two full solves. A robot in a
# state where every solve fails would otherwise spend eight full solves a tick (about 1.5 s on
# HRP-4); past the budget a solve is not tried and the MPC shifts its previous solution.
XY_ITERATIONS_PER_TICK = 400
BUDGET_SPENT = "PROXQP_BUDGET_SPENT"   # the status of a problem the budget left untried


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class Problem:
    """min 1/2 x'Hx + g'x  s.t.  A x = b,  l <= C x <= u."""

    H: np.ndarray
    g: np.ndarray
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    l: np.ndarray
    u: np.ndarray

    @property
    def n(self) -> int:
        return self.H.shape[0]


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class Solution:
    x: np.ndarray | None
    found: bool
    status: str
    solve_ms: float
    iterations: int = 0   # ProxQP outer iterations spent (0 for the other solvers)


class ProxQpWorkspace:
    """ProxQP dense solvers kept for the whole run, one per problem shape.

    box=True: the problem's C is the identity and its rows go to ProxQP's box
    constraints (faster for QP-z). warm_start: start from the previous result
    (pays off when consecutive problems are close, as for QP-xy).
    """

    def __init__(self, eps_abs: float = 1e-9, max_iter: int = 200, box: bool = False,
                 warm_start: bool = True) -> None:
        try:
            from proxsuite import proxqp
        except ImportError as exc:  # pragma: no cover - proxsuite is a dependency
            raise SolverError("proxsuite is not installed: pip install proxsuite") from exc
        self._proxqp = proxqp
        self._eps_abs = eps_abs
        self._max_iter = max_iter
        self._box = box
        self._warm = warm_start
        self._qps: dict[tuple[int, int, int], object] = {}

    def solve(self, p: Problem, max_iter: int | None = None) -> Solution:
        """max_iter: outer iterations this call may spend over its tries (default: the
        workspace's own bound per try); with none left the problem is not tried."""
        budget = 2 * self._max_iter if max_iter is None else max_iter
        if budget <= 0:
            return Solution(x=None, found=False, status=BUDGET_SPENT, solve_ms=0.0)
        key = (p.n, p.A.shape[0], p.C.shape[0])
        t0 = time.perf_counter()
        qp = self._qps.get(key)
        A, b = scaled_equalities(p.A, p.b) if p.A.shape[0] else (None, None)
        rows = (None, None, None, p.l, p.u) if self._box else (p.C, p.l, p.u)
        if qp is None:
            qp = self._new_qp(p, key, A, b, rows, budget)
        else:
            # the first equilibration is kept: recomputing it each tick costs 3x the solve
            qp.update(p.H, p.g, A, b, *rows, update_preconditioner=False)
            qp.settings.max_iter = min(self._max_iter, budget)
            qp.solve()
        spent = int(qp.results.info.iter_ext)
        status = str(qp.results.info.status).split(".")[-1]
        if status != "PROXQP_SOLVED" and spent < budget:
            # a warm start or an equilibration from a different problem can stall: retry
            # with a fresh workspace
            del self._qps[key]
            qp = self._new_qp(p, key, A, b, rows, budget - spent)
            spent += int(qp.results.info.iter_ext)
            status = str(qp.results.info.status).split(".")[-1]
        ms = (time.perf_counter() - t0) * 1e3
        found = status == "PROXQP_SOLVED"
        x = np.array(qp.results.x) if found else None
        if found and not np.all(np.isfinite(x)):
            found, x = False, None
        return Solution(x=x, found=found, status=status, solve_ms=ms, iterations=spent)

    def _new_qp(self, p: Problem, key, A, b, rows, budget: int):
        proxqp = self._proxqp
        qp = proxqp.dense.QP(p.n, key[1], 0, True) if self._box else proxqp.dense.QP(*key)
        qp.settings.eps_abs = self._eps_abs
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = min(self._max_iter, budget)
        qp.settings.max_iter_in = MAX_INNER_ITERATIONS
        qp.settings.verbose = False
        qp.init(p.H, p.g, A, b, *rows)
        qp.solve()
        # warm starts only once a previous result exists (proxsuite crashes otherwise)
        if self._warm:
            qp.settings.initial_guess = proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        self._qps[key] = qp
        return qp


def scaled_equalities(A: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A x = b with every row whose largest |coefficient| exceeds ROW_SCALE_ABOVE divided by it
    (the same constraint, well scaled); the arrays themselves when no row does."""
    size = np.max(np.abs(A), axis=1)
    big = size > ROW_SCALE_ABOVE
    if not big.any():
        return A, b
    scale = np.where(big, size, 1.0)
    return A / scale[:, None], b / scale


class QpsolversBackend:
    """Any solver of qpsolvers, by name (a new problem each call)."""

    def __init__(self, solver: str) -> None:
        import qpsolvers

        if solver not in qpsolvers.available_solvers:
            raise SolverError(
                f"QP solver {solver!r} is not installed; available: {sorted(qpsolvers.available_solvers)}"
                f" (install one with pip install qpsolvers[{solver}])"
            )
        self.solver = solver

    def solve(self, p: Problem, max_iter: int | None = None) -> Solution:   # noqa: ARG002 - no budget
        import qpsolvers

        finite_l = p.l > -INF / 2
        finite_u = p.u < INF / 2
        G = np.vstack([p.C[finite_u], -p.C[finite_l]])
        h = np.concatenate([p.u[finite_u], -p.l[finite_l]])
        t0 = time.perf_counter()
        try:
            x = qpsolvers.solve_qp(p.H, p.g, G if len(h) else None, h if len(h) else None,
                                   p.A if p.A.shape[0] else None, p.b if p.A.shape[0] else None,
                                   solver=self.solver)
        except Exception as exc:  # a foreign solver error is a failed solve, never a crash
            return Solution(None, False, f"error: {exc}", (time.perf_counter() - t0) * 1e3)
        ms = (time.perf_counter() - t0) * 1e3
        ok = x is not None and bool(np.all(np.isfinite(x)))
        return Solution(x if ok else None, ok, "solved" if ok else "failed", ms)


def make_backend(solver: str, **proxqp_options):
    """The backend for a solver name: "proxqp" is the kept ProxQP workspace."""
    return ProxQpWorkspace(**proxqp_options) if solver == "proxqp" else QpsolversBackend(solver)

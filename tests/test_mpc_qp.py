"""Structure of the built QPs (which rows are active when) and agreement between solvers."""
import numpy as np
import pytest

import mpc_plans as mp
from ismpc.fmus.mpc.boxqp import solve_box_qp
from ismpc.fmus.mpc.horizontal import build_qp_xy
from ismpc.fmus.mpc.params import HRP4_MPC
from ismpc.fmus.mpc.qp import INF, ProxQpWorkspace, QpsolversBackend
from ismpc.fmus.mpc.timeline import FLIGHT, sample_plan
from ismpc.fmus.mpc.vertical import VerticalModel, build_qp_z, ramp_rise_m, vertical_prediction

P = HRP4_MPC.with_overrides({"lateral_displacement_m": 0.18})
MG = P.mass_kg * P.gravity_mps2


def running_timeline(t_s=2.0):
    plan = mp.run_flat(20)
    return plan, sample_plan(plan, t_s, P.delta_s, P.P)


def test_qp_z_bounds_follow_the_phases():
    _, tl = running_timeline()
    qp = build_qp_z(VerticalModel(P), tl, 0.72, 0.1, 400.0)
    flight = tl.phase[:P.C] == FLIGHT
    assert flight.any() and (~flight).any()
    np.testing.assert_array_equal(qp.l[flight], 0.0)        # f_z = 0 in flight, eq. (10)
    np.testing.assert_array_equal(qp.u[flight], 0.0)
    np.testing.assert_allclose(qp.l[~flight], P.f_min_N / MG)  # f_z >= f_min, eq. (9)
    assert np.all(qp.u[~flight] >= INF)
    assert np.all(np.linalg.eigvalsh(qp.H) > 0)


def test_on_a_ramp_the_height_reference_follows_the_ramp_under_the_com():
    """Section 9 in world coordinates: h above the ramp under the CoM, not above the footstep."""
    plan, _ = mp.run_ramps()
    step = next(f for f in plan.footsteps if f.slope_rad > 0.0)
    t_s = step.start_s + 0.05
    tl = sample_plan(plan, t_s, P.delta_s, P.P)
    x0_m, vx0_mps = step.x_m - 0.1, 1.0
    rise = ramp_rise_m(tl, x0_m, vx0_mps)
    single = (tl.step == tl.step[0]) & (tl.phase == tl.phase[0]) & (tl.slope_rad > 0.0)
    assert single.sum() > 10 and np.any(tl.slope_rad == 0.0)
    x_com = x0_m + vx0_mps * (tl.t_s - t_s)
    np.testing.assert_allclose(rise[single], np.tan(step.slope_rad) * (x_com[single] - step.x_m), atol=1e-12)
    assert rise[single][0] < 0.0 < rise[single][-1]          # below the footstep's height, then above
    np.testing.assert_array_equal(rise[tl.slope_rad == 0.0], 0.0)   # flights and level supports
    # QP-z then asks for a CoM that climbs with the ramp under it, stance after stance
    model = VerticalModel(P)
    z_m = {}
    for name, r in (("level", None), ("ramp", rise)):
        w, _ = solve_box_qp(build_qp_z(model, tl, step.z_m + 0.68, 0.0, MG, r))
        z_m[name] = vertical_prediction(model, tl, step.z_m + 0.68, 0.0, w.x).z_m
    higher = z_m["ramp"] - z_m["level"]
    assert np.all(higher >= -1e-9)
    last = int(np.flatnonzero(tl.slope_rad[:P.C + 1] > 0.0)[-1])   # the horizon's last tilted sample
    assert higher[last] > 0.5 * rise[last] > 0.02


def test_box_solver_matches_proxqp_and_daqp():
    plan, _ = running_timeline()
    model = VerticalModel(P)
    ws = ProxQpWorkspace(box=True, warm_start=False, eps_abs=1e-10)
    daqp = QpsolversBackend("daqp")
    for t in np.arange(1.0, 4.0, 0.13):
        qp = build_qp_z(model, sample_plan(plan, t, P.delta_s, P.P), 0.70 + 0.05 * np.sin(t), 0.2, 350.0)
        ours, _ = solve_box_qp(qp)
        assert ours.found
        np.testing.assert_allclose(ours.x, ws.solve(qp).x, atol=1e-8)
        np.testing.assert_allclose(ours.x, daqp.solve(qp).x, atol=1e-8)


def horizontal(tl, plan, t_s):
    """QP-xy at t_s from the state the closed loop reaches there."""
    _, states, _ = mp.closed_loop(plan, P, t_s + P.delta_s)
    s = states[-1]
    model = VerticalModel(P)
    qpz = build_qp_z(model, tl, s.position_m[2], s.velocity_mps[2], MG)
    w, _ = solve_box_qp(qpz)
    vp = vertical_prediction(model, tl, s.position_m[2], s.velocity_mps[2], w.x)
    return build_qp_xy(P, tl, vp.lambda_1ps2, vp.z_m[P.C] - tl.z_mc_m[P.C],
                       [s.position_m[0], s.velocity_mps[0]], [s.position_m[1], s.velocity_mps[1]], t_s)


def test_qp_xy_flight_samples_have_no_active_zmp_row():
    plan, tl = running_timeline()
    hp = horizontal(tl, plan, 2.0)
    assert not hp.coupled and hp.problem is None
    flight = tl.phase[:P.C] == FLIGHT
    for axis in hp.axes:
        zmp_rows = slice(0, P.C)
        assert np.all(axis.l[zmp_rows][flight] <= -INF) and np.all(axis.u[zmp_rows][flight] >= INF)
        assert np.all(np.abs(axis.u[zmp_rows][~flight] - axis.l[zmp_rows][~flight] - 0.08) < 1e-12)
        # the stability constraint does not see the ZMP in flight
        assert np.all(axis.A[0, :P.C][flight] == 0.0)


def test_turning_couples_x_and_y_and_solvers_agree():
    plan = mp.turning_walk(0.3)
    tl = sample_plan(plan, 3.0, P.delta_s, P.P)
    hp = horizontal(tl, plan, 3.0)
    assert hp.coupled and hp.axes is None
    ours = ProxQpWorkspace().solve(hp.problem)
    other = QpsolversBackend("quadprog").solve(hp.problem)
    assert ours.found and other.found
    np.testing.assert_allclose(ours.x, other.x, atol=1e-6)
    r = hp.problem.C @ ours.x
    assert np.all(r >= hp.problem.l - 1e-7) and np.all(r <= hp.problem.u + 1e-7)
    np.testing.assert_allclose(hp.problem.A @ ours.x, hp.problem.b, atol=1e-7)


def test_unknown_solver_is_a_clear_error():
    from ismpc.fmus.common.errors import SolverError

    with pytest.raises(SolverError, match="not installed; available"):
        QpsolversBackend("no-such-solver")


def _closed_loop_xy_problems(plan, duration_s, pushes=()):
    """Every QP-xy problem (QP-x and QP-y, or the coupled one) a closed loop of the Python
    implementation builds."""
    from ismpc.fmus.mpc import controller

    problems = []
    real = controller.IsMpc._solve_xy

    def spy(self, hp):
        problems.extend([hp.problem] if hp.coupled else hp.axes)
        return real(self, hp)

    controller.IsMpc._solve_xy = spy
    controller.IsMpc.use_native_core = False
    try:
        mp.closed_loop(plan, P, duration_s, pushes=pushes)
    finally:
        controller.IsMpc._solve_xy = real
        controller.IsMpc.use_native_core = True
    return problems


def test_active_set_solver_is_exact_or_reports_failure():
    """The default QP-xy path: whenever the active-set solver reports a solution it is daqp's
    (another exact solver) to 1e-8 and meets every constraint; on problems with no solution it
    reports failure. The pushes make ZMP rows active, so working sets are exercised."""
    from ismpc.fmus.mpc.activeset import solve_active_set

    daqp = QpsolversBackend("daqp")
    problems = (_closed_loop_xy_problems(mp.run_flat(20), 5.0, pushes=[(3.0, (50.0, 75.0, 0.0), 0.1)])[::3]
                + _closed_loop_xy_problems(mp.turning_walk(0.3), 4.0)[::7])
    solved = with_active_rows = 0
    for prob in problems:
        ours, at_lo, at_hi = solve_active_set(prob)
        ref = daqp.solve(prob)
        if not ref.found:
            assert not ours.found
            continue
        if ours.found:
            solved += 1
            with_active_rows += bool(at_lo.any() or at_hi.any())
            np.testing.assert_allclose(ours.x, ref.x, atol=1e-8)
            r = prob.C @ ours.x
            assert np.all(r >= prob.l - 1e-9) and np.all(r <= prob.u + 1e-9)
            np.testing.assert_allclose(prob.A @ ours.x, prob.b, atol=1e-8)
    assert solved >= 0.9 * len(problems)
    assert with_active_rows >= 5


def _arrow_matrix(rng, C=70, F=4):
    """QP-xy's Hessian shape: tridiagonal over C ZMP samples, F dense footstep rows and columns."""
    n = C + F
    H = np.zeros((n, n))
    H[np.arange(C), np.arange(C)] = 2.0 + rng.uniform(0, 4, C)
    off = -rng.uniform(0, 1, C - 1)
    H[np.arange(1, C), np.arange(C - 1)] = H[np.arange(C - 1), np.arange(1, C)] = off
    W = rng.uniform(0, 1, (C, F)) * (rng.uniform(size=(C, 1)) < 0.5)
    H[:C, C:], H[C:, :C] = -W, -W.T
    H[C:, C:] = W.T @ W + np.diag(rng.uniform(1, 2e4, F))
    return H


def test_envelope_cholesky_equals_the_dense_factor_and_rejects_indefinite_matrices():
    """The active-set solver's factor (computed on each row's envelope only) is numpy's dense
    Cholesky factor, its solves invert H, for QP-xy's arrow-shaped Hessian and a dense one;
    a matrix with a negative eigenvalue is reported, not factored."""
    from ismpc.fmus.mpc.activeset import factor_hessian, factor_solve

    rng = np.random.default_rng(5)
    M = rng.normal(size=(30, 30))
    for H in (_arrow_matrix(rng), M @ M.T + np.eye(30)):
        L, first = factor_hessian(H)
        np.testing.assert_allclose(L, np.linalg.cholesky(H), atol=1e-10)
        r = rng.normal(size=(H.shape[0], 3))
        np.testing.assert_allclose(H @ factor_solve((L, first), r), r, atol=1e-9)
        np.testing.assert_allclose(H @ factor_solve((L, first), r[:, 0]), r[:, 0], atol=1e-9)
    indefinite = _arrow_matrix(rng)
    indefinite[5, 5] = -1.0
    assert factor_hessian(indefinite) is None


def test_proxqp_solves_an_equality_row_of_huge_coefficients_as_its_scaled_twin():
    # the stability row of a vertical plan far off reaches 1e21: scaled, the same constraint
    from ismpc.fmus.mpc.qp import ROW_SCALE_ABOVE, Problem, ProxQpWorkspace

    rng = np.random.default_rng(3)
    n = 12
    M = rng.normal(size=(n, n))
    H, g = M @ M.T + n * np.eye(n), rng.normal(size=n)
    row = rng.normal(size=(1, n))
    C, l, u = np.eye(n), -np.ones(n), np.ones(n)
    small = ProxQpWorkspace().solve(Problem(H, g, row, np.array([0.3]), C, l, u))
    big = ProxQpWorkspace().solve(Problem(H, g, row * 1e21, np.array([0.3e21]), C, l, u))
    assert small.found and big.found and 1e21 > ROW_SCALE_ABOVE
    np.testing.assert_allclose(big.x, small.x, atol=1e-8)
    assert abs(float((row @ big.x)[0]) - 0.3) < 1e-8


def _infeasible_problem():
    # |x_i| <= 1 and x_0 + x_1 = 5: no point satisfies both
    from ismpc.fmus.mpc.qp import Problem

    n = 6
    rng = np.random.default_rng(5)
    M = rng.normal(size=(n, n))
    row = np.zeros((1, n))
    row[0, :2] = 1.0
    return Problem(M @ M.T + n * np.eye(n), rng.normal(size=n), row, np.array([5.0]), np.eye(n),
                   -np.ones(n), np.ones(n))


@pytest.mark.parametrize("budget", [0, 1, 7, 40])
def test_a_proxqp_solve_spends_no_more_outer_iterations_than_its_budget(budget):
    # the QP-xy stage shares XY_ITERATIONS_PER_TICK over its fallback solves: each solve stops
    # within what is left, and with nothing left the problem is not tried (both implementations)
    from ismpc._native import mpc as native
    from ismpc.fmus.mpc.qp import BUDGET_SPENT, XY_ITERATIONS_PER_TICK

    p = _infeasible_problem()
    py = ProxQpWorkspace().solve(p, max_iter=budget)
    cpp = native.proxqp_solve(p.H, p.g, p.A, p.b, p.C, p.l, p.u, budget)
    for found, status, iterations in ((py.found, py.status, py.iterations),
                                      (cpp["found"], cpp["status"], cpp["iterations"])):
        assert not found
        assert iterations <= budget
        assert (status == BUDGET_SPENT) == (budget == 0)
    assert 0 < budget or (py.iterations == 0 and cpp["iterations"] == 0)
    assert XY_ITERATIONS_PER_TICK == 2 * 200   # two full solves of the QP-xy workspace


def test_a_feasible_solve_within_its_budget_is_the_unbounded_solution():
    from ismpc._native import mpc as native
    from ismpc.fmus.mpc.qp import Problem

    p = _infeasible_problem()
    p = Problem(p.H, p.g, p.A, np.array([0.5]), p.C, p.l, p.u)   # now feasible
    free = ProxQpWorkspace().solve(p)
    bounded = ProxQpWorkspace().solve(p, max_iter=free.iterations)
    cpp = native.proxqp_solve(p.H, p.g, p.A, p.b, p.C, p.l, p.u, free.iterations)
    assert free.found and bounded.found and cpp["found"] and 0 < free.iterations <= 400
    np.testing.assert_allclose(bounded.x, free.x, atol=1e-12)
    np.testing.assert_allclose(cpp["x"], free.x, atol=1e-7)
    assert abs(free.x[0] + free.x[1] - 0.5) < 1e-8

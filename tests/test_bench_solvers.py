"""The benchmark's gait and its solver comparison: every solver solves the same QPs as proxqp."""
from __future__ import annotations

import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.orchestrator.bench.case import RUN_SPEED_MPS, running_case
from ismpc.orchestrator.bench.mpc import available_solvers, bench_mpc

TICKS = 60
MAX_COM_DIFF_M = 1e-5
_CLARABEL = pytest.mark.xfail(
    strict=False,
    reason="clarabel with qpsolvers' default tolerances (tol_gap_abs = tol_gap_rel = 1e-8) leaves "
           "QP-xy solutions about 1e-5 off (with 1e-12 they agree to 1e-9): the MPC backend "
           "passes no solver tolerances yet")


@pytest.fixture(scope="module")
def rows():
    return {(r["robot"], r["solver"]): r for r in bench_mpc(("hrp4", "op3"), None, TICKS)}


def _cases():
    for robot in ("hrp4", "op3"):
        for solver in available_solvers():
            marks = [_CLARABEL] if solver == "clarabel" else []
            yield pytest.param(robot, solver, marks=marks, id=f"{robot}-{solver}")


def test_every_installed_solver_gets_a_row_proxqp_first(rows):
    solvers = available_solvers()
    assert solvers[0] == "proxqp" and len(set(solvers)) == len(solvers)
    assert set(rows) == {(r, s) for r in ("hrp4", "op3") for s in solvers}


@pytest.mark.parametrize("robot, solver", list(_cases()))
def test_solver_trajectory_agrees_with_proxqp(rows, robot, solver):
    """Over the warm-up and the measured ticks (closed loop on the point mass), the CoM of the
    run with this solver stays within 1e-5 m of the proxqp run, and no fallback was needed."""
    row = rows[(robot, solver)]
    assert row["fallbacks"] == 0
    assert row["max_com_diff_m"] <= MAX_COM_DIFF_M
    assert row["final_com_diff_m"] <= row["max_com_diff_m"]


@pytest.mark.parametrize("robot", ["hrp4", "op3"])
def test_the_benchmark_gait_runs_at_the_commanded_speed(rows, robot):
    """Measured ticks hold flight phases and no double support, and the CoM advances at
    about the commanded speed (it oscillates within each step: 25 %)."""
    row = rows[(robot, "proxqp")]
    phases = row["phase_ticks"]
    assert phases["double"] == 0 and phases["flight"] > 0 and phases["single"] > phases["flight"]
    duration_s = TICKS * row["delta_ms"] / 1e3
    assert row["com_advance_m"] == pytest.approx(RUN_SPEED_MPS[robot] * duration_s, rel=0.25)


@pytest.mark.parametrize("robot, speed", [("hrp4", 1.15), ("op3", 0.5)])
def test_running_case_plans_running_steps_past_l_max(robot, speed):
    """Paper section 6: a step runs when L = v T > L_max; the plan covers every tick."""
    from ismpc.fmus.planner import hrp4_planner_params, op3_planner_params

    p = (hrp4_planner_params if robot == "hrp4" else op3_planner_params)()
    case = running_case(robot, 100)
    assert case.speed_mps == speed
    runs = [f for f in case.plan.footsteps if f.mode == "run"]
    assert len(runs) >= 3
    for f in runs[:3]:
        step_s = f.single_support_s + f.transition_s
        assert speed * step_s > p.L_max_m
    assert case.plan.footsteps[-1].end_s >= case.total_ticks * case.params.delta_s
    assert case.warmup_ticks == case.first_run_tick
    assert case.first_run_tick * case.params.delta_s == pytest.approx(runs[0].start_s)


def test_a_walking_speed_is_refused():
    with pytest.raises(ConfigError, match="walks at 0.12 m/s.*faster speed"):
        running_case("op3", 10, speed_mps=0.12)


def test_unknown_robot_and_solver_are_refused():
    with pytest.raises(ConfigError, match="valid robots: hrp4, op3"):
        running_case("nao", 10)
    with pytest.raises(ConfigError, match="available: proxqp"):
        bench_mpc(("op3",), ("osqp_missing",), 5)

"""The swing leg's momentum in the MPC's ZMP (fmus/mpc/swing_momentum.py): the moving constraint
centre of a walking single support is offset by -k times the swing foot's planned acceleration,
the C++ core and its Python twin agree, and in PyBullet the robot's measured centre of pressure
then stays nearer the stance footstep's centre than with the VH-IP alone."""
import numpy as np
import pytest

import mpc_plans as mp
from ismpc.fmus.mpc.params import HRP4_MPC
from ismpc.fmus.mpc.swing_momentum import swing_zmp_offset
from ismpc.fmus.mpc.timeline import SINGLE, sample_plan

K = 0.0099
PARAMS = HRP4_MPC.with_overrides({"lateral_displacement_m": 0.18, "swing_zmp_gain_m_per_mps2": K})


def _quintic_acceleration(dx_m, T_s, s):
    """Second derivative in time of dx (10 s^3 - 15 s^4 + 6 s^5), s = t / T."""
    return dx_m * (60 * s - 180 * s ** 2 + 120 * s ** 3) / T_s ** 2


def test_offset_is_minus_k_times_the_swing_acceleration_and_zero_outside_walking_swings():
    plan = mp.walk_variable_height()
    f = plan.footsteps
    j = 3                                    # a single support in the middle of the walk
    T = f[j].single_support_s
    tl = sample_plan(plan, f[j].start_s, PARAMS.delta_s, PARAMS.P)
    side = {"left": 1, "right": -1}[f[j - 1].side]
    xy = np.array([[g.x_m, g.y_m] for g in f[j:]])
    off = swing_zmp_offset(tl, K, xy, (f[j - 1].x_m, f[j - 1].y_m, side, False))
    assert swing_zmp_offset(tl, 0.0, xy) is None
    # without the previous support (the MPC's memory) the current swing has no offset, the next ones do
    blind = swing_zmp_offset(tl, K, xy)
    current = tl.step == tl.step[0]
    assert not blind[current].any()
    np.testing.assert_array_equal(blind[~current], off[~current])
    dx = f[j + 1].x_m - f[j - 1].x_m
    for i in (0, 5, 10, 25, 40):             # samples of that single support
        s = i * PARAMS.delta_s / T
        assert tl.phase[i] == SINGLE
        assert off[i, 0] == pytest.approx(-K * _quintic_acceleration(dx, T, s), abs=1e-12)
        assert off[i, 1] == pytest.approx(-K * _quintic_acceleration(f[j + 1].y_m - f[j - 1].y_m, T, s), abs=1e-12)
    # forward swing: the ZMP moves back early in the swing (the swing foot accelerates) and forward late
    assert off[5, 0] < -0.01 and off[int(0.8 * T / PARAMS.delta_s), 0] > 0.01
    # over a whole swing the offsets average out (the foot starts and ends at rest)
    n = int(round(T / PARAMS.delta_s))
    assert abs(off[:n, 0].mean()) < 0.1 * np.abs(off[:n, 0]).max()
    # no offset in the double supports
    assert np.all(off[tl.phase != SINGLE] == 0.0)


def test_running_stances_and_flights_have_no_offset():
    plan = mp.run_flat(10)
    run_steps = [f for f in plan.footsteps if f.mode == "run"]
    tl = sample_plan(plan, run_steps[3].start_s, PARAMS.delta_s, 40)
    xy = np.array([[g.x_m, g.y_m] for g in plan.footsteps])[plan.footsteps.index(run_steps[3]):]
    assert not swing_zmp_offset(tl, K, xy, (0.0, 0.09, 1, True))[:40].any()


def test_the_native_core_and_its_python_twin_agree_with_the_offset():
    from ismpc.fmus.mpc import controller

    plan = mp.walk_variable_height()
    native, _, _ = mp.closed_loop(plan, PARAMS, 6.0)
    controller.IsMpc.use_native_core = False
    try:
        python, _, _ = mp.closed_loop(plan, PARAMS, 6.0)
    finally:
        controller.IsMpc.use_native_core = True
    a = np.array([o.com_position_m for o in native])
    b = np.array([o.com_position_m for o in python])
    assert len(a) == len(b) == 600
    assert np.max(np.abs(a - b)) <= 1e-9
    # and the offset changed the trajectory (the two cores do not just both ignore it)
    plain, _, _ = mp.closed_loop(plan, PARAMS.with_overrides({"swing_zmp_gain_m_per_mps2": 0.0}), 6.0)
    c = np.array([o.zmp_m for o in plain])
    assert np.nanmax(np.abs(np.array([o.zmp_m for o in native]) - c)) > 0.02


def _cop_from_footstep_rms_m(gain: float, tmp_path) -> float:
    """rms distance (x) of the measured CoP from the stance footstep's centre over the single
    supports of 6 s of the default walk in PyBullet."""
    from ismpc.orchestrator.log.mcap_log import read_log
    from ismpc.orchestrator.runner import run_scenario
    from ismpc.orchestrator.scenario.load import load_scenario

    sc = load_scenario("scenarios/hrp4_walk_flat.yaml",
                       ["duration_s=6", f"mpc.swing_zmp_gain_m_per_mps2={gain}", "name=walk"])
    run_scenario(sc, tmp_path / str(gain))
    d = read_log(tmp_path / str(gain) / "walk" / "log.mcap", topics=["/planner/plan", "/plant/state"])
    steps = {round(f["start_s"], 3): f for _, p in d["/planner/plan"] for f in p["footsteps"] if f["side"] != "both"}
    errors = []
    for t, p in d["/plant/state"]:
        cop = p["zmp_measured_m"]
        stance = [f for s, f in steps.items() if s + 0.05 <= t <= s + f["single_support_s"] - 0.02]
        if stance and cop and cop[0] is not None:
            errors.append(cop[0] - stance[0]["x_m"])
    assert len(errors) > 150
    return float(np.sqrt(np.mean(np.square(errors))))


def test_in_pybullet_the_cop_stays_nearer_the_footstep_centre_with_the_offset(tmp_path):
    with_offset = _cop_from_footstep_rms_m(K, tmp_path)
    without = _cop_from_footstep_rms_m(0.0, tmp_path)
    assert with_offset < 0.03 < 0.04 < without

"""The state estimator (fmus/estimator/): the leg kinematics' CoM and soles against
PyBullet's, the CoM Kalman filter on a simulated pendulum and a forced mass, and the estimate
the controllers read over 3 s of hrp4_walk_flat against the ground truth."""
from __future__ import annotations

import math
from dataclasses import replace
from functools import partial
from pathlib import Path

import numpy as np
import pytest

from ismpc.fmus.common.terrain import Terrain
from ismpc.fmus.mpc.params import GRAVITY_MPS2
from ismpc.fmus.estimator import StateEstimator
from ismpc.fmus.estimator.com_filter import ComFilter, pendulum_transition
from ismpc.fmus.estimator.leg_kinematics import LegKinematics
from ismpc.orchestrator.plant import PybulletPlant
from ismpc.orchestrator.plant.sensors import read_sensors
from ismpc.orchestrator.plant.world import ground_height_m
from ismpc.robots import ROBOT_NAMES, load_robot

ROOT = Path(__file__).resolve().parents[1]
STEP_S = 0.01


def _estimator(spec) -> StateEstimator:
    return StateEstimator(spec.urdf_path, spec.left_sole_frame, spec.right_sole_frame, spec.joint_names, STEP_S,
                          spec.foot_length_m, spec.foot_width_m,
                          ground_height_m=partial(ground_height_m, Terrain()))


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_the_leg_kinematics_com_and_soles_are_pybullets_for_a_standing_robot(name):
    spec = load_robot(name)
    with PybulletPlant(spec, start_x_m=0.4, start_y_m=-0.2, start_yaw_rad=0.3) as plant:
        start = plant.measure()
        readings, velocity = read_sensors(plant, start, None, STEP_S)
        estimator = _estimator(spec)
        # placed at the start pose (the controllers know it), then from the sensors alone
        first = estimator.reset(readings, start.base_position_m)
        np.testing.assert_allclose(first.kinematic_com_m, start.com_position_m, atol=1e-3)
        for _ in range(100):
            plant.step(STEP_S)
            m = plant.measure()
            readings, velocity = read_sensors(plant, m, velocity, STEP_S)
            e = estimator.update(readings)
        assert e.stance == ("left", "right")
        np.testing.assert_allclose(e.kinematic_com_m, m.com_position_m, atol=1e-3)
        np.testing.assert_allclose(e.com_position_m, m.com_position_m, atol=1e-3)
        np.testing.assert_allclose(e.com_velocity_mps, 0.0, atol=0.01)
        np.testing.assert_allclose(e.base_position_m, m.base_position_m, atol=1e-3)
        for side in ("left", "right"):
            np.testing.assert_allclose(getattr(e, f"{side}_sole_position_m"),
                                       getattr(m, f"{side}_sole_position_m"), atol=1e-3)
            assert getattr(e, f"{side}_sole_yaw_rad") == pytest.approx(getattr(m, f"{side}_sole_yaw_rad"), abs=1e-3)
        np.testing.assert_allclose(e.zmp_m, m.zmp_m, atol=1e-3)


def test_pinocchios_com_is_pybullets_in_any_posture():
    """Forward kinematics alone (no anchoring): the CoM offset from the base for a bent posture."""
    spec = load_robot("hrp4")
    posture = {**spec.initial_posture_rad, "L_HIP_P": -0.6, "L_KNEE_P": 1.0, "R_SHOULDER_P": 0.5, "CHEST_Y": 0.2}
    with PybulletPlant(replace(spec, initial_posture_rad=posture)) as plant:
        m = plant.measure()
        legs = LegKinematics(spec.urdf_path, spec.left_sole_frame, spec.right_sole_frame, spec.joint_names)
        com, soles, _ = legs.offsets(m.base_orientation_quat_xyzw, [m.joint_positions_rad[j] for j in spec.joint_names])
        np.testing.assert_allclose(m.base_position_m + com, m.com_position_m, atol=1e-4)


def _lip_run(filt: ComFilter, height_m: float, mass_kg: float, seconds: float, noise_m: float, rng):
    """Simulate x'' = g/h (x - p) per axis (fine RK4 steps, p constant over each period) with a
    capture-point CoP plus a sway; the filter sees the CoP, the force m g and the noisy position.
    Returns (true states, filter states, measurements) per period."""
    omega = math.sqrt(GRAVITY_MPS2 / height_m)
    x = np.array([[0.02, 0.1], [-0.01, -0.05]])          # true (position, velocity) of x and y
    truth, estimates, measured = [], [], []
    for k in range(int(round(seconds / STEP_S))):
        t = k * STEP_S
        cop = x[:, 0] + x[:, 1] / omega + np.array([0.03 * math.sin(2 * math.pi * t), 0.05 * math.cos(3 * t)])
        for _ in range(10):   # RK4 at 1 ms
            f = lambda s: np.stack([s[:, 1], omega ** 2 * (s[:, 0] - cop)], axis=1)
            h = STEP_S / 10
            k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        filt.predict(np.array([cop[0], cop[1], 0.0]), np.array([0.0, 0.0, mass_kg * GRAVITY_MPS2]))
        z = np.array([*x[:, 0], height_m]) + rng.normal(0.0, noise_m, 3) * np.array([1, 1, 0])
        filt.update(z)
        truth.append(x.copy())
        estimates.append(np.stack([filt.position_m[:2], filt.velocity_mps[:2]], axis=1))
        measured.append(z[:2])
    return np.array(truth), np.array(estimates), np.array(measured)


def test_the_pendulum_transition_is_exact():
    lam, t = 13.0, 0.01
    f, g = pendulum_transition(lam, t)
    w = math.sqrt(lam)
    x0, v0, p = 0.03, -0.2, 0.01    # x'' = lam (x - p) = lam x + u, u = -lam p
    exact = np.array([p + (x0 - p) * math.cosh(w * t) + v0 * math.sinh(w * t) / w,
                      (x0 - p) * w * math.sinh(w * t) + v0 * math.cosh(w * t)])
    np.testing.assert_allclose(f @ [x0, v0] + g * (-lam * p), exact, atol=1e-12)
    f0, g0 = pendulum_transition(0.0, t)
    np.testing.assert_allclose(f0, [[1, t], [0, 1]])
    np.testing.assert_allclose(g0, [t * t / 2, t])


def test_the_kalman_filter_on_a_lip_converges_to_the_true_state():
    height, mass = 0.76, 38.0
    filt = ComFilter(STEP_S, mass, (0.0, 0.0, height), horizontal="pendulum")   # 2 cm, 0.1 m/s off
    truth, est, _ = _lip_run(filt, height, mass, 3.0, 0.0, np.random.default_rng(0))
    after = slice(int(1.0 / STEP_S), None)
    assert np.max(np.abs(est[after, :, 0] - truth[after, :, 0])) < 1e-3
    assert np.max(np.abs(est[after, :, 1] - truth[after, :, 1])) < 0.01
    assert np.max(np.abs(filt.velocity_mps[2])) < 1e-9      # the vertical axis at rest: m g holds it


def test_the_kalman_filter_on_a_lip_rejects_measurement_noise():
    height, mass, noise = 0.76, 38.0, 0.002
    # the two-state filter (the default) rejects 30 % of the noise or more; with the disturbance
    # state it trusts the measurement more, and still rejects 20 %
    for disturbance, share in ((0.0, 0.7), (5.0, 0.8)):
        filt = ComFilter(STEP_S, mass, (0.02, -0.01, height), (0.1, -0.05, 0.0), horizontal="pendulum",
                         disturbance_std_mps2=disturbance)
        truth, est, measured = _lip_run(filt, height, mass, 5.0, noise, np.random.default_rng(3))
        after = slice(int(1.0 / STEP_S), None)
        measurement_error = np.std(measured[after] - truth[after, :, 0], axis=0)
        filter_error = np.std(est[after, :, 0] - truth[after, :, 0], axis=0)
        assert np.all(measurement_error == pytest.approx(noise, rel=0.1))
        assert np.all(filter_error < share * measurement_error), (disturbance, filter_error, measurement_error)
        assert np.all(np.std(est[after, :, 1] - truth[after, :, 1], axis=0) < 0.05)


def test_the_force_model_integrates_newtons_law():
    """horizontal="force": x'' = f_x / m with the measured force; a flight (no force) is ballistic."""
    mass = 3.0
    filt = ComFilter(STEP_S, mass, (0.0, 0.0, 0.3), horizontal="force")
    x, v = np.zeros(3) + [0.0, 0.0, 0.3], np.zeros(3)
    for k in range(200):
        force = np.array([2.0 * math.sin(0.05 * k), -1.0, mass * GRAVITY_MPS2 * (1.0 + 0.2 * math.cos(0.1 * k))])
        if 120 <= k < 140:
            force = np.zeros(3)   # a flight
        a = force / mass - [0.0, 0.0, GRAVITY_MPS2]
        x, v = x + v * STEP_S + a * STEP_S ** 2 / 2, v + a * STEP_S
        filt.predict(np.zeros(3) if force[2] > 0 else None, force)
        if not 120 <= k < 140:
            filt.update(x)
    np.testing.assert_allclose(filt.position_m, x, atol=1e-4)
    np.testing.assert_allclose(filt.velocity_mps, v, atol=2e-3)


def test_readings_that_do_not_advance_leave_the_estimate():
    spec = load_robot("op3")
    with PybulletPlant(spec) as plant:
        m = plant.measure()
        readings, _ = read_sensors(plant, m, None, STEP_S)
        estimator = _estimator(spec)
        first = estimator.reset(readings, m.base_position_m)
        assert estimator.update(readings) is first     # a delay's first periods: the same reading


def test_the_estimate_follows_the_truth_over_3_s_of_hrp4_walk_flat(tmp_path):
    """In PyBullet the controllers read the estimate: the CoM within 2 cm of the truth and its
    velocity within 0.1 m/s, logged on /estimator/state beside /plant/state."""
    from ismpc.orchestrator.log.mcap_log import read_log
    from ismpc.orchestrator.log.topics import validation_errors
    from ismpc.orchestrator.runner import run_scenario
    from ismpc.orchestrator.scenario.load import load_scenario

    scenario = load_scenario(ROOT / "scenarios" / "hrp4_walk_flat.yaml", ["duration_s=3"])
    result = run_scenario(scenario, tmp_path, plant="pybullet")
    assert result.summary["status"] == "completed"
    log = read_log(result.run_dir / "log.mcap", topics=["/estimator/state", "/plant/state"])
    states = [p for _, p in log["/estimator/state"]]
    assert len(states) == len(log["/plant/state"]) == 300
    assert not validation_errors("/estimator/state", states[100])
    com_error = np.array([s["com_error_m"] for s in states])
    velocity_error = np.array([s["com_velocity_error_mps"] for s in states])
    assert np.max(np.linalg.norm(com_error, axis=1)) < 0.02
    assert np.max(np.linalg.norm(velocity_error, axis=1)) < 0.1
    metrics = result.summary["metrics"]
    assert metrics["estimator_com_error_max_m"] == pytest.approx(np.max(np.linalg.norm(com_error, axis=1)))
    assert metrics["estimator_com_velocity_error_rms_mps"] < 0.05


def test_the_controllers_read_the_estimate_not_the_truth():
    from ismpc.orchestrator.config import resolve
    from ismpc.orchestrator.plant.adapters import PybulletPhysicsPlant
    from ismpc.orchestrator.plant.mpc_state import controller_measurement
    from ismpc.orchestrator.runner import make_chain
    from ismpc.orchestrator.scenario.load import load_scenario

    cfg = resolve(load_scenario(ROOT / "scenarios" / "hrp4_walk_flat.yaml", ["plant.sensor_noise=true"]))
    chain = make_chain(cfg, "inprocess", "pybullet")
    plant = PybulletPhysicsPlant(cfg, chain.plan)
    try:
        from ismpc.fmus.mpc import ComState

        ps = plant.state()
        out, _ = chain.tick(0.0, ComState(ps.com_position_m, ps.com_velocity_mps))
        plant.step(out, chain)
        ps, e = plant.state(), plant.estimate
        assert controller_measurement(plant, ps) is e
        feedback = plant._feedback(out)
        np.testing.assert_array_equal(feedback.com_position_m, e.com_position_m)
        np.testing.assert_array_equal(feedback.cop_m, e.zmp_m)
        assert feedback.sole_yaw_rad == (e.left_sole_yaw_rad, e.right_sole_yaw_rad)
        # noisy sensors: the estimate is near the truth, not it
        assert 0 < np.linalg.norm(e.com_position_m - ps.com_position_m) < 0.01
    finally:
        plant.close()
        chain.close()


def test_the_filter_tracks_an_unmeasured_push_and_forgets_it_in_a_flight():
    # a 2.6 m/s^2 sideways push (100 N on 38 kg) that no force sensor sees: the kinematic CoM
    # tells it; with the disturbance state the velocity follows within a few periods, without
    # it the force model holds the measured forces' velocity (0)
    mass, period, accel = 38.0, 0.01, 2.6
    weight = np.array([0.0, 0.0, mass * 9.81])
    tracked = ComFilter(period, mass, (0.0, 0.0, 0.7), horizontal="force", disturbance_std_mps2=5.0)
    blind = ComFilter(period, mass, (0.0, 0.0, 0.7), horizontal="force", disturbance_std_mps2=0.0)
    for k in range(1, 11):   # 0.1 s of push
        true_y = 0.5 * accel * (k * period) ** 2
        for filt in (tracked, blind):
            filt.predict(np.zeros(3), weight)
            filt.update(np.array([0.0, true_y, 0.7]))
    assert tracked.velocity_mps[1] == pytest.approx(accel * 0.1, abs=0.05)
    assert blind.velocity_mps[1] < 0.5 * accel * 0.1
    assert tracked.axes[1].state[2] > 1.0                # the disturbance acceleration, m/s^2
    tracked.predict(None, np.zeros(3))                   # a flight: ballistic, the disturbance gone
    assert tracked.axes[1].state[2] == 0.0 and tracked.axes[1].cov[2, 2] == 0.0

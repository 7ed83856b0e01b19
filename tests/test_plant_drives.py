"""The plant's drives hold in PyBullet: a joint driven against its limits never exceeds its
no-load speed, and the torque it delivers while driving stays under the motor line
tau_s (1 - |w| / w_0) (so its power under tau_s w_0 / 4)."""
import math

import numpy as np
import pytest

from ismpc.orchestrator.plant.actuators import Actuators, actuators_from_spec
from ismpc.orchestrator.plant.plant import PybulletPlant
from ismpc.orchestrator.plant.measurement import PeriodContacts
from ismpc.orchestrator.plant.stats import PlantStats
from ismpc.robots import load_robot


def _drives(stall, speed, friction=0.0):
    one = np.ones(1)
    return Actuators(("j",), stall * one, speed * one, 0.0 * one, friction * one, 0.0 * one)


def test_the_motor_line_bounds_driving_torque_and_leaves_braking_at_stall():
    d = _drives(100.0, 10.0, friction=2.0)
    w = np.array([0.0, 5.0, 10.0, 12.0, -5.0])
    driving = d.force_limits_Nm(w, np.sign(w) + (w == 0))          # torque along the velocity
    assert driving == pytest.approx([98.0, 48.0, 1e-3, 1e-3, 48.0])
    braking = d.force_limits_Nm(w, -np.sign(w))
    assert braking[1:] == pytest.approx([98.0, 98.0, 98.0, 98.0])
    assert d.peak_power_W()[0] == pytest.approx(250.0)              # 100 N m x 10 rad/s / 4


def test_joint_patterns_pick_the_figures_and_bad_figures_are_refused():
    table = {"default": {"no_load_speed_radps": 8.9, "damping_Nmsprad": 0.5, "friction_Nm": 1.0,
                         "rotor_inertia_kgm2": 0.05},
             "joints": {"*_KNEE_P": {"no_load_speed_radps": 14.7}}}
    d = actuators_from_spec(table, ("L_KNEE_P", "NECK_Y"), np.array([243.0, 20.0]), "x.yaml")
    assert list(d.no_load_speed_radps) == [14.7, 8.9] and list(d.stall_torque_Nm) == [243.0, 20.0]
    table["joints"]["NECK_*"] = {"no_load_speed_radps": 0.0}
    with pytest.raises(Exception, match="no_load_speed_radps of \\['NECK_Y'\\] must be > 0"):
        actuators_from_spec(table, ("L_KNEE_P", "NECK_Y"), np.array([243.0, 20.0]), "x.yaml")


@pytest.mark.parametrize("robot, joint", [("hrp4", "R_ELBOW_P"), ("hrp4", "R_SHOULDER_P"), ("op3", "r_el")])
def test_a_joint_driven_against_its_limits_keeps_its_speed_and_torque_speed_bounds(robot, joint):
    spec = load_robot(robot)
    with PybulletPlant(spec) as plant:
        body, c = plant.body, plant.client
        k = spec.joint_names.index(joint)
        drives = body.actuators
        w0, tau_s, friction = (float(a[k]) for a in (drives.no_load_speed_radps, drives.stall_torque_Nm,
                                                     drives.friction_Nm))
        q0 = plant.measure().joint_positions_rad[joint]
        lo, hi = c.getJointInfo(body.body_id, body.joint_index[joint])[8:10]
        target = lo if q0 - lo > hi - q0 else hi            # the far end of its range, at once
        speeds, excess, power = [], [], []
        w_prev = tau_prev = 0.0
        for i in range(400):
            plant.step(0.001, {joint: target} if i == 0 else None)
            _, w, _, tau = c.getJointState(body.body_id, body.joint_index[joint])
            speeds.append(abs(w))
            if w_prev * tau_prev >= 0:   # driving when the step began: under the line at that speed
                excess.append(abs(tau) - max(tau_s * max(0.0, 1.0 - abs(w_prev) / w0) - friction, 1e-3))
            if w * tau > 0:
                power.append(w * tau)
            w_prev, tau_prev = w, tau
        peak = max(speeds)
        assert peak <= w0 * (1 + 1e-6)
        assert peak > 0.5 * w0           # it did run into its speed range, not sit still
        assert max(excess) <= 1e-6 * tau_s
        # power under the line's peak tau_s w0 / 4, but for the speed change within one step
        assert max(power) <= tau_s * w0 / 4 * 1.1
        ratio = plant.stats.metrics()["peak_joint_speed_ratio"]
        assert ratio == pytest.approx(peak / w0, rel=1e-6) or ratio > peak / w0


def test_stats_count_zero_force_support_and_average_the_force_over_a_period():
    stats, period = PlantStats(("a",), None, np.array([1.0])), PeriodContacts()
    for f in (100.0, 0.0, 300.0, 0.0):
        stats.contact(f, 0.0, (True, False))
        period.add(f, 0.0, np.array([f * 0.1, 0.0, 0.0]))
    stats.contact(0.0, 0.0, (False, False))                # a flight: not counted
    period.add(0.0, 0.0, np.zeros(3))
    for f in (0.0, 500.0, 600.0, 700.0):                    # a running stance: 1 of 4 without force
        stats.contact(0.0, f, (False, True), running=True)
    assert sum(period.means()[:2]) == pytest.approx(80.0)   # (100 + 300) / 5 steps
    assert period.means()[2] == pytest.approx([0.1, 0.0, 0.0])   # the CoP of the period
    assert stats.metrics()["zero_force_support_fraction"] == pytest.approx(3 / 8)
    assert stats.metrics()["zero_force_walking_support_fraction"] == pytest.approx(0.5)
    assert stats.metrics()["zero_force_running_support_fraction"] == pytest.approx(0.25)
    stats.joint(np.array([2.0]), np.array([-3.0]))         # braking: no driving power
    assert stats.metrics()["peak_joint_power_W"] == 0.0
    stats.joint(np.array([2.0]), np.array([3.0]))
    assert stats.metrics()["peak_joint_power_W"] == 6.0 and stats.metrics()["peak_joint_power_joint"] == "a"
    assert stats.metrics()["peak_joint_speed_ratio"] == 0.0   # no drives: no speed limit to compare


def test_rotor_inertia_is_added_about_the_joint_axis():
    spec = load_robot("hrp4")
    with PybulletPlant(spec) as plant:
        body, c = plant.body, plant.client
        k = spec.joint_names.index("R_KNEE_P")
        inertia = c.getDynamicsInfo(body.body_id, body.joint_index["R_KNEE_P"])[2]
        axis = np.array(c.getJointInfo(body.body_id, body.joint_index["R_KNEE_P"])[13])
        assert list(axis) == [0.0, 1.0, 0.0]
        from ismpc.robots.spec import urdf_mass_and_joints  # noqa: F401  (the URDF is the reference)
        import xml.etree.ElementTree as ET
        link = next(j.find("child").get("link") for j in ET.parse(spec.urdf_path).getroot().iter("joint")
                    if j.get("name") == "R_KNEE_P")
        urdf = next(l for l in ET.parse(spec.urdf_path).getroot().iter("link") if l.get("name") == link)
        iyy = float(urdf.find("inertial/inertia").get("iyy"))
        assert inertia[1] == pytest.approx(iyy + body.actuators.rotor_inertia_kgm2[k])
        assert inertia[0] == pytest.approx(float(urdf.find("inertial/inertia").get("ixx")))
        assert math.isclose(c.getDynamicsInfo(body.body_id, body.joint_index["R_KNEE_P"])[0],
                            float(urdf.find("inertial/mass").get("value")))


def test_the_run_metrics_are_those_of_the_logged_signals(tmp_path):
    """grf_tracking_rms_N is the RMS of the period-averaged normal force (as logged on
    /plant/state, one period after the MPC tick) minus the MPC's f_z (/mpc/output); the peak
    joint figures are in every physics run's summary."""
    import json

    from mcap.reader import make_reader

    from ismpc.orchestrator.runner import run_scenario
    from ismpc.orchestrator.scenario.default import DEFAULT_SCENARIO_YAML
    from ismpc.orchestrator.scenario.load import parse_scenario

    sc = parse_scenario(DEFAULT_SCENARIO_YAML, "<default>", ["duration_s=1.5", "name=grf"])
    result = run_scenario(sc, tmp_path, plant="pybullet", controllers="inprocess")
    m = result.summary["metrics"]
    forces, fz = [], []
    with open(result.run_dir / "log.mcap", "rb") as f:
        for _, channel, message in make_reader(f).iter_messages(topics=["/plant/state", "/mpc/output"]):
            data = json.loads(message.data)
            if channel.topic == "/plant/state":
                forces.append(data["left_force_N"] + data["right_force_N"])
            else:
                fz.append(data["f_z_N"])
    error = np.array(forces[-len(fz):]) - np.array(fz)
    assert m["grf_tracking_rms_N"] == pytest.approx(float(np.sqrt(np.mean(error ** 2))), rel=1e-9)
    # standing and the first weight shift: the averaged force carries the robot's weight
    weight_N = load_robot("hrp4").mass_kg * 9.81
    assert np.mean(forces[-50:]) == pytest.approx(weight_N, rel=0.05)
    assert 0 < m["peak_joint_speed_ratio"] < 1 and m["peak_joint_speed_joint"] in load_robot("hrp4").joint_names
    assert 0 < m["peak_joint_torque_ratio"] <= 1 and m["peak_joint_power_W"] > 0
    assert m["zero_force_support_fraction"] < 0.05

"""The kinematic controller's C++ core (KinematicController.use_native_core) against controller.py:
driven by the same inputs over whole scenario runs (the MPC on its own model plant, in process),
both give the same joint targets and velocities, sole targets and flags to 1e-9.

The Python controller solves its IK on the C++ WholeBodyIk too (WholeBodyIk.use_native_core,
equal to ik.py's within 1e-9, 1e-7 with the joint-limit box active: tests/test_kinematics_native_ik.py),
so that what is compared is the controller around it. The model plant has no sensors: the
feedback both controllers get is made from the MPC's CoM and ZMP and the Python controller's
last output, perturbed by known signals, so that the running stabiliser, the heading correction
and the flight attitude feedback act."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ismpc.fmus.kinematics.attitude import base_pitch_rad
from ismpc.fmus.kinematics.controller import KinematicController, PhaseInfo
from ismpc.fmus.kinematics.stabiliser import SupportFeedback
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.fmus.mpc import ComState
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.plant.adapters import adapted_next_footstep, initial_feet, make_plant
from ismpc.orchestrator.scenario.load import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
TOLERANCE = 1e-9
NAN2 = (math.nan, math.nan)


def _feedback(t_s: float, out, delta_s: float, last) -> SupportFeedback:
    """A plant's measurement at t_s made of the MPC's values and the last output, perturbed."""
    zmp = np.asarray(out.zmp_m, dtype=float)
    com_ref = out.com_position_m - delta_s * out.com_velocity_mps
    soles = (last.left_sole, last.right_sole)
    grounded = (last.left_on_ground, last.right_on_ground)
    yaw = tuple(p.yaw_rad + 0.03 * math.sin(2.0 * t_s + i) if g else math.nan
                for i, (p, g) in enumerate(zip(soles, grounded)))
    position = tuple((p.x_m + 0.004 * math.sin(3.0 * t_s), p.y_m - 0.003 * math.cos(t_s)) if g else NAN2
                     for p, g in zip(soles, grounded))
    return SupportFeedback(com_ref + np.array([0.006 * math.sin(1.3 * t_s), 0.004 * math.cos(0.7 * t_s), 0.0]),
                           zmp + np.array([0.01 * math.sin(4.0 * t_s), 0.006 * math.cos(5.0 * t_s), 0.0]), zmp,
                           com_ref, yaw, position, base_pitch_rad(last.q[3:7]) + 0.05 * math.sin(6.0 * t_s))


def _controllers(cfg, python_ik_native: bool, **kwargs):
    """(Python controller, native controller) of the run's robot and terrain."""
    out = []
    for native in (False, True):
        ctrl = KinematicController.from_robot(cfg.robot, cfg.swing_height_m, cfg.mpc.delta_s,
                                              terrain=cfg.scenario.terrain, **kwargs)
        ctrl.ik.use_native_core = python_ik_native
        ctrl.use_native_core = native
        out.append(ctrl)
    return out


def _differences(a, b) -> dict[str, float]:
    """Largest absolute differences between two ControllerOutputs, by what they hold."""
    same_flags = (a.left_on_ground == b.left_on_ground and a.right_on_ground == b.right_on_ground
                  and a.phase_agrees == b.phase_agrees and a.ik_iterations == b.ik_iterations)
    return {
        "q": float(np.max(np.abs(a.q - b.q))), "v": float(np.max(np.abs(a.v - b.v))),
        "soles": float(np.max(np.abs(np.r_[a.left_sole.as_array(), a.right_sole.as_array()]
                                     - np.r_[b.left_sole.as_array(), b.right_sole.as_array()]))),
        "errors": max(abs(getattr(a.errors, n) - getattr(b.errors, n)) for n in ("com_m", "left_sole_m", "right_sole_m")),
        "flags": 0.0 if same_flags else 1.0,
    }


def compare_run(path: Path, until_s: float | None = None, flight_attitude_gain: float = 0.5,
                timing: dict | None = None, python_ik_native: bool = True) -> tuple[dict[str, float], dict]:
    """(largest differences over the run, _note_features' record) of the Python and the native
    controller on the scenario's MPC trajectory (model plant); timing, if given, collects their
    step times (s). python_ik_native: the Python controller's IK runs on the C++ core."""
    import time

    cfg = resolve(load_scenario(path), False)
    chain = InProcessChain(cfg)
    plant = make_plant("model", cfg, chain.plan)
    py, cpp = _controllers(cfg, python_ik_native, flight_attitude_gain=flight_attitude_gain)
    f0 = chain.plan.footsteps[0]
    feet = initial_feet(chain.plan, cfg.planner.foot_distance_m)
    com0 = np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m])
    outs = [c.reset(left_sole=feet["left"], right_sole=feet["right"], com_position_m=com0) for c in (py, cpp)]
    worst = _differences(*outs)
    delta = cfg.mpc.delta_s
    ticks = int(round((cfg.scenario.duration_s if until_s is None else until_s) / delta))
    features = {"ticks": ticks, "flight_ticks": 0, "heel_lift_ticks": 0, "heading_yaw_rad": 0.0,
                "stabiliser_offset_m": 0.0, "lean_rad": 0.0, "arm_offset_rad": 0.0}
    for k in range(ticks):
        t = round(k * delta, 9)
        state = plant.state()
        out, _ = chain.tick(t, ComState(state.com_position_m, state.com_velocity_mps))
        plant.step(out, chain)
        side = out.support_side if out.support_side in ("left", "right", "both") else "both"
        args = (round(t + delta, 9), out.com_position_m, out.com_velocity_mps, chain.plan,
                adapted_next_footstep(out, chain.plan), PhaseInfo(out.phase, side, out.phase_time_left_s),
                _feedback(t, out, delta, outs[0]))
        stamps = [time.perf_counter()]
        for i, c in enumerate((py, cpp)):
            outs[i] = c.step(*args)
            stamps.append(time.perf_counter())
        if timing is not None:
            timing.setdefault("python", []).append(stamps[1] - stamps[0])
            timing.setdefault("native", []).append(stamps[2] - stamps[1])
        for name, value in _differences(*outs).items():
            worst[name] = max(worst[name], value)
        _note_features(py, out, features)
    return worst, features


def _note_features(ctrl, out, features: dict) -> None:
    """What of the controller acted at this tick (its Python state): flights, heel lifts, the
    largest heading correction, stabiliser offset, chest lean and arm swing."""
    state = ctrl.state
    features["flight_ticks"] += out.phase == "flight"
    features["heel_lift_ticks"] += any(f.on_ground and f.lifted is not None for f in state.feet.values())
    features["heading_yaw_rad"] = max(features["heading_yaw_rad"], abs(state.heading.yaw_rad))
    features["stabiliser_offset_m"] = max(features["stabiliser_offset_m"], float(np.hypot(*state.com_offset_m)))
    features["lean_rad"] = max(features["lean_rad"], state.lean_rad)
    if ctrl._arm_joints:
        arms = np.array(ctrl._arm_joints)
        offset = np.max(np.abs(state.q[7 + arms] - ctrl.ik.reference_posture_rad[arms]))
        features["arm_offset_rad"] = max(features["arm_offset_rad"], float(offset))


# scenario, and what of the controller must have acted along it (_note_features' counts and
# largest values): the run exercises that part of the port
RUNS = [
    ("hrp4_walk_flat.yaml", {}),
    ("hrp4_overhang.yaml", {"lean_rad": 0.1, "heel_lift_ticks": 10}),        # crouch: lean, heel lift
    ("hrp4_stairs.yaml", {"heel_lift_ticks": 10}),                           # clearance, toe-off
    ("paper/run_flat.yaml", {"flight_ticks": 100, "heading_yaw_rad": 0.005,  # flights, heading,
                             "stabiliser_offset_m": 0.001, "arm_offset_rad": 0.05}),  # stabiliser, arms
    ("op3_walk.yaml", {}),
]


@pytest.mark.parametrize("name,acted", RUNS)
def test_the_native_controller_equals_the_python_one_over_a_run(name, acted):
    worst, features = compare_run(SCENARIOS / name)
    assert features["ticks"] > 100
    for key, least in acted.items():
        assert features[key] >= least, (key, features)
    assert worst["flags"] == 0.0, worst
    for key in ("q", "v", "soles", "errors"):
        assert worst[key] <= TOLERANCE, (key, worst)


@pytest.mark.parametrize("name", ["hrp4_stairs.yaml", "paper/run_flat.yaml"])
def test_the_native_controller_is_near_the_all_python_one(name):
    # against the controller on ik.py's IK: the iterations differ by roundings (1e-15), which the
    # IK's contraction keeps small in q; the velocities' least squares (damping 1e-6 against task
    # weights up to 10) amplifies them by its condition number (measured: 2e-10 rad, 8e-9 rad/s)
    worst, _ = compare_run(SCENARIOS / name, python_ik_native=False)
    assert worst["flags"] == 0.0, worst
    assert worst["q"] <= 1e-8 and worst["soles"] <= 1e-8, worst
    assert worst["v"] <= 1e-7, worst


def main() -> None:
    """Step times (median ms) of the Python controller (Python IK, C++ IK) and the native one, and
    the native one's largest difference from the all-Python controller, per run."""
    import argparse

    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("--seconds", type=float, default=None, help="simulated time per run (default: whole)")
    args = parser.parse_args()
    print("| scenario | Python, Python IK | Python, C++ IK | C++ controller | max diff (q, v) from all-Python |")
    print("|---|---|---|---|---|")
    for name, _ in RUNS:
        times_py, times_mixed = {}, {}
        worst, _ = compare_run(SCENARIOS / name, args.seconds, timing=times_py, python_ik_native=False)
        compare_run(SCENARIOS / name, args.seconds, timing=times_mixed, python_ik_native=True)
        ms = [1e3 * float(np.median(t)) for t in (times_py["python"], times_mixed["python"],
                                                    times_py["native"] + times_mixed["native"])]
        print(f"| `{name}` | {ms[0]:.3f} | {ms[1]:.3f} | {ms[2]:.3f} | {worst['q']:.1e} rad, {worst['v']:.1e} rad/s |")


if __name__ == "__main__":
    main()


def _hrp4():
    from ismpc.fmus.common.terrain import Patch, Terrain
    from ismpc.robots import load_robot

    terrain = Terrain(patches=(Patch((-1.0, 0.7), (-1.0, 1.0), 0.0), Patch((0.7, 2.0), (-1.0, 1.0), 0.08)))
    return KinematicController.from_robot(load_robot("hrp4"), 0.08, terrain=terrain, flight_attitude_gain=0.3)


def test_native_params_are_json_and_give_the_same_core():
    import json

    from ismpc.fmus.kinematics import native_core

    ctrl = _hrp4()
    params = native_core.native_params(ctrl)
    assert set(params) == {"delta_s", "swing_height_m", "weights", "iterations_per_tick", "tolerance_m",
                           "waist_frame", "clearance", "toe_off_foot_length_m", "crouch_lean",
                           "crouch_heel_lift_below_m", "arm_swing", "stabiliser", "heading_time_constant_s",
                           "flight_attitude_gain"}
    assert params["arm_swing"]["left_joint"] == "L_SHOULDER_P" and len(params["clearance"]["terrain"]["patches"]) == 2
    from ismpc._native import kinematics as core

    again = core.KinematicController(*native_core.robot_arguments(ctrl), json.loads(json.dumps(params)))
    first = native_core.make_core(ctrl).reset(None, None, None, None, None, None, 0.0, 100)
    second = again.reset(None, None, None, None, None, None, 0.0, 100)
    np.testing.assert_array_equal(first[0], second[0])
    assert list(again.joint_names) == list(ctrl.ik.joint_names)
    from ismpc.robots import load_robot

    of_robot = native_core.native_params_of_robot(load_robot("hrp4"), 0.08, terrain=ctrl.clearance.terrain,
                                                  flight_attitude_gain=0.3)
    assert of_robot == params


@pytest.mark.parametrize("change,message", [
    ({"delta_s": 0.0}, "delta_s = 0.000000 s: the control period must be positive"),
    ({"swing_height_m": -0.1}, "swing_height_m = "),
    ({"flight_attitude_gain": 1.5}, "flight_attitude_gain = 1.500000: give a gain in"),
    ({"heading_time_constant_s": 0.0}, "heading_time_constant_s = "),
    ({"crouch_lean": {"start_m": 0.5, "full_m": 0.6, "max_rad": 0.3}}, "crouch lean: need start_m > full_m"),
    ({"stabiliser": {"zmp_gain_per_s": 1.0, "leak_s": 0.0, "max_offset_m": 0.05}}, "leak_s = 0.000000"),
    ({"arm_swing": {"left_joint": "NO_SHOULDER", "right_joint": "R_SHOULDER_P", "gain_radpm": 0.8}},
     "arm_swing.left_joint = 'NO_SHOULDER' is not a joint"),
    ({"swing_hieght_m": 0.1}, "unknown setting 'swing_hieght_m'"),
    ({"weights": {"com": 1.0, "foot": 2.0}}, "weights: unknown setting 'foot'"),
    ({"waist_frame": "no_waist"}, "frame 'no_waist' \\(waist\\) is not in the model"),
])
def test_invalid_native_settings_raise_a_config_error_naming_the_setting(change, message):
    from ismpc._native import kinematics as core
    from ismpc.fmus.common.errors import ConfigError
    from ismpc.fmus.kinematics import native_core

    ctrl = _hrp4()
    params = {**native_core.native_params(ctrl), **change}
    with pytest.raises(ConfigError, match=message):
        core.KinematicController(*native_core.robot_arguments(ctrl), params)


def test_the_native_controller_checks_its_calls():
    from ismpc.fmus.common.errors import ConfigError, PlanError
    from ismpc.fmus.common.plan import Footstep, Plan

    ctrl = _hrp4()
    ctrl.use_native_core = True
    plan = Plan((Footstep(0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, "walk", 0.78, "both"),))
    with pytest.raises(ConfigError, match="called before reset"):
        ctrl.step(0.01, np.zeros(3), np.zeros(3), plan)
    with pytest.raises(ConfigError, match="unknown joints"):
        ctrl.reset(joint_positions_rad={"NO_JOINT": 0.1})
    out = ctrl.reset(t_s=1.0)
    assert out.errors.max_position_m <= 1e-7 and out.left_on_ground and out.right_on_ground
    with pytest.raises(PlanError, match="step at t = 0.5000 s after a tick at 1.0000 s"):
        ctrl.step(0.5, np.zeros(3), np.zeros(3), plan)


def test_native_reset_on_a_measured_state_and_standing_feet_equal_the_python_ones():
    import pinocchio as pin

    py, cpp = _hrp4(), _hrp4()
    py.ik.use_native_core = cpp.ik.use_native_core = True
    cpp.use_native_core = True
    rng = np.random.default_rng(3)
    posture = {n: float(v) for n, v in zip(py.ik.joint_names,
                                             py.ik.reference_posture_rad + rng.uniform(-0.05, 0.05, py.ik.n_joints))}
    base = pin.SE3(pin.rpy.rpyToMatrix(0.02, -0.03, 0.4), np.array([0.3, -0.2, 0.75]))
    cases = [dict(joint_positions_rad=posture, base_in_world=base, t_s=0.5),
             dict(joint_positions_rad=posture, com_position_m=np.array([0.01, 0.0, 0.7])),
             dict(left_sole=FootPose(0.1, 0.1, 0.02, 0.3), right_sole=FootPose(0.12, -0.1, 0.0, 0.25), max_iterations=7)]
    for kwargs in cases:
        a, b = py.reset(**kwargs), cpp.reset(**kwargs)
        assert _differences(a, b) == {"q": 0.0, "v": 0.0, "soles": 0.0, "errors": 0.0, "flags": 0.0}, kwargs
    native = cpp._native.standing_feet(py.ik.posture_vector(posture))
    assert native == tuple(tuple(f.as_array()) for f in py.standing_feet(posture))

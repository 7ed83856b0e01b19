"""Flight attitude feedback (fmus/kinematics/attitude.py): the sole targets turned against the
measured base pitch, so that a body pitched in the air still lands its soles as planned."""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.kinematics.attitude import base_pitch_rad, turned_against_pitch
from ismpc.fmus.kinematics.controller import KinematicController
from ismpc.fmus.kinematics.stabiliser import SupportFeedback
from ismpc.fmus.kinematics.swing import FootPose, sole_rotation
from ismpc.robots import load_robot


def _quat_xyzw(rotation):
    q = pin.Quaternion(rotation)
    return (q.x, q.y, q.z, q.w)


def test_base_pitch_of_a_rotation_about_y_nose_down_positive():
    for pitch in (-0.4, -0.05, 0.0, 0.2, 0.6):
        rotation = pin.rpy.rpyToMatrix(0.03, pitch, -0.2)   # with some roll and yaw
        assert base_pitch_rad(_quat_xyzw(rotation)) == pytest.approx(pitch, abs=1e-12)
    # positive: the body's +x axis (its nose) turned toward -z
    nose = pin.rpy.rpyToMatrix(0.0, 0.3, 0.0) @ np.array([1.0, 0.0, 0.0])
    assert nose[2] < 0.0 and base_pitch_rad(_quat_xyzw(pin.rpy.rpyToMatrix(0.0, 0.3, 0.0))) > 0.0


def test_a_body_turned_by_the_error_lands_the_turned_target_where_wanted():
    wanted = FootPose(0.55, -0.1, 0.08, 0.1, math.radians(8.0))
    centre = np.array([0.4, 0.0, 0.78])
    for error in (-0.21, 0.15):
        target = turned_against_pitch(wanted, centre, error)
        # the joints realise the target for the IK's base; the real base is turned by the error
        # about the CoM, and the sole with it: position and orientation
        turn = pin.rpy.rpyToMatrix(0.0, error, 0.0)
        position = centre + turn @ (np.array([target.x_m, target.y_m, target.z_m]) - centre)
        rotation = turn @ sole_rotation(target.yaw_rad, target.slope_rad)
        np.testing.assert_allclose(position, [wanted.x_m, wanted.y_m, wanted.z_m], atol=1e-12)
        np.testing.assert_allclose(rotation, sole_rotation(wanted.yaw_rad, wanted.slope_rad), atol=1e-12)
    np.testing.assert_allclose(turned_against_pitch(wanted, centre, 0.0).as_array(), wanted.as_array(), atol=1e-15)


def _running_plan(com_height_m, left, right):
    steps = [(left.x_m, left.y_m, "left", 0.7, 0.2, "walk"), (0.15, right.y_m, "right", 0.3, 0.15, "run"),
             (0.40, left.y_m, "left", 0.3, 0.15, "run"), (0.65, right.y_m, "right", 0.3, 0.15, "run")]
    out, t = [], 0.0
    for x, y, side, ss, tr, mode in steps:
        out.append(Footstep(x, y, 0.0, 0.0, t, ss, tr, mode, com_height_m, side))
        t += ss + tr
    return Plan(tuple(out))


def _targets_along(gain, pitch_rad):
    """Sole targets given to the IK and the phase per tick over a walking step and a running one,
    with a measured base pitch of pitch_rad (NaN: none)."""
    spec = load_robot("hrp4")
    controller = KinematicController.from_robot(spec, swing_height_m=0.05, flight_attitude_gain=gain)
    start = controller.reset()
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    plan = _running_plan(com0[2], start.left_sole, start.right_sole)
    rows = []
    for k in range(1, int(round(plan.footsteps[2].start_s / controller.delta_s)) + 1):
        t = k * controller.delta_s
        com = com0 + np.array([0.3 * min(t / 1.4, 1.0), 0.0, -0.02])
        feedback = SupportFeedback(com, np.full(3, np.nan), np.full(3, np.nan), com,
                                   base_pitch_rad=pitch_rad)
        out = controller.step(t, com, np.array([0.2, 0.0, 0.0]), plan, feedback=feedback)
        flight = plan.footsteps[1].start_s + 0.3 - 1e-9 <= t < plan.footsteps[2].start_s - 1e-9
        rows.append((t, flight, out.left_sole, out.right_sole))
    return rows


def test_the_feedback_turns_the_targets_in_flights_only():
    plain = _targets_along(0.0, 0.2)
    fed = _targets_along(1.0, 0.2)
    unmeasured = _targets_along(1.0, float("nan"))
    assert any(flight for _, flight, _, _ in plain)
    for (t, flight, left0, right0), (_, _, left1, right1), (_, _, left2, right2) in zip(plain, fed, unmeasured):
        assert (left2, right2) == (left0, right0)              # no measured pitch: no change
        if not flight:
            assert (left1, right1) == (left0, right0), t       # supports: untouched
    # in the flight the soles are turned nose-up against a body pitched 0.2 rad nose-down: their
    # slopes (toe-up positive) grow by about 0.2 less the IK model's own pitch
    in_flight = [(l0, l1) for (_, flight, l0, _), (_, _, l1, _) in zip(plain, fed) if flight]
    assert in_flight and all(0.15 < l1.slope_rad - l0.slope_rad < 0.25 for l0, l1 in in_flight)


def test_the_gain_is_bounded():
    with pytest.raises(ConfigError, match="flight_attitude_gain"):
        KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.05, flight_attitude_gain=1.5)

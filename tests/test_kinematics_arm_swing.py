"""Arm swing in running: shoulder pitch against the legs, rate limited, and left alone by the IK."""
import math

import numpy as np
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.kinematics.arm_swing import ArmSwing
from ismpc.fmus.kinematics.controller import KinematicController
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.robots import load_robot

SWING = ArmSwing("L_SHOULDER_P", "R_SHOULDER_P", gain_radpm=0.8)


def test_offsets_follow_the_sagittal_separation_of_the_feet_along_the_heading():
    left, right = FootPose(0.3, 0.09, 0.0), FootPose(0.0, -0.09, 0.0)
    assert SWING.offsets_rad(left, right) == pytest.approx((0.24, -0.24))      # left foot ahead: left arm back
    assert SWING.offsets_rad(right, left) == pytest.approx((-0.24, 0.24))
    # heading +90 deg: "ahead" is +y
    turned = (FootPose(0.09, 0.3, 0.0, math.pi / 2), FootPose(-0.09, 0.0, 0.0, math.pi / 2))
    assert SWING.offsets_rad(*turned) == pytest.approx((0.24, -0.24))


def test_the_joints_move_toward_the_swing_at_most_the_rate_limit():
    assert SWING.toward(0.0, 1.0, 0.01) == pytest.approx(0.05)
    assert SWING.toward(0.0, -0.02, 0.01) == pytest.approx(-0.02)
    with pytest.raises(ConfigError):
        ArmSwing("a", "b", gain_radpm=-1.0)


def _step(x, y, side, t0, single_s, transition_s, mode, h):
    return Footstep(x_m=x, y_m=y, z_m=0.0, yaw_rad=0.0, side=side, start_s=t0, single_support_s=single_s,
                    transition_s=transition_s, mode=mode, com_height_m=h)


def test_shoulders_swing_against_the_legs_when_running_and_hold_when_walking():
    spec = load_robot("hrp4")
    assert spec.arm_swing["left_joint"] == "L_SHOULDER_P"
    ctrl = KinematicController.from_robot(spec, swing_height_m=0.05)
    start = ctrl.reset()
    left, right = start.left_sole, start.right_sole
    com0 = ctrl.ik.kinematics(start.q, jacobians=False).com_m
    steps, t0 = [], 0.0
    for i, (x, y, side, ss, tr, mode) in enumerate([(left.x_m, left.y_m, "left", 0.7, 0.2, "walk"),
                                                     (0.15, right.y_m, "right", 0.3, 0.15, "run"),
                                                     (0.45, left.y_m, "left", 0.3, 0.15, "run"),
                                                     (0.75, right.y_m, "right", 0.3, 0.15, "run")]):
        steps.append(_step(x, y, side, t0, ss, tr, mode, com0[2]))
        t0 += ss + tr
    plan = Plan(tuple(steps))
    names = ctrl.ik.joint_names
    li, ri = names.index("L_SHOULDER_P"), names.index("R_SHOULDER_P")
    ref = ctrl.ik.reference_posture_rad
    walking, running = [], []
    for k in range(1, int(round(steps[3].start_s / 0.01))):
        t = round(k * 0.01, 9)
        x = 0.4 * min(max((t - 0.3) / 1.4, 0.0), 1.0)
        out = ctrl.step(t, com0 + np.array([x, 0.0, -0.02]), np.zeros(3), plan)
        q = np.array([out.joint_positions_rad[n] for n in names])
        (walking if t < steps[1].start_s else running).append((q[li] - ref[li], q[ri] - ref[ri], out))
    assert max(abs(a) + abs(b) for a, b, _ in walking) < 1e-12          # held at the stance angles
    assert max(abs(a) for a, _, _ in running) > 0.1                     # swinging on the running steps
    for (a0, _, _), (a, b, out) in zip(running[9:], running[10:]):      # caught up after 0.1 s
        assert a == pytest.approx(-b, abs=1e-9)                          # in antiphase
        assert a == pytest.approx(SWING.offsets_rad(out.left_sole, out.right_sole)[0], abs=1e-9)
        assert out.joint_velocities_radps["L_SHOULDER_P"] == pytest.approx((a - a0) / 0.01, abs=1e-6)

"""Heading correction: the robot's measured turn away from the plan, taken out of the IK's world."""
from __future__ import annotations

import math

import numpy as np
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.kinematics.controller import KinematicController
from ismpc.fmus.kinematics.heading import HeadingCorrection
from ismpc.fmus.kinematics.stabiliser import SupportFeedback
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.robots import load_robot

# the Python implementation's internals (its state): the twin of the C++ core
pytestmark = pytest.mark.usefixtures("python_kinematics")


def _rotation(angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s], [s, c]])


def test_the_map_turns_the_plan_about_the_stance_foot_by_minus_the_measured_yaw():
    stance = np.array([2.0, -0.1])
    h = HeadingCorrection().toward(0.2, stance, 0.01, 0.01)     # dt = time constant: fully applied
    assert h.yaw_rad == pytest.approx(0.2)
    assert h.point(np.array([2.0, -0.1, 0.3])) == pytest.approx([2.0, -0.1, 0.3])   # the pivot stays
    p = np.array([2.4, 0.1, 0.0])
    assert h.point(p)[:2] == pytest.approx(stance + _rotation(-0.2) @ (p[:2] - stance))
    assert h.vector(np.array([1.0, 0.0, 0.5])) == pytest.approx([math.cos(0.2), -math.sin(0.2), 0.5])
    assert h.inverse_point(h.point(p)) == pytest.approx(p[:2])
    assert h.pose(FootPose(2.4, 0.1, 0.0, 0.05)).yaw_rad == pytest.approx(0.05 - 0.2)


def test_the_filter_moves_a_share_of_the_error_and_stays_continuous_at_the_new_pivot():
    h = HeadingCorrection().toward(0.1, np.array([0.0, 0.0]), 0.01, 0.01)
    q = np.array([1.0, 0.5])
    h2 = h.toward(0.3, q, 0.01, 0.04)              # a quarter of the 0.2 rad error
    assert h2.yaw_rad == pytest.approx(0.1 + 0.05)
    plan_q = h.inverse_point(q)                    # the plan point the old map sent to q
    assert h2.point(plan_q) == pytest.approx(q)
    # angles wrap: a measurement just past -pi is an error of a few degrees, not a turn
    h3 = HeadingCorrection(math.pi - 0.01).toward(-math.pi + 0.01, q, 0.01, 0.01)
    assert math.remainder(h3.yaw_rad - math.pi, math.tau) == pytest.approx(0.01)


def test_a_non_positive_time_constant_is_refused():
    with pytest.raises(ConfigError):
        HeadingCorrection().toward(0.1, np.zeros(2), 0.01, 0.0)
    spec = load_robot("hrp4")
    with pytest.raises(ConfigError):
        KinematicController.from_robot(spec, swing_height_m=0.05, heading_time_constant_s=-1.0)


def _running_plan(left, right, com_height_m):
    steps, t = [], 0.0
    for x, side, ss, tr, mode in ((left.x_m, "left", 0.7, 0.2, "walk"), (0.15, "right", 0.3, 0.15, "run"),
                                  (0.40, "left", 0.3, 0.15, "run"), (0.65, "right", 0.3, 0.15, "run")):
        y = left.y_m if side == "left" else right.y_m
        steps.append(Footstep(x, y, 0.0, 0.0, t, ss, tr, mode, com_height_m, side))
        t += ss + tr
    return Plan(tuple(steps))


def _landing(time_constant_s, stance_yaw_error_rad):
    """Run a walking step into running; on the right foot's running stance the plant reports that
    sole turned by stance_yaw_error_rad from its landed pose. Returns the right sole's landed
    pose and the left sole's pose at its touchdown (IK world)."""
    controller = KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.05,
                                                heading_time_constant_s=time_constant_s)
    start = controller.reset()
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    plan = _running_plan(start.left_sole, start.right_sole, com0[2])
    steps = plan.footsteps
    out = None
    for k in range(1, int(round(steps[2].start_s / controller.delta_s)) + 1):
        t = k * controller.delta_s
        com = com0 + np.array([0.4 * min(max((t - 0.2) / 1.6, 0.0), 1.0), 0.0, -0.02])
        feedback = None
        if steps[1].start_s < t < steps[1].start_s + steps[1].single_support_s:
            right = controller.state.feet["right"].pose
            # no CoP error for the stabiliser: the measured CoP and CoM sit as the MPC's ZMP and CoM
            feedback = SupportFeedback(com, com.copy(), com.copy(), com,
                                       (math.nan, right.yaw_rad + stance_yaw_error_rad))
        out = controller.step(t, com, np.array([0.25, 0.0, 0.0]), plan, feedback=feedback)
    assert out.left_on_ground
    return controller.state.feet["right"].pose, out.left_sole, steps


def test_a_turned_stance_sole_turns_the_landing_back_to_the_plan():
    stance, landed, steps = _landing(0.1, 0.1)
    # filtered with a 0.1 s time constant over the 0.3 s stance: most of the 0.1 rad
    yaw = -landed.yaw_rad
    assert 0.09 < yaw <= 0.1
    # the landing relative to the stance foot, turned by the robot's measured yaw, is the plan's
    rel = np.array([landed.x_m - stance.x_m, landed.y_m - stance.y_m])
    planned = np.array([steps[2].x_m - steps[1].x_m, steps[2].y_m - steps[1].y_m])
    assert _rotation(yaw) @ rel == pytest.approx(planned, abs=1e-6)
    # without the correction (or with a sole that did not turn) it lands on the plan
    for tc, error in ((None, 0.1), (0.1, 0.0)):
        stance, landed, _ = _landing(tc, error)
        assert (landed.x_m, landed.y_m, landed.yaw_rad) == pytest.approx((steps[2].x_m, steps[2].y_m, 0.0), abs=1e-9)


def test_the_anchor_takes_the_measured_stance_position_to_the_stance_foot_of_the_ik():
    stance_ik, measured = np.array([2.0, -0.1]), np.array([1.97, -0.09])
    h = HeadingCorrection().toward(0.0, stance_ik, 0.01, 0.01, measured)    # fully applied
    assert h.point(np.array([*measured, 0.4])) == pytest.approx([*stance_ik, 0.4])
    # a plan point goes where the real robot, standing on the measured sole, must reach for it
    p = np.array([2.3, 0.1])
    assert h.point(p) == pytest.approx(p + stance_ik - measured)
    # filtered: a quarter of the way when dt is a quarter of the time constant
    h4 = HeadingCorrection().toward(0.0, stance_ik, 0.01, 0.04, measured)
    assert np.asarray(h4.pivot_plan_m) == pytest.approx(stance_ik + 0.25 * (measured - stance_ik))


def _anchored_landing(step_index, offset_m):
    """As _landing, with no turn: while the foot of footstep step_index stands on its single support,
    the plant reports that sole offset_m (x, y) from its landed pose. Returns the next footstep's
    touchdown pose (IK world) and the plan's footsteps."""
    controller = KinematicController.from_robot(load_robot("hrp4"), swing_height_m=0.05,
                                                heading_time_constant_s=0.1)
    start = controller.reset()
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    plan = _running_plan(start.left_sole, start.right_sole, com0[2])
    steps = plan.footsteps
    stance, landing = steps[step_index], steps[step_index + 1]
    out = None
    for k in range(1, int(round(landing.start_s / controller.delta_s)) + 1):
        t = k * controller.delta_s
        com = com0 + np.array([0.4 * min(max((t - 0.2) / 1.6, 0.0), 1.0), 0.0, -0.02])
        feedback = None
        if stance.start_s < t < stance.start_s + stance.single_support_s:
            foot = controller.state.feet[stance.side].pose
            sole = (foot.x_m + offset_m[0], foot.y_m + offset_m[1])
            nowhere = (math.nan,) * 2
            feedback = SupportFeedback(com, com.copy(), com.copy(), com,
                                       (foot.yaw_rad, math.nan) if stance.side == "left" else (math.nan, foot.yaw_rad),
                                       (sole, nowhere) if stance.side == "left" else (nowhere, sole))
        out = controller.step(t, com, np.array([0.25, 0.0, 0.0]), plan, feedback=feedback)
    landed = out.left_sole if landing.side == "left" else out.right_sole
    return np.array([landed.x_m, landed.y_m]), np.array([landing.x_m, landing.y_m])


def test_a_running_stance_sole_off_its_landing_moves_the_next_landing_to_the_plans_in_the_world():
    offset = np.array([-0.03, 0.01])        # the real sole stands 3 cm behind its IK pose
    landed, planned = _anchored_landing(1, offset)
    # in the IK's world the next foot aims offset short of the plan's footstep ...
    shift = landed - planned
    # ... which the real robot, whose stance sole is offset from the IK's, reaches at the plan's:
    # filtered with 0.1 s over the 0.3 s stance, 0.9 .. 1 of the offset is taken out
    assert shift == pytest.approx(-offset * np.dot(shift, -offset) / np.dot(offset, offset), abs=1e-6)
    assert 0.9 < np.dot(shift, -offset) / np.dot(offset, offset) <= 1.0
    # a walking stance (the step before the run) is not anchored: the next foot lands on the plan
    landed, planned = _anchored_landing(0, offset)
    assert landed == pytest.approx(planned, abs=1e-9)

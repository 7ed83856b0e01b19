"""Kinematic controller on the project's robots: one walking step, a running step with flight."""
import math

import numpy as np
import pinocchio as pin
import pytest

from ismpc.fmus.common.errors import ConfigError, PlanError
from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.kinematics.controller import KinematicController, PhaseInfo
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.robots import load_robot

# per robot: swing apex (m), step length (m), single support (s), double support (s)
GAITS = {"hrp4": (0.06, 0.25, 0.7, 0.2), "op3": (0.03, 0.07, 0.5, 0.15)}


def _plan(steps, com_height_m):
    """steps: (x, y, yaw, side, single_support_s, transition_s, mode), one after the other from 0 s."""
    out, t = [], 0.0
    for x, y, yaw, side, ss, tr, mode in steps:
        out.append(Footstep(x, y, 0.0, yaw, t, ss, tr, mode, com_height_m, side))
        t += ss + tr
    return Plan(tuple(out))


def _smooth(s):
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)


def _drive(controller, plan, com_of_t, t_end_s, next_footstep_of_t=lambda t: None):
    """Run the controller every delta_s; per tick: (t, output, CoM and soles of the IK configuration)."""
    log = []
    ik = controller.ik
    for k in range(1, int(round(t_end_s / controller.delta_s)) + 1):
        t = k * controller.delta_s
        com_velocity = (com_of_t(t + 1e-6) - com_of_t(t - 1e-6)) / 2e-6
        out = controller.step(t, com_of_t(t), com_velocity, plan, next_footstep_of_t(t))
        kin = ik.kinematics(out.q, jacobians=False)
        log.append((t, out, kin))
        assert np.all(out.q[7:] >= ik.lower_rad) and np.all(out.q[7:] <= ik.upper_rad)
    return log


def _sole_error_m(kin_sole, pose):
    return float(np.linalg.norm(kin_sole.translation - np.array([pose.x_m, pose.y_m, pose.z_m])))


@pytest.fixture(scope="module", params=[(robot, core) for robot in sorted(GAITS) for core in ("native", "python")],
                ids=lambda p: "-".join(p))
def walked(request):
    """One walking step: the right foot swings while the CoM shifts over the left foot and forward;
    the MPC adapts the landing footstep halfway through the swing. On the C++ core (the default)
    and on its Python twin."""
    robot, core = request.param
    spec = load_robot(robot)
    apex_m, step_m, ss_s, ds_s = GAITS[robot]
    controller = KinematicController.from_robot(spec, swing_height_m=apex_m)
    controller.use_native_core = core == "native"
    start = controller.reset()
    left, right = start.left_sole, start.right_sole
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    h = com0[2]
    plan = _plan([(0.0, 0.0, 0.0, "both", 0.0, ds_s, "walk"),
                  (left.x_m, left.y_m, 0.0, "left", ss_s, ds_s, "walk"),
                  (step_m, right.y_m, 0.0, "right", ss_s, ds_s, "walk"),
                  (2 * step_m, left.y_m, 0.0, "left", ss_s, ds_s, "walk")], h)
    liftoff_s, touchdown_s = ds_s, ds_s + ss_s
    adapted = FootPose(1.1 * step_m, right.y_m - 0.1 * step_m, 0.0, 0.1, 0.0)

    def com(t):
        shift = _smooth(t / (touchdown_s + ds_s))
        lateral = 0.8 * left.y_m * math.sin(math.pi * _smooth(t / (touchdown_s + 0.5 * ds_s)))
        return com0 + np.array([0.5 * step_m * shift, lateral, -0.03 * h * shift])

    def next_footstep(t):
        return adapted if t >= 0.5 * (liftoff_s + touchdown_s) else None

    log = _drive(controller, plan, com, touchdown_s + 0.5 * ds_s, next_footstep)
    return dict(log=log, left=left, right=right, adapted=adapted, com=com, apex_m=apex_m,
                liftoff_s=liftoff_s, touchdown_s=touchdown_s, controller=controller, plan=plan)


def test_reset_converges_on_the_feet_with_the_torso_upright(walked):
    c = walked["controller"]
    out = c.reset()
    assert out.errors.max_position_m < 1e-6 and out.errors.max_rotation_rad < 1e-6
    assert out.left_on_ground and out.right_on_ground
    assert out.left_sole.z_m == 0.0 and out.right_sole.z_m == 0.0


def test_com_follows_the_reference(walked):
    worst = max(np.linalg.norm(kin.com_m - walked["com"](t)) for t, _, kin in walked["log"])
    assert worst < 1e-3


def test_stance_sole_stays_at_its_pose(walked):
    for t, out, kin in walked["log"]:
        assert out.left_on_ground
        assert _sole_error_m(kin.left_sole, walked["left"]) < 1e-4
        rotation_error = np.linalg.norm(pin.log3(kin.left_sole.rotation.T))
        assert rotation_error < 1e-4
        if t < walked["liftoff_s"] - 1e-9:
            assert _sole_error_m(kin.right_sole, walked["right"]) < 1e-4


def test_swing_sole_reaches_the_adapted_target_at_touchdown(walked):
    log, target = walked["log"], walked["adapted"]
    at_touchdown = [entry for entry in log if abs(entry[0] - walked["touchdown_s"]) < 1e-9]
    assert len(at_touchdown) == 1
    _, out, kin = at_touchdown[0]
    assert out.right_on_ground
    assert _sole_error_m(kin.right_sole, target) < 1e-3
    yaw = math.atan2(kin.right_sole.rotation[1, 0], kin.right_sole.rotation[0, 0])
    assert yaw == pytest.approx(target.yaw_rad, abs=1e-3)
    # then it stays there through the double support
    for t, out, kin in log:
        if t > walked["touchdown_s"]:
            assert _sole_error_m(kin.right_sole, target) < 1e-4


def test_swing_sole_clears_the_ground_by_the_apex_height(walked):
    heights = [kin.right_sole.translation[2] for t, out, kin in walked["log"]
               if walked["liftoff_s"] < t < walked["touchdown_s"]]
    assert max(heights) == pytest.approx(walked["apex_m"], abs=1e-3)
    assert min(heights) > -1e-4
    in_air = [not out.right_on_ground for t, out, kin in walked["log"]
              if walked["liftoff_s"] < t < walked["touchdown_s"] - 1e-9]
    assert all(in_air)


def test_velocity_feedforward_realises_the_task_velocities(walked):
    controller = walked["controller"]
    worst = {"com": 0.0, "stance": 0.0, "swing": 0.0}
    for t, out, _ in walked["log"]:
        kin = controller.ik.kinematics(out.q)
        com_velocity = (walked["com"](t + 1e-6) - walked["com"](t - 1e-6)) / 2e-6
        worst["com"] = max(worst["com"], np.linalg.norm(kin.com_jacobian @ out.v - com_velocity))
        worst["stance"] = max(worst["stance"], np.linalg.norm(kin.left_sole_jacobian @ out.v))
        if not out.right_on_ground and controller.state is not None:   # the Python twin's swing
            swing = controller.state.feet["right"].swing
            if swing is not None and swing.touchdown_s > t:
                sample = swing.sample(t)
                linear = kin.right_sole_jacobian[:3] @ out.v
                worst["swing"] = max(worst["swing"], np.linalg.norm(linear - sample.velocity[:3]))
    assert worst["com"] < 1e-3 and worst["stance"] < 1e-3 and worst["swing"] < 1e-2


def test_phase_info_is_checked_against_the_plan():
    spec = load_robot("hrp4")
    controller = KinematicController.from_robot(spec, swing_height_m=0.05)
    start = controller.reset()
    plan = _plan([(start.left_sole.x_m, start.left_sole.y_m, 0.0, "left", 0.7, 0.2, "walk"),
                  (0.2, start.right_sole.y_m, 0.0, "right", 0.7, 0.2, "walk")], 0.7)
    com = controller.ik.kinematics(start.q, jacobians=False).com_m
    good = controller.step(0.01, com, np.zeros(3), plan, phase=PhaseInfo("single", "left", 0.69))
    bad = controller.step(0.02, com, np.zeros(3), plan, phase=PhaseInfo("double", "both", 0.1))
    late = controller.step(0.03, com, np.zeros(3), plan, phase=PhaseInfo("single", "left", 0.4))
    assert good.phase_agrees and not bad.phase_agrees and not late.phase_agrees
    with pytest.raises(PlanError, match="backwards"):
        controller.step(0.0, com, np.zeros(3), plan)


def test_controller_configuration_errors():
    spec = load_robot("hrp4")
    with pytest.raises(ConfigError, match="delta_s"):
        KinematicController.from_robot(spec, swing_height_m=0.05, delta_s=0.0)
    with pytest.raises(ConfigError, match="before reset"):
        KinematicController.from_robot(spec, swing_height_m=0.05).step(0.0, np.zeros(3), np.zeros(3), None)


def test_running_step_has_a_flight_with_both_feet_in_the_air():
    spec = load_robot("hrp4")
    controller = KinematicController.from_robot(spec, swing_height_m=0.05)
    start = controller.reset()
    left, right = start.left_sole, start.right_sole
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    # a walking step, then running: 0.3 s single support, 0.15 s flight
    plan = _plan([(left.x_m, left.y_m, 0.0, "left", 0.7, 0.2, "walk"),
                  (0.15, right.y_m, 0.0, "right", 0.3, 0.15, "run"),
                  (0.40, left.y_m, 0.0, "left", 0.3, 0.15, "run"),
                  (0.65, right.y_m, 0.0, "right", 0.3, 0.15, "run")], com0[2])
    steps = plan.footsteps

    def com(t):
        x = 0.40 * _smooth((t - 0.2) / 1.6)
        y = 0.6 * left.y_m * math.cos(math.pi * max(t - 0.45, 0.0) / 0.45) * _smooth(t / 0.5)
        return com0 + np.array([x, y, -0.02])

    log = _drive(controller, plan, com, steps[3].start_s)
    assert max(np.linalg.norm(kin.com_m - com(t)) for t, _, kin in log) < 1e-3
    flight_1 = [(out, kin) for t, out, kin in log if steps[2].start_s - 0.15 + 1e-9 < t < steps[2].start_s - 1e-9]
    assert flight_1
    for out, kin in flight_1:
        assert not out.left_on_ground and not out.right_on_ground
    assert max(kin.right_sole.translation[2] for _, kin in flight_1) > 0.005   # the stance foot lifted off
    # landings: left on footstep 2 at the end of the flight, right on footstep 3 one step later
    by_time = {round(t, 6): (out, kin) for t, out, kin in log}
    out, kin = by_time[round(steps[2].start_s, 6)]
    assert out.left_on_ground and _sole_error_m(kin.left_sole, FootPose(steps[2].x_m, steps[2].y_m, 0.0)) < 1e-3
    out, kin = by_time[round(steps[3].start_s, 6)]
    assert out.right_on_ground and _sole_error_m(kin.right_sole, FootPose(steps[3].x_m, steps[3].y_m, 0.0)) < 1e-3


@pytest.mark.parametrize("height_m, slope_deg", [(0.08, 0.0), (-0.08, 0.0), (0.25 * math.tan(math.radians(8)), 8.0)],
                         ids=["stair_up", "stair_down", "ramp_8deg"])
def test_swing_lands_flat_on_a_stair_or_a_ramp(height_m, slope_deg):
    spec = load_robot("hrp4")
    controller = KinematicController.from_robot(spec, swing_height_m=0.05)
    start = controller.reset()
    left, right = start.left_sole, start.right_sole
    com0 = controller.ik.kinematics(start.q, jacobians=False).com_m
    plan = _plan([(left.x_m, left.y_m, 0.0, "left", 0.7, 0.2, "walk"),
                  (0.25, right.y_m, 0.0, "right", 0.7, 0.2, "walk")], com0[2])
    slope = math.radians(slope_deg)
    target = FootPose(0.25, right.y_m, height_m, 0.0, slope)

    def com(t):
        return com0 + np.array([0.1 * _smooth(t / 0.9), 0.8 * left.y_m * math.sin(math.pi * _smooth(t / 0.8)),
                                0.5 * height_m * _smooth(t / 0.9)])

    log = _drive(controller, plan, com, 0.8, lambda t: target)
    _, out, kin = next(entry for entry in log if abs(entry[0] - 0.7) < 1e-9)
    assert out.right_on_ground and _sole_error_m(kin.right_sole, target) < 1e-3
    # the sole normal is the ground normal (ramp rising along +x)
    normal = np.array([-math.sin(slope), 0.0, math.cos(slope)])
    assert np.allclose(kin.right_sole.rotation[:, 2], normal, atol=1e-4)
    # the swing apex clears the higher of the two grounds
    apex = max(k.right_sole.translation[2] for t, _, k in log if t < 0.7)
    assert apex == pytest.approx(max(height_m, 0.0) + 0.05, abs=1e-3)
    assert max(np.linalg.norm(k.com_m - com(t)) for t, _, k in log) < 1e-3


def test_reset_on_turned_feet_keeps_the_torso_at_their_mean_yaw():
    spec = load_robot("hrp4")
    controller = KinematicController.from_robot(spec, swing_height_m=0.05)
    left = FootPose(1.0 - 0.09 * math.sin(0.2), 2.0 + 0.09 * math.cos(0.2), 0.1, 0.2, 0.0)
    right = FootPose(1.0 + 0.09 * math.sin(0.4), 2.0 - 0.09 * math.cos(0.4), 0.1, 0.4, 0.0)
    out = controller.reset(left, right)
    assert out.errors.max_position_m < 1e-6 and out.errors.max_rotation_rad < 1e-6
    torso = controller.ik.kinematics(out.q, jacobians=False).torso_rotation
    assert math.atan2(torso[1, 0], torso[0, 0]) == pytest.approx(0.3, abs=1e-6)
    assert np.allclose(torso[:, 2], [0.0, 0.0, 1.0], atol=1e-6)   # upright


def test_reset_from_a_measured_state_keeps_the_feet_where_they_are():
    spec = load_robot("hrp4")
    controller = KinematicController.from_robot(spec, swing_height_m=0.05)
    base = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 0.5), np.array([0.3, -0.2, 0.74]))
    measured = dict(spec.initial_posture_rad)
    out = controller.reset(joint_positions_rad=measured, base_in_world=base)
    kin_measured = controller.ik.kinematics(controller.ik.configuration(
        controller.ik.posture_vector(measured), base), jacobians=False)
    assert _sole_error_m(kin_measured.left_sole, out.left_sole) < 1e-12
    kin = controller.ik.kinematics(out.q, jacobians=False)
    assert _sole_error_m(kin.left_sole, out.left_sole) < 1e-6
    assert _sole_error_m(kin.right_sole, out.right_sole) < 1e-6
    mid = 0.5 * (kin.left_sole.translation + kin.right_sole.translation)
    assert np.allclose(kin.com_m[:2], mid[:2], atol=1e-6)            # CoM over the feet

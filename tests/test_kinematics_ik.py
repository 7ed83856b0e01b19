"""Whole-body IK on the project's HRP-4 and OP3 models: tracking, Jacobians, limits, convergence."""
import numpy as np
import pinocchio as pin
import pytest

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.kinematics.ik import IkTargets, WholeBodyIk
from ismpc.robots import load_robot

ROBOTS = ("hrp4", "op3")


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    spec = load_robot(request.param)
    ik = WholeBodyIk.from_urdf(spec.urdf_path, spec.left_sole_frame, spec.right_sole_frame, spec.torso_link)
    ik.reference_posture_rad = ik.posture_vector(spec.initial_posture_rad)
    return spec, ik


def _random_valid_configuration(ik, rng, spread_rad=0.25):
    joints = np.clip(ik.reference_posture_rad + rng.uniform(-spread_rad, spread_rad, ik.n_joints),
                     ik.lower_rad, ik.upper_rad)
    rotation = pin.rpy.rpyToMatrix(*rng.uniform(-0.1, 0.1, 3))
    return ik.configuration(joints, pin.SE3(rotation, rng.uniform(-0.2, 0.2, 3)))


def _targets_of(ik, q):
    kin = ik.kinematics(q, jacobians=False)
    return IkTargets(kin.com_m, kin.left_sole, kin.right_sole, kin.torso_rotation)


def test_joint_names_match_the_robot_spec(robot):
    spec, ik = robot
    assert set(ik.joint_names) == set(spec.joint_names)
    assert ik.model.nv == 6 + len(spec.joint_names)


def test_ik_tracks_a_reachable_com_and_feet_target(robot):
    _, ik = robot
    rng = np.random.default_rng(7)
    for _ in range(3):
        targets = _targets_of(ik, _random_valid_configuration(ik, rng))
        start = ik.configuration(ik.reference_posture_rad)
        result = ik.solve(start, targets, max_iterations=60, tolerance_m=1e-7, tolerance_rad=1e-7)
        assert result.converged
        assert result.errors.com_m < 1e-6
        assert result.errors.left_sole_m < 1e-6 and result.errors.right_sole_m < 1e-6
        assert result.errors.max_rotation_rad < 1e-6
        # the reported errors are those of the returned configuration
        kin = ik.kinematics(result.q, jacobians=False)
        assert np.linalg.norm(kin.com_m - targets.com_position_m) == pytest.approx(result.errors.com_m, abs=1e-12)


def test_ik_error_decreases_iteration_by_iteration(robot):
    _, ik = robot
    rng = np.random.default_rng(3)
    targets = _targets_of(ik, _random_valid_configuration(ik, rng, spread_rad=0.15))
    q = ik.configuration(ik.reference_posture_rad)
    previous = ik.errors(q, targets)
    for _ in range(6):
        q = ik.step(q, targets)
        now = ik.errors(q, targets)
        assert now.max_position_m < previous.max_position_m
        previous = now
    assert previous.max_position_m < 1e-4


def test_task_jacobians_match_finite_differences(robot):
    _, ik = robot
    rng = np.random.default_rng(11)
    q = _random_valid_configuration(ik, rng)
    kin = ik.kinematics(q)
    h = 1e-6
    for _ in range(4):
        dq = rng.normal(size=ik.model.nv)
        moved = ik.kinematics(pin.integrate(ik.model, q, h * dq), jacobians=False)
        assert np.allclose((moved.com_m - kin.com_m) / h, kin.com_jacobian @ dq, atol=1e-5)
        for before, after, jac in ((kin.left_sole, moved.left_sole, kin.left_sole_jacobian),
                                   (kin.right_sole, moved.right_sole, kin.right_sole_jacobian)):
            linear = (after.translation - before.translation) / h
            angular = pin.log3(after.rotation @ before.rotation.T) / h
            assert np.allclose(linear, jac[:3] @ dq, atol=1e-5)
            assert np.allclose(angular, jac[3:] @ dq, atol=1e-5)
        torso = pin.log3(moved.torso_rotation @ kin.torso_rotation.T) / h
        assert np.allclose(torso, kin.torso_jacobian @ dq, atol=1e-5)


def test_joint_limits_hold_when_the_target_is_unreachable(robot):
    spec, ik = robot
    q = ik.configuration(ik.reference_posture_rad)
    targets = _targets_of(ik, q)
    # a CoM far below what the bent legs can reach: knees and ankles run into their limits
    far = IkTargets(targets.com_position_m + spec.com_height_m * np.array([0.2, 0.0, -0.6]),
                    targets.left_sole_in_world, targets.right_sole_in_world, targets.torso_rotation_in_world)
    start_errors = ik.errors(q, far)
    com_errors = []
    for _ in range(40):
        q = ik.step(q, far)
        assert np.all(q[7:] >= ik.lower_rad) and np.all(q[7:] <= ik.upper_rad)
        com_errors.append(ik.errors(q, far).com_m)
    result = ik.solve(q, far, max_iterations=5)
    assert not result.converged
    assert result.errors.com_m < 0.8 * start_errors.com_m       # it got as close as the limits allow
    assert abs(com_errors[-1] - com_errors[-2]) < 1e-3 * spec.com_height_m   # and settled there
    at_limit = np.isclose(q[7:], ik.lower_rad, atol=1e-9) | np.isclose(q[7:], ik.upper_rad, atol=1e-9)
    knees = [i for i, name in enumerate(ik.joint_names) if "knee" in name.lower()]
    assert at_limit[knees].all()                                # the knees stopped at their limit


def test_measured_state_outside_the_limits_comes_back_inside(robot):
    _, ik = robot
    q = ik.configuration(ik.reference_posture_rad)
    targets = _targets_of(ik, q)
    q_out = q.copy()
    q_out[7:] = ik.upper_rad + 0.01
    q_new = ik.step(q_out, targets)
    assert np.all(q_new[7:] <= ik.upper_rad) and np.all(q_new[7:] >= ik.lower_rad)


def test_configuration_errors_name_the_problem():
    spec = load_robot("hrp4")
    with pytest.raises(ConfigError, match="frame 'l_foot_sole'"):
        WholeBodyIk.from_urdf(spec.urdf_path, "l_foot_sole", spec.right_sole_frame, spec.torso_link)
    with pytest.raises(ConfigError, match="free-flyer"):
        WholeBodyIk(pin.buildModelFromUrdf(str(spec.urdf_path)), "l_sole", "r_sole", "torso")
    with pytest.raises(ConfigError, match="cannot load robot URDF"):
        WholeBodyIk.from_urdf("/nonexistent/robot.urdf", "l_sole", "r_sole", "torso")
    ik = WholeBodyIk.from_urdf(spec.urdf_path, spec.left_sole_frame, spec.right_sole_frame, spec.torso_link)
    with pytest.raises(ConfigError, match="unknown joints"):
        ik.posture_vector({"R_KNEE": 0.5})

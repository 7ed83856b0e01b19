"""The C++ whole-body IK (ismpc._native.kinematics) against ik.py's Python implementation: the
same iterations from the same configuration and targets give the same configurations."""
import numpy as np
import pinocchio as pin
import pytest

from ismpc.fmus.kinematics.ik import IkTargets, WholeBodyIk
from ismpc.robots import load_robot

ROBOTS = ("hrp4", "op3")


def _iks(name, waist):
    spec = load_robot(name)
    out = []
    for native in (False, True):
        ik = WholeBodyIk.from_urdf(spec.urdf_path, spec.left_sole_frame, spec.right_sole_frame, spec.torso_link,
                                   waist_frame=spec.base_link if waist else None)
        ik.reference_posture_rad = ik.posture_vector(spec.initial_posture_rad)
        ik.use_native_core = native
        out.append(ik)
    return out


def _configuration(ik, rng, spread_rad):
    joints = np.clip(ik.reference_posture_rad + rng.uniform(-spread_rad, spread_rad, ik.n_joints),
                     ik.lower_rad, ik.upper_rad)
    return ik.configuration(joints, pin.SE3(pin.rpy.rpyToMatrix(*rng.uniform(-0.1, 0.1, 3)),
                                            rng.uniform(-0.2, 0.2, 3)))


def _targets(ik, q, rng, reach_m=0.0, **kw):
    kin = ik.kinematics(q, jacobians=False)
    shift = pin.SE3(np.eye(3), rng.uniform(-reach_m, reach_m, 3))
    return IkTargets(kin.com_m + rng.uniform(-reach_m, reach_m, 3), shift * kin.left_sole, kin.right_sole,
                     kin.torso_rotation, **kw)


def _same(a, b, tol=1e-9):
    np.testing.assert_allclose(a.q, b.q, atol=tol, rtol=0)
    assert a.iterations == b.iterations and a.converged == b.converged
    for name in ("com_m", "left_sole_m", "left_sole_rad", "right_sole_m", "right_sole_rad", "torso_rad",
                 "posture_rad", "waist_rad"):
        assert getattr(a.errors, name) == pytest.approx(getattr(b.errors, name), abs=tol)
    ka, kb = a.kinematics, b.kinematics
    for name in ("com_m", "com_jacobian", "left_sole_jacobian", "right_sole_jacobian", "torso_rotation",
                 "torso_jacobian"):
        np.testing.assert_allclose(getattr(ka, name), getattr(kb, name), atol=tol, rtol=0)
    np.testing.assert_allclose(ka.left_sole.homogeneous, kb.left_sole.homogeneous, atol=tol, rtol=0)
    np.testing.assert_allclose(ka.right_sole.homogeneous, kb.right_sole.homogeneous, atol=tol, rtol=0)


@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("waist", [False, True])
def test_native_ik_iterations_equal_the_python_ones(name, waist):
    py, cpp = _iks(name, waist)
    rng = np.random.default_rng(11)
    for _ in range(4):
        q = _configuration(py, rng, 0.2)
        targets = _targets(py, _configuration(py, rng, 0.2), rng)
        start = py.configuration(py.reference_posture_rad, pin.SE3(np.eye(3), q[:3]))
        for iterations in (1, 3, 8):
            _same(py.solve(start, targets, max_iterations=iterations, tolerance_m=1e-9, tolerance_rad=1e-9),
                  cpp.solve(start, targets, max_iterations=iterations, tolerance_m=1e-9, tolerance_rad=1e-9))


@pytest.mark.parametrize("name", ROBOTS)
def test_native_ik_at_the_joint_limits_with_fixed_joints_and_weights_equals_python(name):
    # a crouch deeper than the knees allow and a foot placed far out drive joints into their
    # limits: the box QP (ProxQP, eps 1e-10) takes the step, from a different first guess in C++
    py, cpp = _iks(name, True)
    q = py.configuration(py.reference_posture_rad)
    kin = py.kinematics(q, jacobians=False)
    h_m = kin.com_m[2] - kin.left_sole.translation[2]
    for fixed in ((), (0, 3)):
        targets = IkTargets(kin.com_m - np.array([0.0, 0.0, 0.6 * h_m]),
                            pin.SE3(np.eye(3), np.array([0.0, 0.3 * h_m, 0.0])) * kin.left_sole, kin.right_sole,
                            kin.torso_rotation, left_weight=0.5, fixed_joints=fixed,
                            posture_rad=py.reference_posture_rad + 0.05)
        a = py.solve(q, targets, max_iterations=6, tolerance_m=1e-9, tolerance_rad=1e-9)
        b = cpp.solve(q, targets, max_iterations=6, tolerance_m=1e-9, tolerance_rad=1e-9)
        _same(a, b, tol=1e-7)
        joints = b.q[7:]
        assert np.all(joints >= py.lower_rad) and np.all(joints <= py.upper_rad)
        assert np.min(np.minimum(joints - py.lower_rad, py.upper_rad - joints)) < 1e-9   # a joint at its limit
        for j in fixed:
            assert b.q[7 + j] == q[7 + j]   # a fixed joint stays


def test_native_ik_reports_a_missing_frame():
    from ismpc._native import kinematics as core
    from ismpc.fmus.common.errors import ConfigError
    from ismpc.fmus.estimator.model_data import model_description

    py, _ = _iks("op3", False)
    joints, frames = model_description(py.model)
    with pytest.raises(ConfigError, match="'no_such_sole' \\(left\\)"):
        core.WholeBodyIk(joints, frames, "no_such_sole", "r_sole", "torso", py.lower_rad, py.upper_rad,
                         py.reference_posture_rad, {}, None)


@pytest.mark.parametrize("name", ROBOTS)
def test_native_ik_velocities_equal_the_python_ones(name):
    # the least squares of the feed-forward velocities, with joints fixed at given rates or not: its
    # damping (1e-6) against the task weights (up to 10) makes it ill-conditioned, so LAPACK's and
    # Eigen's LU differ by more than the iterations do
    py, cpp = _iks(name, True)
    rng = np.random.default_rng(5)
    q = _configuration(py, rng, 0.2)
    kin = py.kinematics(q)
    com, left, right = rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.5, 0.5, 6), rng.uniform(-0.5, 0.5, 6)
    for fixed, rates in (((), None), ((0, 3), None), ((1, 4), np.array([0.3, -0.2]))):
        a = py.velocities(kin, com, left, right, 0.4, 1.0, fixed, rates)
        b = cpp.velocities(kin, com, left, right, 0.4, 1.0, fixed, rates)
        scale = max(1.0, float(np.max(np.abs(a))))
        np.testing.assert_allclose(a, b, atol=1e-8 * scale, rtol=0)
        if rates is not None:
            np.testing.assert_array_equal(b[6 + np.array(fixed)], rates)

"""The state estimator's C++ core (ismpc._native.estimator, fmus/native/src/estimator) against
the Python implementation (fmus/estimator/): the CoM filter on random but physical inputs, the
forward kinematics of the robot models against Pinocchio's at random configurations."""
from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from ismpc._native import estimator as core
from ismpc.fmus.common.constants import GRAVITY_MPS2
from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.estimator.com_filter import ComFilter, pendulum_transition
from ismpc.fmus.estimator.model_data import model_description
from ismpc.robots import ROBOT_NAMES, load_robot

STEP_S = 0.01
MASS_KG = 39.0


def _filter_inputs(rng, n: int):
    """n periods of (CoP or None, ground force N, kinematic CoM or None): walking on the ground
    (vertical force about m g, horizontal forces of tens of N, a CoP under the CoM) with flights
    (no force, no CoP, no CoM) and now and then a period without a measured CoM."""
    com = np.array([0.02, -0.01, 0.78])
    out = []
    for k in range(n):
        com = com + rng.normal(0.0, [0.004, 0.003, 0.0005])
        if k % 40 >= 34:   # a flight
            out.append((None, np.zeros(3), None))
            continue
        force = np.array([rng.normal(0, 40), rng.normal(0, 30), MASS_KG * GRAVITY_MPS2 * rng.uniform(0.6, 1.5)])
        cop = np.array([com[0] + rng.normal(0, 0.03), com[1] + rng.normal(0, 0.05), rng.normal(0.0, 0.002)])
        measured = None if rng.uniform() < 0.1 else com + rng.normal(0, 0.002, 3)
        out.append((cop, force, measured))
    return out


@pytest.mark.parametrize("lam", [0.0, 1e-7, 0.5, 12.0, 400.0, -3.0])
def test_the_pendulum_transition_is_pythons(lam):
    f, g = core.pendulum_transition(lam, STEP_S)
    f_py, g_py = pendulum_transition(lam, STEP_S)
    np.testing.assert_array_equal(f, f_py)
    np.testing.assert_array_equal(g, g_py)


@pytest.mark.parametrize("horizontal, disturbance", [("force", 0.0), ("force", 5.0), ("pendulum", 0.0),
                                                      ("pendulum", 5.0)])
def test_the_com_filter_is_pythons_to_1e_12(horizontal, disturbance):
    rng = np.random.default_rng(7)
    start, velocity = (0.02, -0.01, 0.78), (0.1, -0.05, 0.0)
    accel = (0.2, 0.3, math.hypot(0.1, 0.05))
    py = ComFilter(STEP_S, MASS_KG, start, velocity, accel_std_mps2=accel, horizontal=horizontal,
                   disturbance_std_mps2=disturbance)
    cpp = core.ComFilter(STEP_S, MASS_KG, start, velocity, accel, horizontal=horizontal,
                         disturbance_std_mps2=disturbance)
    worst = 0.0
    for k, (cop, force, measured) in enumerate(_filter_inputs(rng, 400)):
        if k == 200:   # the estimator weighs the robot: a new mass
            py.mass_kg = cpp.mass_kg = MASS_KG * 1.03
        guess = cpp.predicted_position_m(None, force)
        np.testing.assert_allclose(guess, py.predicted_position_m(None, force), rtol=0, atol=1e-12)
        py.predict(cop, force)
        cpp.predict(cop, force)
        if measured is not None:
            py.update(measured)
            cpp.update(measured)
        for i, axis in enumerate(py.axes):
            for a, b in ((cpp.state(i), axis.state), (cpp.cov(i), axis.cov)):
                np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
                worst = max(worst, float(np.max(np.abs(a - b))))
    np.testing.assert_allclose(cpp.position_m, py.position_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cpp.velocity_mps, py.velocity_mps, rtol=0, atol=1e-12)
    print(f"{horizontal}, d {disturbance}: largest state or covariance difference {worst:.3g}")


def test_an_unknown_horizontal_model_is_a_value_error():
    with pytest.raises(ValueError, match="horizontal must be one of"):
        core.ComFilter(STEP_S, MASS_KG, (0.0, 0.0, 0.8), horizontal="spring")


def _random_configuration(model, rng) -> np.ndarray:
    """A free-flyer pose anywhere, turned any way, and joint angles within +-1 rad."""
    q = pin.neutral(model)
    q[:3] = rng.uniform(-2.0, 2.0, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] = rng.uniform(-1.0, 1.0, model.nq - 7)
    return q


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_the_native_robot_model_is_pinocchios_to_1e_12(name):
    spec = load_robot(name)
    model = pin.buildModelFromUrdf(str(spec.urdf_path), pin.JointModelFreeFlyer())
    data = model.createData()
    cpp = core.RobotModel(*model_description(model))
    assert cpp.nq == model.nq
    assert cpp.mass_kg == pin.computeTotalMass(model)
    np.testing.assert_array_equal(cpp.neutral(), pin.neutral(model))
    soles = [model.getFrameId(spec.left_sole_frame), model.getFrameId(spec.right_sole_frame)]
    assert [cpp.frame_id(spec.left_sole_frame), cpp.frame_id(spec.right_sole_frame)] == soles
    assert [cpp.q_index(j) for j in spec.joint_names] == [model.joints[model.getJointId(j)].idx_q
                                                          for j in spec.joint_names]
    rng, worst = np.random.default_rng(3), 0.0
    for _ in range(50):
        q = _random_configuration(model, rng)
        com = pin.centerOfMass(model, data, q, False)
        pin.updateFramePlacements(model, data)
        cpp.forward(q)
        pairs = [(cpp.com_m, com)]
        for f in soles + [model.nframes - 1]:
            rotation, translation = cpp.frame_placement(f)
            pairs += [(rotation, data.oMf[f].rotation), (translation, data.oMf[f].translation)]
        for a, b in pairs:
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
            worst = max(worst, float(np.max(np.abs(a - b))))
    print(f"{name}: largest CoM or sole placement difference {worst:.3g}")


def test_an_unaligned_revolute_joint_turns_about_its_axis():
    model = pin.Model()
    root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root")
    axis = np.array([0.6, 0.0, 0.8])
    arm = model.addJoint(root, pin.JointModelRevoluteUnaligned(*axis), pin.SE3(np.eye(3), np.array([0.1, 0, 0])), "arm")
    for j, mass in ((root, 2.0), (arm, 0.5)):
        model.appendBodyToJoint(j, pin.Inertia(mass, np.array([0.05, 0.02, -0.1]), np.diag([0.01, 0.02, 0.03])),
                                pin.SE3.Identity())
    model.addFrame(pin.Frame("tip", arm, 0, pin.SE3(np.eye(3), np.array([0.0, 0.3, 0.0])), pin.FrameType.OP_FRAME))
    cpp, data = core.RobotModel(*model_description(model)), model.createData()
    q = _random_configuration(model, np.random.default_rng(1))
    com = pin.centerOfMass(model, data, q, False)
    pin.updateFramePlacements(model, data)
    cpp.forward(q)
    np.testing.assert_allclose(cpp.com_m, com, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cpp.frame_placement(cpp.frame_id("tip"))[1], data.oMf[-1].translation, rtol=0, atol=1e-12)


def test_a_missing_frame_is_a_config_error():
    model = pin.buildModelFromUrdf(str(load_robot("op3").urdf_path), pin.JointModelFreeFlyer())
    with pytest.raises(ConfigError, match="no frame 'l_toe'"):
        core.RobotModel(*model_description(model)).frame_id("l_toe")

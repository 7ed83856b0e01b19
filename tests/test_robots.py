"""The project's URDFs: Pinocchio and PyBullet agree on them, and they match robots/README.md."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pybullet
import pytest
from pybullet_utils import bullet_client

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.mpc.params import DEFAULT_MPC
from ismpc.robots import ROBOT_NAMES, load_robot
from ismpc.robots import urdf_gen

FACTS_MASS_KG = {"hrp4": 38.06, "op3": 3.147}
FACTS_JOINTS = {"hrp4": 24, "op3": 20}
COM_HEIGHT_TOL_M = 0.005      # robot.yaml states com_height_m / head_height_m to the mm


def _pin_model(spec):
    model = pin.buildModelFromUrdf(str(spec.urdf_path), pin.JointModelFreeFlyer())
    return model, model.createData()


def _pin_q(model, base_pos, base_quat_xyzw, joints: dict[str, float]) -> np.ndarray:
    q = pin.neutral(model)
    q[:3], q[3:7] = base_pos, base_quat_xyzw
    for name, angle in joints.items():
        q[model.joints[model.getJointId(name)].idx_q] = angle
    return q


class Bullet:
    """A PyBullet DIRECT client with the robot loaded, posed by URDF base frame and joint names."""

    def __init__(self, spec):
        self.client = bullet_client.BulletClient(connection_mode=pybullet.DIRECT)
        self.body = self.client.loadURDF(str(spec.urdf_path), flags=pybullet.URDF_USE_INERTIA_FROM_FILE)
        c = self.client
        self.joint_index, self.link_index = {}, {}
        for i in range(c.getNumJoints(self.body)):
            info = c.getJointInfo(self.body, i)
            self.joint_index[info[1].decode()] = i
            self.link_index[info[12].decode()] = i
        dyn = c.getDynamicsInfo(self.body, -1)
        self.base_inertial = (dyn[3], dyn[4])
        self.masses = [dyn[0]] + [c.getDynamicsInfo(self.body, i)[0] for i in range(c.getNumJoints(self.body))]

    def pose(self, base_pos, base_quat_xyzw, joints: dict[str, float]) -> None:
        c = self.client
        # the base pose PyBullet sets is its inertial frame's: URDF frame * local inertial frame
        pos, orn = c.multiplyTransforms(base_pos, base_quat_xyzw, *self.base_inertial)
        c.resetBasePositionAndOrientation(self.body, pos, orn)
        for name, angle in joints.items():
            c.resetJointState(self.body, self.joint_index[name], angle)

    def frame(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        state = self.client.getLinkState(self.body, self.link_index[link], computeForwardKinematics=True)
        rot = np.array(self.client.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        return np.array(state[4]), rot

    def com(self) -> np.ndarray:
        c = self.client
        total = self.masses[0] * np.array(c.getBasePositionAndOrientation(self.body)[0])
        for i in range(1, len(self.masses)):
            total += self.masses[i] * np.array(c.getLinkState(self.body, i - 1, computeForwardKinematics=True)[0])
        return total / sum(self.masses)


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def robot(request):
    spec = load_robot(request.param)
    bullet = Bullet(spec)
    yield spec, bullet
    bullet.client.disconnect()


def test_total_mass_matches_facts_and_both_engines(robot):
    spec, bullet = robot
    model, data = _pin_model(spec)
    pin_mass = pin.computeTotalMass(model)
    assert pin_mass == pytest.approx(spec.mass_kg, abs=1e-9)
    assert sum(bullet.masses) == pytest.approx(spec.mass_kg, abs=1e-9)
    assert spec.mass_kg == pytest.approx(FACTS_MASS_KG[spec.name], rel=0.02)
    assert len(spec.joint_names) == FACTS_JOINTS[spec.name] == model.nq - 7


def test_every_link_has_a_physical_inertia(robot):
    spec, _ = robot
    for link in ET.parse(spec.urdf_path).getroot().iter("link"):
        inertial = link.find("inertial")
        assert inertial is not None, link.get("name")
        assert float(inertial.find("mass").get("value")) > 0
        i = inertial.find("inertia").attrib
        inertia = np.array([[float(i["ixx"]), float(i["ixy"]), float(i["ixz"])],
                            [float(i["ixy"]), float(i["iyy"]), float(i["iyz"])],
                            [float(i["ixz"]), float(i["iyz"]), float(i["izz"])]])
        eig = np.linalg.eigvalsh(inertia)
        assert eig.min() > 0, link.get("name")
        assert eig.sum() - 2 * eig.max() >= -1e-12, f"{link.get('name')}: triangle inequality"


def test_pinocchio_and_pybullet_agree_on_soles_and_com(robot):
    spec, bullet = robot
    model, data = _pin_model(spec)
    rng = np.random.default_rng(4)
    lower = {j: model.lowerPositionLimit[model.joints[model.getJointId(j)].idx_q] for j in spec.joint_names}
    upper = {j: model.upperPositionLimit[model.joints[model.getJointId(j)].idx_q] for j in spec.joint_names}
    for _ in range(25):
        joints = {j: rng.uniform(lower[j], upper[j]) for j in spec.joint_names}
        base_pos = rng.uniform(-1, 1, 3)
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        bullet.pose(base_pos, quat, joints)
        q = _pin_q(model, base_pos, quat, joints)
        pin.framesForwardKinematics(model, data, q)
        for sole in (spec.left_sole_frame, spec.right_sole_frame):
            placement = data.oMf[model.getFrameId(sole)]
            pos, rot = bullet.frame(sole)
            np.testing.assert_allclose(pos, placement.translation, atol=1e-6)
            np.testing.assert_allclose(rot, placement.rotation, atol=1e-6)
        np.testing.assert_allclose(bullet.com(), pin.centerOfMass(model, data, q), atol=1e-6)


def test_stance_is_flat_footed_at_the_stated_heights(robot):
    spec, _ = robot
    model, data = _pin_model(spec)
    q = _pin_q(model, np.zeros(3), np.array([0, 0, 0, 1.0]), spec.initial_posture_rad)
    pin.framesForwardKinematics(model, data, q)
    soles = [data.oMf[model.getFrameId(f)] for f in (spec.left_sole_frame, spec.right_sole_frame)]
    for sole in soles:
        np.testing.assert_allclose(sole.rotation[:, 2], [0, 0, 1], atol=1e-6)
    assert soles[0].translation[2] == pytest.approx(soles[1].translation[2], abs=1e-9)
    assert soles[0].translation[1] > soles[1].translation[1]     # left foot on the left
    mid = 0.5 * (soles[0].translation + soles[1].translation)
    com = pin.centerOfMass(model, data, q)
    assert com[2] - mid[2] == pytest.approx(spec.com_height_m, abs=COM_HEIGHT_TOL_M)
    # balanced: CoM above the midpoint of the soles
    np.testing.assert_allclose(com[:2], mid[:2], atol=1e-3)
    figures = urdf_gen.stance_figures(spec.name, urdf_gen.build(spec.name))
    assert figures["head_height_m"] == pytest.approx(spec.head_height_m, abs=COM_HEIGHT_TOL_M)
    assert spec.fall_base_height_m < figures["base_height_m"]


def test_hrp4_stance_and_straight_legs_match_facts():
    spec = load_robot("hrp4")
    assert spec.com_height_m == pytest.approx(0.74, abs=0.04)       # paper's lab: 0.70-0.78 m
    assert math.degrees(spec.initial_posture_rad["R_KNEE_P"]) == pytest.approx(50)
    model, data = _pin_model(spec)
    q = pin.neutral(model)
    pin.framesForwardKinematics(model, data, q)
    sole = data.oMf[model.getFrameId("r_sole")].translation
    assert -sole[2] == pytest.approx(0.792, abs=1e-3)                 # sole below the waist
    assert pin.centerOfMass(model, data, q)[2] - sole[2] == pytest.approx(0.813, abs=1e-3)
    knee = model.getJointId("R_KNEE_P")
    assert math.degrees(model.lowerPositionLimit[model.joints[knee].idx_q]) == pytest.approx(0.7)
    assert model.effortLimit[model.joints[knee].idx_v] == pytest.approx(243.0)


def test_op3_stance_matches_the_paper():
    spec = load_robot("op3")
    assert spec.com_height_m == pytest.approx(0.22, abs=0.002)
    model, data = _pin_model(spec)
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    assert -data.oMf[model.getFrameId("l_sole")].translation[2] == pytest.approx(0.279, abs=1e-6)


def test_defaults_copy_the_mpc_parameters_with_the_urdf_mass():
    """The paper's MPC parameters (DEFAULT_MPC), the URDF's mass, and the swing leg's momentum
    term measured on the robot in PyBullet (HRP-4; the paper's VH-IP has none, nor OP3's)."""
    swing_gain = {"hrp4": 0.0099, "op3": 0.0}
    for name in ROBOT_NAMES:
        spec = load_robot(name)
        assert DEFAULT_MPC[name].swing_zmp_gain_m_per_mps2 == 0.0
        assert spec.mpc_params() == replace(DEFAULT_MPC[name], mass_kg=spec.mass_kg,
                                            swing_zmp_gain_m_per_mps2=swing_gain[name])
        assert spec.urdf_path.is_absolute() and spec.urdf_path.exists()
        assert set(spec.initial_posture_rad) == set(spec.joint_names)
    assert load_robot("op3").planner["foot_distance_m"] == pytest.approx(0.09)
    assert load_robot("hrp4").planner["T_bar_s"] == pytest.approx(0.9)


def test_unknown_robot_lists_the_valid_names():
    with pytest.raises(ConfigError, match="hrp4, op3"):
        load_robot("atlas")


def test_committed_urdfs_are_what_the_generator_writes():
    assert urdf_gen.main(["--check"]) == 0

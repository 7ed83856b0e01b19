"""Loading a robot into PyBullet, placing it on its feet, and reading its whole-body state.

PyBullet's base pose is the pose of the base link's centre-of-mass frame; the
functions here convert to and from the URDF base link frame, which is what
Pinocchio and the controllers use.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import ConfigError
from ismpc.orchestrator.plant.actuators import Actuators, actuators_from_spec
from ismpc.robots import RobotSpec
from ismpc.orchestrator.plant.model_error import perturbed_urdf, scale_masses

# Torsional friction of the soles (PyBullet spinningFriction, m: friction torque about the contact
# normal per newton of normal force): none beyond what the contact points give. A flat rubber sole
# of l x w = 0.22 x 0.12 m under uniform pressure resists yaw with mu N times the mean distance of
# its points from the centre (0.067 m for HRP-4's sole); PyBullet's box-box contact puts four points
# at the corners, whose lateral friction already resists with up to mu N times the corner distance
# (0.125 m), more than the sole. An extra spinning friction would add to that.
SOLE_SPINNING_FRICTION_M = 0.0


@dataclass(frozen=True)
class RobotBody:
    """A robot loaded in one PyBullet client, with its index maps (link -1 is the base)."""

    body_id: int
    joint_index: dict[str, int]          # actuated joint name -> PyBullet joint index
    link_index: dict[str, int]           # link name -> PyBullet link index
    link_names: dict[int, str]           # inverse of link_index, with -1 -> base link
    masses_kg: np.ndarray                # mass of link i at index i + 1 (base at 0)
    base_inertial: tuple                 # (position, quaternion xyzw) of the base CoM frame
    foot_links: dict[str, int]           # "left"/"right" -> link carrying the sole collision box
    efforts_Nm: np.ndarray               # effort limit of each actuated joint, spec.joint_names order
    actuators: Actuators | None = None   # the drives (speed, torque-speed, friction); None: ideal

    @property
    def indices(self) -> list[int]:
        return list(self.joint_index.values())


def load_body(client, spec: RobotSpec, mass_scale: float = 1.0, trunk_com_offset_m: float = 0.0) -> RobotBody:
    """Load spec's URDF (inertias from the file, no self-collision, no velocity damping); with
    the model errors of plant/model_error.py (masses and inertias scaled, the trunk's CoM moved)."""
    flags = client.URDF_USE_INERTIA_FROM_FILE
    with perturbed_urdf(spec.urdf_path, spec.torso_link, trunk_com_offset_m) as urdf:
        body = client.loadURDF(urdf, flags=flags)
    scale_masses(client, body, mass_scale)
    joint_index, link_index, efforts, parents = {}, {spec.base_link: -1}, {}, {}
    for i in range(client.getNumJoints(body)):
        info = client.getJointInfo(body, i)
        link_index[info[12].decode()] = i
        parents[i] = info[16]
        if info[2] != client.JOINT_FIXED:
            joint_index[info[1].decode()] = i
            efforts[info[1].decode()] = info[10]
    if set(joint_index) != set(spec.joint_names):
        raise ConfigError(f"{spec.urdf_path}: joints {sorted(joint_index)} differ from the robot spec's "
                          f"{sorted(spec.joint_names)}; regenerate with python -m ismpc.robots.urdf_gen")
    joint_index = {name: joint_index[name] for name in spec.joint_names}
    masses = []
    for link in range(-1, client.getNumJoints(body)):
        masses.append(client.getDynamicsInfo(body, link)[0])
        client.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0)
    dyn = client.getDynamicsInfo(body, -1)
    feet = {side: parents[link_index[frame]]
            for side, frame in (("left", spec.left_sole_frame), ("right", spec.right_sole_frame))}
    for foot in feet.values():
        client.changeDynamics(body, foot, lateralFriction=1.0,
                              spinningFriction=SOLE_SPINNING_FRICTION_M)
    efforts_Nm = np.array([efforts[name] for name in spec.joint_names])
    drives = None
    if spec.actuators is not None:
        drives = actuators_from_spec(spec.actuators, spec.joint_names, efforts_Nm,
                                     f"robots/{spec.name}/robot.yaml")
        _apply_drives(client, body, [joint_index[j] for j in spec.joint_names], drives)
    return RobotBody(body, joint_index, link_index, {v: k for k, v in link_index.items()},
                     np.array(masses), (dyn[3], dyn[4]), feet, efforts_Nm, drives)


def _apply_drives(client, body: int, indices: list[int], drives: Actuators) -> None:
    """Speed limit and damping of each joint; its rotor inertia added to its child link about
    the joint axis (the diagonal of I_r a a^T in the link's inertial frame)."""
    for k, joint in enumerate(indices):
        axis_link = np.array(client.getJointInfo(body, joint)[13], float)
        info = client.getDynamicsInfo(body, joint)
        inertia, inertial_orn = np.array(info[2], float), info[4]
        rot = np.array(client.getMatrixFromQuaternion(inertial_orn)).reshape(3, 3)
        axis = rot.T @ (axis_link / np.linalg.norm(axis_link))
        # one property a call: PyBullet drops the inertia when it comes with the others
        client.changeDynamics(body, joint, maxJointVelocity=float(drives.no_load_speed_radps[k]))
        client.changeDynamics(body, joint, jointDamping=float(drives.damping_Nmsprad[k]))
        client.changeDynamics(body, joint,
                              localInertiaDiagonal=list(inertia + drives.rotor_inertia_kgm2[k] * axis ** 2))


def set_base_pose(client, robot: RobotBody, position_m, quat_xyzw) -> None:
    """Put the URDF base link frame at (position_m, quat_xyzw), at rest."""
    pos, orn = client.multiplyTransforms(position_m, quat_xyzw, *robot.base_inertial)
    client.resetBasePositionAndOrientation(robot.body_id, pos, orn)
    client.resetBaseVelocity(robot.body_id, [0, 0, 0], [0, 0, 0])


def base_pose(client, robot: RobotBody) -> tuple[np.ndarray, np.ndarray]:
    """(position m, quaternion xyzw) of the URDF base link frame."""
    com_pos, com_orn = client.getBasePositionAndOrientation(robot.body_id)
    inv_pos, inv_orn = client.invertTransform(*robot.base_inertial)
    pos, orn = client.multiplyTransforms(com_pos, com_orn, inv_pos, inv_orn)
    return np.array(pos), np.array(orn)


def place_at_base_pose(client, robot: RobotBody, spec: RobotSpec, position_m, quat_xyzw) -> None:
    """Initial posture at rest with the URDF base link frame at (position_m, quat_xyzw): the pose a
    whole-body IK computed for that posture with the soles on the ground."""
    for name, idx in robot.joint_index.items():
        client.resetJointState(robot.body_id, idx, spec.initial_posture_rad[name], 0.0)
    set_base_pose(client, robot, tuple(float(v) for v in position_m), tuple(float(v) for v in quat_xyzw))


def place_standing(client, robot: RobotBody, spec: RobotSpec, x_m: float, y_m: float,
                   yaw_rad: float, ground_z_m: float, lift_m: float = 0.0) -> None:
    """Initial posture at rest, midpoint of the soles at (x, y), soles on the ground at ground_z_m
    (lift_m above it), heading yaw_rad."""
    for name, idx in robot.joint_index.items():
        client.resetJointState(robot.body_id, idx, spec.initial_posture_rad[name], 0.0)
    set_base_pose(client, robot, (0, 0, 0), (0, 0, 0, 1))
    soles = [np.array(client.getLinkState(robot.body_id, robot.link_index[f],
                                          computeForwardKinematics=True)[4])
             for f in (spec.left_sole_frame, spec.right_sole_frame)]
    mid = 0.5 * (soles[0] + soles[1])          # in the base frame, base at the origin
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    offset = np.array([c * mid[0] - s * mid[1], s * mid[0] + c * mid[1], mid[2]])
    position = np.array([x_m, y_m, ground_z_m + lift_m]) - offset
    set_base_pose(client, robot, position, (0, 0, math.sin(yaw_rad / 2), math.cos(yaw_rad / 2)))


def whole_body_com(client, robot: RobotBody) -> tuple[np.ndarray, np.ndarray]:
    """Whole-body CoM position (m) and velocity (m/s), from the link masses and CoM states."""
    links = list(range(len(robot.masses_kg) - 1))
    states = client.getLinkStates(robot.body_id, links, computeLinkVelocity=1,
                                  computeForwardKinematics=1)
    base_pos, _ = client.getBasePositionAndOrientation(robot.body_id)
    base_vel, _ = client.getBaseVelocity(robot.body_id)
    pos = np.array([base_pos] + [st[0] for st in states])
    vel = np.array([base_vel] + [st[6] for st in states])
    m = robot.masses_kg
    return m @ pos / m.sum(), m @ vel / m.sum()

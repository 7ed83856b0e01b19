"""An HRP-4-class humanoid (24 actuated joints, 38.06 kg) from the figures of robots/README.md.

Frames: x forward, y left, z up; every joint frame is parallel to the waist
frame in the zero posture. Axes: yaw joints about +z, roll about +x, pitch
about +y, so a negative hip pitch swings the thigh forward, a positive knee
pitch folds the shank backward (flexion) and hip -a, knee 2a, ankle -a leaves
the foot flat under an upright torso.

Published lengths (m): hips at y = +/-0.0875 at the waist frame height, hip to
knee 0.358 with the knee 0.019 further inward, knee to ankle 0.3412, ankle to
sole 0.093 (sole 0.792 below the waist with straight legs), neck joint 1.423
above the sole, overall height 1.51. Mass breakdown (kg): waist 6.93, chest
7.91, each leg 7.44, each arm with hand 3.85, neck and head 0.64. The split of
a leg or an arm among its links, the arm lengths, the sole centre 0.012 m ahead
of the ankle and the efforts not listed in robots/README.md are assumptions of this model.
"""
from __future__ import annotations

import math

from .urdf_tree import Joint, Link, Robot, Shape

HIP_Y_M = 0.0875
THIGH_M = 0.358
KNEE_INWARD_M = 0.019
SHANK_M = 0.3412
ANKLE_TO_SOLE_M = 0.093
CHEST_JOINT_Z_M = 0.10            # chest pitch/yaw joints above the waist frame
NECK_Z_M = 1.423 - 0.792          # neck joint above the waist frame
HEAD_TOP_ABOVE_NECK_M = 1.51 - 1.423
SHOULDER_Y_M = 0.16
SHOULDER_Z_M = 0.38               # above the chest joint
UPPER_ARM_M = 0.24
SOLE_SIZE_M = (0.22, 0.12)
SOLE_FORWARD_M = 0.012            # sole centre ahead of the ankle axis (longer toe than heel)
STRAIGHT_COM_ABOVE_SOLE_M = 0.813

X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def _deg(lo: float, hi: float) -> tuple[float, float]:
    return math.radians(lo), math.radians(hi)


def _revolute(name, parent, child, xyz, axis, limits_deg, effort_Nm) -> Joint:
    lo, hi = _deg(*limits_deg)
    return Joint(name, parent, child, xyz, axis, lo, hi, effort_Nm, velocity_radps=20.0)


def _leg(robot: Robot, side: str) -> None:
    """Six leg joints and links; side 'R' or 'L' (left mirrored: y -> -y)."""
    s = -1.0 if side == "R" else 1.0
    p = side.lower()
    inward = -s * KNEE_INWARD_M
    robot.add(Link(f"{p}_hip_y_link", 0.60, (0, 0, 0.03), (0.08, 0.08, 0.06)),
              _revolute(f"{side}_HIP_Y", "base_link", f"{p}_hip_y_link", (0, s * HIP_Y_M, 0), Z,
                        (-45, 45), 100.0))
    robot.add(Link(f"{p}_hip_r_link", 0.90, (0, 0, 0), (0.10, 0.08, 0.08)),
              _revolute(f"{side}_HIP_R", f"{p}_hip_y_link", f"{p}_hip_r_link", (0, 0, 0), X,
                        (-25, 25), 200.0))
    thigh = (0.0, inward / 2, -THIGH_M / 2)
    robot.add(Link(f"{p}_thigh", 2.60, (0.0, inward / 2, -0.16), (0.11, 0.10, 0.30),
                   [Shape("box", (0.11, 0.10, 0.26), thigh)], "blue"),
              _revolute(f"{side}_HIP_P", f"{p}_hip_r_link", f"{p}_thigh", (0, 0, 0), Y,
                        (-77, 24), 200.0))
    robot.add(Link(f"{p}_shank", 1.60, (0, 0, -0.15), (0.09, 0.09, 0.30),
                   [Shape("box", (0.09, 0.09, 0.26), (0, 0, -SHANK_M / 2))], "blue"),
              _revolute(f"{side}_KNEE_P", f"{p}_thigh", f"{p}_shank", (0, inward, -THIGH_M), Y,
                        (0.7, 124.7), 243.0))
    robot.add(Link(f"{p}_ankle_p_link", 0.40, (0, 0, 0), (0.06, 0.06, 0.06)),
              _revolute(f"{side}_ANKLE_P", f"{p}_shank", f"{p}_ankle_p_link", (0, 0, -SHANK_M), Y,
                        (-56.7, 15.3), 163.0))
    sole_x, sole_y = SOLE_SIZE_M
    foot_h = 0.04
    sole = (SOLE_FORWARD_M, 0.0, -ANKLE_TO_SOLE_M)
    robot.add(Link(f"{p}_foot", 1.34, (SOLE_FORWARD_M, 0, -0.06), (sole_x, sole_y, 0.06),
                   [Shape("box", (sole_x, sole_y, foot_h), (sole[0], 0, sole[2] + foot_h / 2))],
                   "dark"),
              _revolute(f"{side}_ANKLE_R", f"{p}_ankle_p_link", f"{p}_foot", (0, 0, 0), X,
                        (-34, 34), 100.0))
    robot.add_frame(f"{p}_sole", f"{p}_foot", sole)


def _arm(robot: Robot, side: str) -> None:
    """Four arm joints and links (hand included in the forearm)."""
    s = -1.0 if side == "R" else 1.0
    p = side.lower()
    roll = (-95, 10) if side == "R" else (-10, 95)
    robot.add(Link(f"{p}_shoulder_p_link", 0.50, (0, 0, 0), (0.08, 0.08, 0.08)),
              _revolute(f"{side}_SHOULDER_P", "chest", f"{p}_shoulder_p_link",
                        (0, s * SHOULDER_Y_M, SHOULDER_Z_M), Y, (-170, 60), 80.0))
    robot.add(Link(f"{p}_shoulder_r_link", 0.60, (0, 0, -0.03), (0.07, 0.07, 0.08)),
              _revolute(f"{side}_SHOULDER_R", f"{p}_shoulder_p_link", f"{p}_shoulder_r_link",
                        (0, 0, 0), X, roll, 80.0))
    robot.add(Link(f"{p}_upper_arm", 1.20, (0, 0, -0.12), (0.07, 0.07, 0.22),
                   [Shape("box", (0.07, 0.07, 0.18), (0, 0, -0.12))], "grey"),
              _revolute(f"{side}_SHOULDER_Y", f"{p}_shoulder_r_link", f"{p}_upper_arm",
                        (0, 0, 0), Z, (-90, 90), 40.0))
    robot.add(Link(f"{p}_forearm", 1.55, (0, 0, -0.13), (0.06, 0.06, 0.28),
                   [Shape("box", (0.06, 0.06, 0.26), (0, 0, -0.14))], "grey"),
              _revolute(f"{side}_ELBOW_P", f"{p}_upper_arm", f"{p}_forearm",
                        (0, 0, -UPPER_ARM_M), Y, (-135, 5), 60.0))


def build() -> Robot:
    """The HRP-4-class tree; chest centre of mass still to be balanced by urdf_gen."""
    robot = Robot("hrp4", "base_link", {}, [])
    robot.add(Link("base_link", 6.93, (0, 0, 0.03), (0.16, 0.25, 0.12),
                   [Shape("box", (0.16, 0.25, 0.12), (0, 0, 0.03))], "grey"))
    _leg(robot, "R")
    _leg(robot, "L")
    robot.add(Link("chest_p_link", 0.40, (0, 0, 0), (0.08, 0.10, 0.06)),
              _revolute("CHEST_P", "base_link", "chest_p_link", (0, 0, CHEST_JOINT_Z_M), Y,
                        (-12, 30), 200.0))
    chest_h = NECK_Z_M - CHEST_JOINT_Z_M - 0.08
    robot.add(Link("chest", 7.51, (0, 0, 0.25), (0.20, 0.22, chest_h),
                   [Shape("box", (0.20, 0.22, chest_h), (0, 0, chest_h / 2))], "grey"),
              _revolute("CHEST_Y", "chest_p_link", "chest", (0, 0, 0), Z, (-35, 35), 100.0))
    robot.add_frame("torso", "chest", (0, 0, 0))
    robot.add(Link("neck_y_link", 0.10, (0, 0, 0), (0.05, 0.05, 0.05)),
              _revolute("NECK_Y", "chest", "neck_y_link", (0, 0, NECK_Z_M - CHEST_JOINT_Z_M), Z,
                        (-70, 70), 20.0))
    head_h = 0.12
    head_z = HEAD_TOP_ABOVE_NECK_M - head_h / 2
    robot.add(Link("head", 0.54, (0.01, 0, head_z), (0.14, 0.14, head_h),
                   [Shape("box", (0.14, 0.14, head_h), (0, 0, head_z))], "orange"),
              _revolute("NECK_P", "neck_y_link", "head", (0, 0, 0), Y, (-30, 25), 20.0))
    _arm(robot, "R")
    _arm(robot, "L")
    return robot

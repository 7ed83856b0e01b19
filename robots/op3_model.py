"""A ROBOTIS OP3-class humanoid (20 actuated joints, 3.147 kg) from the figures of robots/README.md.

Same axis convention as the HRP-4 model: yaw about +z, roll about +x, pitch
about +y; hip pitch -a, knee 2a, ankle pitch -a is a bent-knee stance with
flat feet. Published lengths (m): hips at y = +/-0.035, hip pitch to knee
0.11015, knee to ankle 0.110, ankle roll to sole 0.0305, waist to sole 0.279
in the zero posture; leg ranges +/-0.6 pi; actuators about 5 N m. The split of
the mass among the links, the arm and head geometry and the sole's 0.01 m
outward offset (soles 0.09 m apart, the paper's foot distance) are
assumptions of this model.
"""
from __future__ import annotations

import math

from .urdf_tree import Joint, Link, Robot, Shape

HIP_Y_M = 0.035
THIGH_M = 0.11015
SHANK_M = 0.110
ANKLE_TO_SOLE_M = 0.0305
HIP_BELOW_BASE_M = 0.279 - THIGH_M - SHANK_M - ANKLE_TO_SOLE_M
SOLE_SIZE_M = (0.127, 0.078)
SOLE_OUTWARD_M = 0.01
RANGE_RAD = 0.6 * math.pi
EFFORT_NM = 5.0

X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def _revolute(name, parent, child, xyz, axis) -> Joint:
    return Joint(name, parent, child, xyz, axis, -RANGE_RAD, RANGE_RAD, EFFORT_NM, 20.0)


def _leg(robot: Robot, p: str) -> None:
    """Six leg joints and links; p 'l' or 'r' (right mirrored: y -> -y)."""
    s = 1.0 if p == "l" else -1.0
    robot.add(Link(f"{p}_hip_yaw_link", 0.0243, (0, 0, -0.01), (0.03, 0.03, 0.03)),
              _revolute(f"{p}_hip_yaw", "base_link", f"{p}_hip_yaw_link", (0, s * HIP_Y_M, 0), Z))
    robot.add(Link(f"{p}_hip_roll_link", 0.1790, (0, 0, 0), (0.05, 0.05, 0.05)),
              _revolute(f"{p}_hip_roll", f"{p}_hip_yaw_link", f"{p}_hip_roll_link",
                        (0, 0, -HIP_BELOW_BASE_M), X))
    robot.add(Link(f"{p}_thigh", 0.1197, (0, 0, -0.055), (0.045, 0.05, 0.10),
                   [Shape("box", (0.045, 0.05, 0.07), (0, 0, -THIGH_M / 2))], "blue"),
              _revolute(f"{p}_hip_pitch", f"{p}_hip_roll_link", f"{p}_thigh", (0, 0, 0), Y))
    robot.add(Link(f"{p}_shank", 0.0400, (0, 0, -0.055), (0.045, 0.05, 0.10),
                   [Shape("box", (0.045, 0.05, 0.07), (0, 0, -SHANK_M / 2))], "blue"),
              _revolute(f"{p}_knee", f"{p}_thigh", f"{p}_shank", (0, 0, -THIGH_M), Y))
    robot.add(Link(f"{p}_ank_pitch_link", 0.1790, (0, 0, 0), (0.05, 0.05, 0.05)),
              _revolute(f"{p}_ank_pitch", f"{p}_shank", f"{p}_ank_pitch_link", (0, 0, -SHANK_M), Y))
    sole_x, sole_y = SOLE_SIZE_M
    foot_h = 0.01
    sole = (0.0, s * SOLE_OUTWARD_M, -ANKLE_TO_SOLE_M)
    robot.add(Link(f"{p}_foot", 0.0692, (0, s * SOLE_OUTWARD_M, -0.02), (sole_x, sole_y, 0.02),
                   [Shape("box", (sole_x, sole_y, foot_h), (sole[0], sole[1], sole[2] + foot_h / 2))],
                   "dark"),
              _revolute(f"{p}_ank_roll", f"{p}_ank_pitch_link", f"{p}_foot", (0, 0, 0), X))
    robot.add_frame(f"{p}_sole", f"{p}_foot", sole)


def _arm(robot: Robot, p: str) -> None:
    """Three arm joints and links."""
    s = 1.0 if p == "l" else -1.0
    robot.add(Link(f"{p}_sho_pitch_link", 0.0220, (0, 0, 0), (0.03, 0.03, 0.03)),
              _revolute(f"{p}_sho_pitch", "base_link", f"{p}_sho_pitch_link", (0, s * 0.082, 0.11), Y))
    robot.add(Link(f"{p}_upper_arm", 0.1660, (0, 0, -0.05), (0.04, 0.04, 0.11),
                   [Shape("box", (0.04, 0.04, 0.09), (0, 0, -0.055))], "grey"),
              _revolute(f"{p}_sho_roll", f"{p}_sho_pitch_link", f"{p}_upper_arm", (0, s * 0.016, 0), X))
    robot.add(Link(f"{p}_forearm", 0.0592, (0, 0, -0.06), (0.035, 0.035, 0.13),
                   [Shape("box", (0.035, 0.035, 0.11), (0, 0, -0.065))], "grey"),
              _revolute(f"{p}_el", f"{p}_upper_arm", f"{p}_forearm", (0, 0, -0.11), Y))


def build() -> Robot:
    """The OP3-class tree; body centre of mass still to be balanced by urdf_gen."""
    robot = Robot("op3", "base_link", {}, [])
    robot.add(Link("base_link", 1.2846, (0, 0, 0.05), (0.09, 0.13, 0.15),
                   [Shape("box", (0.09, 0.13, 0.15), (0, 0, 0.06))], "grey"))
    robot.add_frame("torso", "base_link", (0, 0, 0.06))
    robot.add(Link("head_pan_link", 0.0117, (0, 0, 0.01), (0.03, 0.03, 0.03)),
              _revolute("head_pan", "base_link", "head_pan_link", (0, 0, 0.135), Z))
    robot.add(Link("head", 0.1340, (0.01, 0, 0.03), (0.08, 0.10, 0.082),
                   [Shape("box", (0.08, 0.10, 0.082), (0, 0, 0.030))], "orange"),
              _revolute("head_tilt", "head_pan_link", "head", (0, 0, 0.025), Y))
    _arm(robot, "l")
    _arm(robot, "r")
    _leg(robot, "l")
    _leg(robot, "r")
    return robot

"""Flight attitude feedback: the swing feet targets turned against the body's measured pitch.

In a flight no force but gravity acts, so the legs' swing turns the whole body about its CoM
(the angular momentum is kept). The IK computes the joint targets for its own model, whose base
pitch is what the targets need; the real base pitches otherwise, and every sole then meets the
ground turned by the difference about the CoM: a body pitched 12 deg nose-up lands its sole toe-up
by 12 deg more, heel first. With the measured base pitch error e (measured less the IK model's,
nose-down positive, about the world y axis), the targets given to the IK are the wanted ones
turned by -gain e about the CoM target, so that the real soles, turned by e with the body, land
as wanted. Pitch about the world y axis: exact for a robot heading along x (the ramps of the
scenarios rise along x), close to it for small yaws.
"""
from __future__ import annotations

import math

import numpy as np

from ismpc.fmus.kinematics.swing import FootPose


def base_pitch_rad(quat_xyzw) -> float:
    """Pitch of a base orientation (quaternion x, y, z, w) about the world y axis, nose-down
    positive (rad), as in a Z-Y-X Euler decomposition."""
    x, y, z, w = (float(v) for v in quat_xyzw)
    return math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))


def turned_against_pitch(pose: FootPose, centre_m: np.ndarray, error_rad: float) -> FootPose:
    """pose turned about the world y axis through centre_m by -error_rad: its position about the
    centre, and its pitch (slope_rad is toe-up positive, so it grows by error_rad)."""
    c, s = math.cos(error_rad), math.sin(error_rad)
    dx, dz = pose.x_m - float(centre_m[0]), pose.z_m - float(centre_m[2])
    return FootPose(float(centre_m[0]) + c * dx - s * dz, pose.y_m, float(centre_m[2]) + s * dx + c * dz,
                    pose.yaw_rad, pose.slope_rad + error_rad)

"""Heel lift of the rear foot in late double support before a step down or in a crouch (toe-off).

Walking down a stair, the rear foot stays on the upper tread while the CoM moves forward and
down over the front foot on the lower tread; with the sole flat this asks the rear ankle for
more dorsiflexion than its limit, and the IK then misses the CoM. Lifting the heel, the sole
pivoting about its toe edge, which stays on the tread, relieves the ankle. A foot on its toe
edge can bear the centre of pressure only there: the heel stays down while the MPC's ZMP
(the moving constraint, sliding linearly from the rear footstep to the front one over the
double support, paper section 5.1) is still behind the rear toe edge, and lifting it earlier
tips the whole robot backward about that edge, the front foot unloaded (in PyBullet a lift
from the start of the double support rocked the robot by up to 10 deg and it fell on the
second step down). The pitch rises smoothly from 0 when the ZMP passes the toe edge to its
maximum at the end of the double support, where the foot lifts off from the tilted pose and
its swing brings the sole back flat for the landing.

The same holds on level ground in a deep crouch (``crouched``): with the CoM low and half a
stride ahead of the rear foot at the end of the double support, a flat rear sole again asks for
more dorsiflexion than the ankle has (HRP-4 crouching to 0.58 m at a 0.28 m stride: the IK
meets the ankle limit from about 0.64 m on).

The pitch is about the world y axis, represented as a (negative) ``slope_rad`` of the foot pose
(``swing.sole_rotation``): exact for feet heading along x, as on a staircase along x, and
close to the foot's own pitch for small yaws.
"""
from __future__ import annotations

import math

import numpy as np

from ismpc.fmus.kinematics.swing import FootPose, sole_rotation

# Largest heel lift (rad) and the smallest drop (m) from the rear footstep to the footstep it
# swings to that counts as a step down.
HEEL_LIFT_MAX_RAD = 0.30
STEP_DOWN_MIN_M = 0.01


def heel_lift_rad(t_s: float, start_s: float, end_s: float, max_rad: float = HEEL_LIFT_MAX_RAD) -> float:
    """Heel lift at t_s (rad): 0 at start_s, max_rad at end_s, smoothstep in between
    (zero rate at both ends, so that it joins the rest before and the swing after)."""
    if end_s <= start_s:
        return max_rad if t_s >= end_s else 0.0
    u = min(max((t_s - start_s) / (end_s - start_s), 0.0), 1.0)
    return max_rad * u * u * (3.0 - 2.0 * u)


def pivot_on_toe(pose: FootPose, lift_rad: float, foot_length_m: float) -> FootPose:
    """The sole pose with its heel lifted by lift_rad (rad) about its toe edge (foot_length_m
    ahead of the heel edge, the sole centre half-way): the toe edge keeps its place."""
    half = np.array([0.5 * foot_length_m, 0.0, 0.0])
    toe = pose.as_array()[:3] + sole_rotation(pose.yaw_rad, pose.slope_rad) @ half
    slope_rad = pose.slope_rad - lift_rad
    centre = toe - sole_rotation(pose.yaw_rad, slope_rad) @ half
    return FootPose(float(centre[0]), float(centre[1]), float(centre[2]), pose.yaw_rad, slope_rad)


def heel_lift_motion(pose: FootPose, t_s: float, start_s: float, end_s: float, foot_length_m: float,
                     max_rad: float = HEEL_LIFT_MAX_RAD) -> tuple[FootPose, np.ndarray]:
    """Heel-lifted pose at t_s and its rate of (x, y, z, yaw, slope) (m/s, rad/s)."""
    lifted = pivot_on_toe(pose, heel_lift_rad(t_s, start_s, end_s, max_rad), foot_length_m)
    if end_s <= start_s or not start_s < t_s < end_s:
        return lifted, np.zeros(5)
    dt_s = 1e-5
    ahead = pivot_on_toe(pose, heel_lift_rad(t_s + dt_s, start_s, end_s, max_rad), foot_length_m)
    return lifted, (ahead.as_array() - lifted.as_array()) / dt_s


def heel_lift_start_s(rear: FootPose, front_x_m: float, front_y_m: float, start_s: float, end_s: float,
                      foot_length_m: float) -> float | None:
    """Instant (s) in the double support [start_s, end_s] at which the ZMP, sliding linearly from
    the rear sole centre to the front footstep (x, y in m), passes the rear sole's toe edge
    (foot_length_m / 2 ahead of its centre along its heading); None when it stays on the rear
    sole (the front footstep is not ahead of the toe edge)."""
    ahead_m = ((front_x_m - rear.x_m) * math.cos(rear.yaw_rad) + (front_y_m - rear.y_m) * math.sin(rear.yaw_rad))
    fraction = 0.5 * foot_length_m / ahead_m if ahead_m > 0.0 else math.inf
    if not fraction < 1.0 or end_s <= start_s:
        return None
    return start_s + fraction * (end_s - start_s)


def steps_down(from_z_m: float, to_z_m: float) -> bool:
    """Whether the CoM moving from a tread at from_z_m onto one at to_z_m (m) steps down
    (stepping up, the rear leg is stretched, not bent: lifting its heel there made the
    climb worse in PyBullet)."""
    return from_z_m - to_z_m > STEP_DOWN_MIN_M and math.isfinite(to_z_m)


def crouched(rear_z_m: float, com_z_m: float, below_m: float) -> bool:
    """Whether the CoM at com_z_m (m) ends the double support less than below_m (m, the robot's
    crouch heel_lift_below_m) over the rear tread at rear_z_m (m): the rear leg is folded so far
    that its flat sole needs more ankle dorsiflexion than the joint allows."""
    return com_z_m - rear_z_m < below_m

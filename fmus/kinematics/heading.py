"""Heading correction: the yaw and the drift of the robot from the plan, taken out of the IK's world.

The MPC and the plan live in one world; the whole-body IK places the CoM and the feet there and
the joints copy its posture. A robot that yaws (a foot that slips about its vertical axis, the
body turning in a flight) keeps its joint angles, so from then on it runs the plan rotated by
that yaw about its stance foot and drifts sideways off the planned line. The measured yaw of the
stance sole against the IK's (the foot's landed pose) is that rotation, E. The IK's world is then
the plan's turned by -E about the stance foot: the swing foot, the CoM and the torso aim at the
plan's poses as the real, rotated, robot must reach them, and the next footstep lands where and
as the plan has it.

A foot also lands off its target (a running swing lands about 3 cm short of it at 0.67 m/s), and
the IK keeps it where it should have landed: the robot then runs the plan shifted by the sum of
those errors (0.3 m behind after 5 s of run_flat), which on uneven ground puts its feet on other
heights than planned. Given the stance sole's measured position, the correction also anchors it:
the stance foot's IK position is taken to the measured one in the plan's world, so the CoM
follows the MPC's and the next footstep lands on the plan's, in the world.

The map from the plan's world to the IK's is p -> pivot_ik + R(-E) (p - pivot_plan), yaw ->
yaw - E. E follows the measurement with a first-order filter (time constant time_constant_s);
each update pivots about the stance foot's IK position so that the map stays continuous there,
and pivot_plan, the plan-world point the stance foot's IK position stands for, follows the
measured sole position with the same filter. The swing's terrain clearance is still looked up at
the IK-world positions, a few centimetres from the plan's for the angles met (up to 5 deg over a
0.5 m stride).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.kinematics.swing import FootPose


@dataclass(frozen=True)
class HeadingCorrection:
    """Map from the plan's world to the IK's: a rotation by -yaw_rad taking pivot_plan_m (plan
    world, x y) to pivot_ik_m (IK world). The default is the identity."""

    yaw_rad: float = 0.0
    pivot_plan_m: tuple[float, float] = (0.0, 0.0)
    pivot_ik_m: tuple[float, float] = (0.0, 0.0)

    @property
    def is_identity(self) -> bool:
        return self.yaw_rad == 0.0 and self.pivot_plan_m == self.pivot_ik_m

    @staticmethod
    def _rotate(xy: np.ndarray, angle_rad: float) -> np.ndarray:
        """xy (x, y) turned by angle_rad about z."""
        c, s = math.cos(angle_rad), math.sin(angle_rad)
        return np.array([c * xy[0] - s * xy[1], s * xy[0] + c * xy[1]])

    def point(self, p: np.ndarray) -> np.ndarray:
        """A plan-world point (x, y[, z]) in the IK's world (z unchanged)."""
        p = np.asarray(p, dtype=float)
        if self.is_identity:
            return p
        out = p.copy()
        out[:2] = np.asarray(self.pivot_ik_m) + self._rotate(p[:2] - np.asarray(self.pivot_plan_m), -self.yaw_rad)
        return out

    def vector(self, v: np.ndarray) -> np.ndarray:
        """A plan-world vector (velocity, offset) in the IK's world (z unchanged)."""
        v = np.asarray(v, dtype=float)
        if self.yaw_rad == 0.0:
            return v
        out = v.copy()
        out[:2] = self._rotate(v[:2], -self.yaw_rad)
        return out

    def pose(self, pose: FootPose) -> FootPose:
        """A plan-world sole pose in the IK's world."""
        if self.is_identity:
            return pose
        x, y = self.point(np.array([pose.x_m, pose.y_m]))
        return replace(pose, x_m=float(x), y_m=float(y), yaw_rad=pose.yaw_rad - self.yaw_rad)

    def inverse_point(self, p_ik: np.ndarray) -> np.ndarray:
        """An IK-world point (x, y) in the plan's world."""
        p_ik = np.asarray(p_ik, dtype=float)[:2]
        return np.asarray(self.pivot_plan_m) + self._rotate(p_ik - np.asarray(self.pivot_ik_m), self.yaw_rad)

    def toward(self, measured_yaw_error_rad: float, stance_ik_m: np.ndarray, dt_s: float,
               time_constant_s: float, stance_measured_m: np.ndarray | None = None) -> HeadingCorrection:
        """The correction after dt_s of filtering toward the measured rotation (rad) of the robot
        from the IK's world, pivoting about the stance foot's IK position (x, y); with
        stance_measured_m, the stance sole's measured position (x, y, plan world), the stance foot
        is also filtered toward being there."""
        if time_constant_s <= 0.0:
            raise ConfigError(f"heading correction time_constant_s = {time_constant_s} s: give a positive time")
        share = min(1.0, dt_s / time_constant_s)
        error = math.remainder(measured_yaw_error_rad - self.yaw_rad, math.tau)
        yaw = self.yaw_rad + error * share
        pivot_ik = np.asarray(stance_ik_m, dtype=float)[:2]
        pivot_plan = self.inverse_point(pivot_ik)
        if stance_measured_m is not None:
            pivot_plan = pivot_plan + (np.asarray(stance_measured_m, dtype=float)[:2] - pivot_plan) * share
        return HeadingCorrection(yaw, (float(pivot_plan[0]), float(pivot_plan[1])),
                                 (float(pivot_ik[0]), float(pivot_ik[1])))

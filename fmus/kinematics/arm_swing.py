"""Arm swing in running: each shoulder swings opposite to its own leg, at the gait's frequency.

Paper section 7.2: "The arm swing is enforced by a dedicated arm controller; its frequency is
the same as the gait, while the amplitude is empirically assigned". The legs of a running
stride carry yaw angular momentum about the CoM (0.6 to 0.9 kg m^2/s for HRP-4 at 0.67 m/s, the
yaw row of Pinocchio's centroidal momentum map times the IK motion); nothing cancels it in a
flight, and without arm swing the body spins by up to 15 deg in each one. Here each shoulder
pitch is its stance angle plus gain_radpm times the sagittal separation of the feet (left sole
minus right sole along the heading, m): the left arm swings back while the left foot is ahead,
the right arm forward. Off running steps the shoulders hold their stance angles. The joints
move toward those angles at most max_rate_radps; the whole-body IK does not move them (it used
the arms to shift the CoM, at up to the shoulders' 80 N m in a flight).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.kinematics.swing import FootPose


@dataclass(frozen=True)
class ArmSwing:
    left_joint: str          # shoulder pitch joints (positive: arm backward)
    right_joint: str
    gain_radpm: float        # shoulder pitch per m of sagittal foot separation, rad/m
    max_rate_radps: float = 5.0

    def __post_init__(self) -> None:
        if not (self.gain_radpm >= 0.0 and self.max_rate_radps > 0.0):
            raise ConfigError(f"arm swing needs gain_radpm >= 0 and max_rate_radps > 0, got {self}")

    def offsets_rad(self, left: FootPose, right: FootPose) -> tuple[float, float]:
        """(left, right) shoulder pitch offsets from the stance angles, rad, for these soles."""
        heading = math.atan2(math.sin(left.yaw_rad) + math.sin(right.yaw_rad),
                             math.cos(left.yaw_rad) + math.cos(right.yaw_rad))
        ahead_m = ((left.x_m - right.x_m) * math.cos(heading) + (left.y_m - right.y_m) * math.sin(heading))
        return self.gain_radpm * ahead_m, -self.gain_radpm * ahead_m

    def toward(self, current_rad: float, wanted_rad: float, delta_s: float) -> float:
        """current_rad moved toward wanted_rad by at most max_rate_radps * delta_s."""
        limit = self.max_rate_radps * delta_s
        return current_rad + min(max(wanted_rad - current_rad, -limit), limit)

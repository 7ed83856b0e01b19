"""Per-physics-step statistics of a PyBullet run, for judging it (never a controller input).

- Drives: the highest |joint velocity| / no-load speed, |torque| / stall torque and driving
  power (torque times velocity when both have one sign), each with the joint that set it.
- Contact: of the physics steps in which the plan has a foot on the ground, the share in which
  that foot carries no normal force (a chattering or lost contact), counted per foot, overall and
  apart for the supports of walking (standing, walking steps, double supports) and of running
  (the single support of a step that a flight follows, whose touchdown is an impact).
"""
from __future__ import annotations

import math

import numpy as np

from ismpc.orchestrator.plant.actuators import Actuators


class PlantStats:
    """Accumulates over a run; the plant calls joint() and contact() once per physics step."""

    def __init__(self, joints: tuple[str, ...], drives: Actuators | None, efforts_Nm: np.ndarray) -> None:
        self.joints = joints
        self.speed_limit = (drives.no_load_speed_radps if drives is not None
                            else np.full(len(joints), math.inf))
        self.stall_Nm = drives.stall_torque_Nm if drives is not None else np.asarray(efforts_Nm, float)
        self.peak_speed_ratio = (0.0, "")
        self.peak_torque_ratio = (0.0, "")
        self.peak_power_W = (0.0, "")
        # physics steps x feet the plan has on the ground, and of those the ones without normal
        # force, on walking supports [0] and running ones [1]
        self.supported_steps = [0, 0]
        self.zero_force_steps = [0, 0]

    def joint(self, velocities_radps: np.ndarray, torques_Nm: np.ndarray) -> None:
        speed = np.abs(velocities_radps) / self.speed_limit
        torque = np.abs(torques_Nm) / self.stall_Nm
        power = velocities_radps * torques_Nm      # driving power: where it is > 0
        if speed.max() > self.peak_speed_ratio[0]:
            i = int(speed.argmax())
            self.peak_speed_ratio = (float(speed[i]), self.joints[i])
        if torque.max() > self.peak_torque_ratio[0]:
            i = int(torque.argmax())
            self.peak_torque_ratio = (float(torque[i]), self.joints[i])
        if power.max() > self.peak_power_W[0]:
            i = int(power.argmax())
            self.peak_power_W = (float(power[i]), self.joints[i])

    def contact(self, left_N: float, right_N: float, planned: tuple[bool, bool] | None,
                running: bool = False) -> None:
        """One physics step's normal forces (N) against the plan's (left, right) on the ground
        (None: not known); running: the support is a running step's."""
        if planned is None:
            return
        for on_ground, force_N in zip(planned, (left_N, right_N)):
            if on_ground:
                self.supported_steps[running] += 1
                self.zero_force_steps[running] += force_N <= 0.0

    def metrics(self) -> dict:
        return {
            "peak_joint_speed_ratio": self.peak_speed_ratio[0] if math.isfinite(self.peak_speed_ratio[0]) else None,
            "peak_joint_speed_joint": self.peak_speed_ratio[1] or None,
            "peak_joint_torque_ratio": self.peak_torque_ratio[0],
            "peak_joint_torque_joint": self.peak_torque_ratio[1] or None,
            "peak_joint_power_W": self.peak_power_W[0],
            "peak_joint_power_joint": self.peak_power_W[1] or None,
            "zero_force_support_fraction": _share(sum(self.zero_force_steps), sum(self.supported_steps)),
            "zero_force_walking_support_fraction": _share(self.zero_force_steps[0], self.supported_steps[0]),
            "zero_force_running_support_fraction": _share(self.zero_force_steps[1], self.supported_steps[1]),
        }


def _share(count: int, total: int) -> float | None:
    return count / total if total else None

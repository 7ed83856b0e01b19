"""SensorReadings: one control period's sensor signals, the state estimator's input.

The encoders, the waist IMU and the two ankle force/torque sensors (what they measure, and
their noise and delay on the PyBullet plant: ismpc.orchestrator.plant.sensors).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SensorReadings:
    """The sensors at t_s. Arrays are read-only numpy arrays."""

    t_s: float
    joint_positions_rad: np.ndarray           # encoders, spec.joint_names order
    joint_velocities_radps: np.ndarray
    imu_orientation_quat_xyzw: np.ndarray     # base link frame in the world
    imu_angular_velocity_radps: np.ndarray    # base frame
    imu_specific_force_mps2: np.ndarray       # base frame: acceleration - gravity (+g up at rest)
    left_force_N: np.ndarray                  # ground on the left foot, sole frame, period mean
    right_force_N: np.ndarray
    left_cop_m: np.ndarray                    # (x, y) on the left sole, sole frame; NaN without force
    right_cop_m: np.ndarray

    def force_N(self, side: str) -> np.ndarray:
        return self.left_force_N if side == "left" else self.right_force_N

    def cop_m(self, side: str) -> np.ndarray:
        return self.left_cop_m if side == "left" else self.right_cop_m

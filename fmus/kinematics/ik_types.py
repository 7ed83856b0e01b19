"""Data of the whole-body IK: task weights, targets, errors, kinematics and results.

Positions in m, rotations in rad, Jacobians with nv columns in LOCAL_WORLD_ALIGNED
(linear velocity of the frame origin and angular velocity, both in world axes).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class IkWeights:
    """Task weights of the least-squares cost (per m^2 or rad^2 of error)."""

    com: float = 1.0
    foot_position: float = 10.0
    foot_rotation: float = 1.0
    torso: float = 0.1
    waist: float = 0.001        # base (waist) link orientation, when the IK has a waist frame
    posture: float = 1e-4       # null-space pull toward the reference posture; also regularises dq
    damping: float = 1e-6       # constant Levenberg-Marquardt damping
    error_damping: float = 1.0  # adds error_damping * (1/2) e^T W e to the damping (Sugihara 2011)
    max_step_rad: float = 0.5   # cap on |dq| per iteration (keeps the linearisation valid)


@dataclass(frozen=True)
class IkTargets:
    """Where the tasks should be: CoM (m), sole poses and torso rotation in the world frame."""

    com_position_m: np.ndarray
    left_sole_in_world: pin.SE3
    right_sole_in_world: pin.SE3
    torso_rotation_in_world: np.ndarray
    posture_rad: np.ndarray | None = None   # actuated joints, solver order; None: solver's reference
    waist_rotation_in_world: np.ndarray | None = None   # None: the torso's target rotation
    left_weight: float = 1.0     # scale of the left sole task weights (a swing foot may yield)
    right_weight: float = 1.0
    fixed_joints: tuple[int, ...] = ()   # actuated joints (solver order) the IK leaves where they are


@dataclass(frozen=True)
class TaskErrors:
    """Norm of each task error: m for positions, rad for rotations and the posture."""

    com_m: float
    left_sole_m: float
    left_sole_rad: float
    right_sole_m: float
    right_sole_rad: float
    torso_rad: float
    posture_rad: float
    waist_rad: float = 0.0

    @property
    def max_position_m(self) -> float:
        return max(self.com_m, self.left_sole_m, self.right_sole_m)

    @property
    def max_rotation_rad(self) -> float:
        return max(self.left_sole_rad, self.right_sole_rad, self.torso_rad, self.waist_rad)


@dataclass(frozen=True)
class TaskKinematics:
    """Task quantities at one configuration and their Jacobians (rows x nv)."""

    com_m: np.ndarray
    com_jacobian: np.ndarray
    left_sole: pin.SE3
    left_sole_jacobian: np.ndarray    # 6 x nv: linear (world), angular (world)
    right_sole: pin.SE3
    right_sole_jacobian: np.ndarray
    torso_rotation: np.ndarray
    torso_jacobian: np.ndarray        # 3 x nv angular (world)
    waist_rotation: np.ndarray | None = None   # base link; None when the IK has no waist task
    waist_jacobian: np.ndarray | None = None   # 3 x nv angular (world)


@dataclass(frozen=True)
class IkResult:
    q: np.ndarray
    errors: TaskErrors
    iterations: int
    converged: bool
    kinematics: TaskKinematics   # at q, with Jacobians

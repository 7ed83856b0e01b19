"""Kinematic controller: swing foot trajectories and whole-body inverse kinematics (Pinocchio)."""
from ismpc.fmus.kinematics.controller import ControllerOutput, KinematicController, PhaseInfo
from ismpc.fmus.kinematics.ik import IkTargets, IkWeights, TaskErrors, WholeBodyIk
from ismpc.fmus.kinematics.swing import FootPose, SwingTrajectory, plan_swing, retarget_swing

__all__ = ["ControllerOutput", "FootPose", "IkTargets", "IkWeights", "KinematicController", "PhaseInfo",
           "SwingTrajectory", "TaskErrors", "WholeBodyIk", "plan_swing", "retarget_swing"]

"""Footstep planner (paper section 6): velocity-driven plans and explicit footstep lists."""
from .commands import CommandSchedule, VelocityCommand
from .elevation import ElevationMap
from .explicit import FootstepSpec, explicit_plan
from .params import PlannerParams, hrp4_planner_params, op3_planner_params
from .stance import StartFeet
from .step_timing import StepTiming, step_timing
from .velocity_planner import VelocityPlanner
from .window import current_index, support_at, window

__all__ = [
    "CommandSchedule", "ElevationMap", "FootstepSpec", "PlannerParams", "StartFeet", "StepTiming",
    "VelocityCommand", "VelocityPlanner", "current_index", "explicit_plan", "hrp4_planner_params",
    "op3_planner_params", "step_timing", "support_at", "window",
]

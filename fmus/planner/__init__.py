"""Footstep planner (paper section 6): velocity-driven plans and explicit footstep lists."""
from ismpc.fmus.planner.commands import CommandSchedule, VelocityCommand
from ismpc.fmus.planner.elevation import ElevationMap
from ismpc.fmus.planner.explicit import FootstepSpec, explicit_plan
from ismpc.fmus.planner.params import PlannerParams, hrp4_planner_params, op3_planner_params
from ismpc.fmus.planner.stance import StartFeet
from ismpc.fmus.planner.step_timing import StepTiming, step_timing
from ismpc.fmus.planner.velocity_planner import VelocityPlanner
from ismpc.fmus.planner.window import current_index, support_at, window

__all__ = [
    "CommandSchedule", "ElevationMap", "FootstepSpec", "PlannerParams", "StartFeet", "StepTiming",
    "VelocityCommand", "VelocityPlanner", "current_index", "explicit_plan", "hrp4_planner_params",
    "op3_planner_params", "step_timing", "support_at", "window",
]

"""Views of a plan at a time: the current step, the feet on the ground, the preview window.

The C++ core computes them (fmus/native/src/planner/window.cpp, through ismpc._native).
"""
from __future__ import annotations

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.planner._convert import core, plan_in, plan_out


def current_index(plan: Plan, t_s: float) -> int:
    """Index of the step under way at t_s (s): the last footstep with start_s <= t_s.

    A final stand (a stance ending the plan, transition_s = 0) lasts for ever; any other
    plan that ends before t_s raises PlanError.
    """
    return core.current_index(plan_in(plan), t_s)


def support_at(plan: Plan, t_s: float) -> tuple[Footstep, ...]:
    """The footsteps on the ground at t_s per the plan's timing (plan.py's convention).

    The current support, plus the next footstep during a walking double support (it touched
    down when the transition began). Replace their positions with the actual landings and
    pass them to VelocityPlanner.plan to replan.
    """
    first, end = core.support_at(plan_in(plan), t_s)
    return plan.footsteps[first:end]


def window(plan: Plan, t_s: float, horizon_s: float) -> Plan:
    """The footsteps from the current support on that cover [t_s, t_s + horizon_s].

    Holds every step overlapping the interval and the footstep after the last of them (the
    target of its transition), when the plan has it. A final standing footstep is stretched
    to reach t_s + horizon_s.
    """
    return plan_out(core.window(plan_in(plan), t_s, horizon_s))

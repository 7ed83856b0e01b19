"""Views of a plan at a time: the current step, the feet on the ground, the preview window."""
from __future__ import annotations

from dataclasses import replace

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.common.plan import Footstep, Plan

_EPS_S = 1e-9


def _is_final_stand(plan: Plan, index: int) -> bool:
    """A stand that ends a plan: its last footstep, a stance with no transition after it."""
    f = plan.footsteps[index]
    return index == len(plan.footsteps) - 1 and f.side == "both" and f.transition_s == 0.0


def current_index(plan: Plan, t_s: float) -> int:
    """Index of the step under way at t_s (s): the last footstep with start_s <= t_s.

    A final stand (a stance ending the plan, transition_s = 0) lasts for ever; any other
    plan that ends before t_s raises PlanError.
    """
    fs = plan.footsteps
    if t_s < fs[0].start_s - _EPS_S:
        raise PlanError(f"t_s = {t_s:.4f} s is before the plan starts ({fs[0].start_s:.4f} s)")
    j = 0
    while j + 1 < len(fs) and fs[j + 1].start_s <= t_s + _EPS_S:
        j += 1
    if t_s > fs[j].end_s + _EPS_S and not _is_final_stand(plan, j):
        raise PlanError(
            f"the plan ends at {fs[-1].end_s:.4f} s, before t_s = {t_s:.4f} s: replan further ahead "
            f"(planner.preview_horizon_s) or end explicit footstep lists with a stand")
    return j


def support_at(plan: Plan, t_s: float) -> tuple[Footstep, ...]:
    """The footsteps on the ground at t_s per the plan's timing (plan.py's convention).

    The current support, plus the next footstep during a walking double support (it touched
    down when the transition began). Replace their positions with the actual landings and
    pass them to VelocityPlanner.plan to replan.
    """
    j = current_index(plan, t_s)
    f = plan.footsteps[j]
    in_transition = t_s >= f.start_s + f.single_support_s - _EPS_S
    if f.mode == "walk" and in_transition and j + 1 < len(plan.footsteps):
        return (f, plan.footsteps[j + 1])
    return (f,)


def window(plan: Plan, t_s: float, horizon_s: float) -> Plan:
    """The footsteps from the current support on that cover [t_s, t_s + horizon_s].

    Holds every step overlapping the interval and the footstep after the last of them (the
    target of its transition), when the plan has it. A final standing footstep is stretched
    to reach t_s + horizon_s.
    """
    if not horizon_s >= 0:
        raise PlanError(f"horizon_s must be >= 0, got {horizon_s!r}")
    fs = plan.footsteps
    j = current_index(plan, t_s)
    end_s = t_s + horizon_s
    k = j
    while k + 1 < len(fs) and fs[k + 1].start_s <= end_s + _EPS_S:
        k += 1
    selected = list(fs[j: min(k + 2, len(fs))])
    last_index = j + len(selected) - 1
    last = selected[-1]
    if last.end_s < end_s - _EPS_S:
        if not _is_final_stand(plan, last_index):
            raise PlanError(
                f"the plan ends at {last.end_s:.4f} s, before the window end {end_s:.4f} s: "
                f"plan with planner.preview_horizon_s >= {horizon_s} s")
        selected[-1] = replace(last, single_support_s=end_s - last.start_s - last.transition_s)
    return Plan(tuple(selected))

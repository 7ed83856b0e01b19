"""Which foot is on the ground, which swings, and toward which footstep, from a plan's timing.

Timing convention of ``ismpc.fmus.common.plan``: step j is a single support on
footstep j (side s_j) from start_s for single_support_s, then a transition of
transition_s: double support (walk) or flight (run).

- Single support of step j: foot s_j is on the ground; the other foot is in the
  air toward footstep j + 1, landing at the start of the transition (walk) or at
  the end of the step (run).
- Double support of step j: both feet on the ground.
- Flight of step j: both feet in the air. The other foot still lands on footstep
  j + 1 at the end of the step; foot s_j lifts off at the start of the flight
  and is already on its way to footstep j + 2 (its own swing of step j + 1), so
  its trajectory is one smooth curve through the next single support.
- A stance footstep (side "both"), any time before the plan's first step and after
  its last one: both feet on the ground.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from ismpc.fmus.common.plan import Footstep, Plan

Foot = Literal["left", "right"]
OTHER: dict[str, Foot] = {"left": "right", "right": "left"}
TIME_TOLERANCE_S = 1e-9


@dataclass(frozen=True)
class FootSchedule:
    """What one foot does at a given time (s). target_index: plan index of the landing footstep."""

    in_air: bool
    liftoff_s: float = 0.0
    touchdown_s: float = 0.0
    target_index: int | None = None   # None: no later footstep in the plan (land where it lifted off)


@dataclass(frozen=True)
class GaitSchedule:
    step_index: int
    phase: Literal["single", "double", "flight"]
    support: Literal["left", "right", "both", "none"]
    left: FootSchedule
    right: FootSchedule
    phase_end_s: float = math.inf   # when the current phase ends (s)

    def foot(self, side: Foot) -> FootSchedule:
        return self.left if side == "left" else self.right


def current_step_index(plan: Plan, t_s: float) -> int | None:
    """Index of the step containing t_s (start_s <= t < end_s), 0 before the plan, None after it."""
    steps = plan.footsteps
    if t_s < steps[0].start_s:
        return 0
    for index, step in enumerate(steps):
        if t_s < step.end_s:
            return index
    return None


def landing_time_s(step: Footstep) -> float:
    """When footstep j + 1 touches the ground, given step j."""
    single_end_s = step.start_s + step.single_support_s
    return single_end_s if step.mode == "walk" else step.end_s


def gait_schedule(plan: Plan, t_s: float) -> GaitSchedule:
    """Foot contacts and swings at t_s from the plan timing.

    A phase boundary within TIME_TOLERANCE_S after t_s counts as reached, so ticks
    computed as k * delta_s land on the boundaries despite rounding.
    """
    t_s = t_s + TIME_TOLERANCE_S
    steps = plan.footsteps
    j = current_step_index(plan, t_s)
    ground = FootSchedule(in_air=False)
    if j is None:
        return GaitSchedule(len(steps), "double", "both", ground, ground)
    if t_s < steps[0].start_s:   # the plan has not started: stand
        return GaitSchedule(0, "double", "both", ground, ground, steps[0].start_s)
    step = steps[j]
    single_end_s = step.start_s + step.single_support_s
    phase_end_s = single_end_s if t_s < single_end_s else step.end_s
    if step.side == "both":
        phase = "single" if t_s < single_end_s else "double"
        return GaitSchedule(j, phase, "both", ground, ground, phase_end_s)
    support: Foot = step.side
    has_next = j + 1 < len(steps)
    toward_next = FootSchedule(True, step.start_s, landing_time_s(step), j + 1 if has_next else None)
    if t_s < single_end_s:
        feet = {support: ground, OTHER[support]: toward_next}
        return GaitSchedule(j, "single", support, feet["left"], feet["right"], phase_end_s)
    if step.mode == "walk":
        return GaitSchedule(j, "double", "both", ground, ground, phase_end_s)
    # flight: the support foot lifts off toward footstep j + 2
    if j + 2 < len(steps):
        ahead = FootSchedule(True, single_end_s, landing_time_s(steps[j + 1]), j + 2)
    else:
        ahead = FootSchedule(True, single_end_s, step.end_s + step.end_s - step.start_s, None)
    feet = {support: ahead, OTHER[support]: toward_next}
    return GaitSchedule(j, "flight", "none", feet["left"], feet["right"], phase_end_s)

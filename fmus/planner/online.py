"""The velocity-driven planner run online, as a robot gets its command: shared by planner.fmu and
the in-process chain (ismpc.orchestrator.cosim.inprocess_chain.PlannerStage), so that both plan alike.

Causal commands: the planner knows the commands received so far, each from the time it was
received (ReceivedCommands), never the ones to come; the plan's later steps follow the last
one. Replanning at t (OnlinePlanner.replan) keeps the footsteps on the ground at t
(support_at), which a caller may move to where they landed, and before them the
overhang_margin_steps footsteps already walked, as they are in the plan (they landed, so
nothing moves them any more): the reference CoM height of the regenerated steps blends
back from an overhang over the steps behind as well as over those ahead (com_height.py).
Every later footstep is regenerated from the last footstep on the ground.
"""
from __future__ import annotations

from typing import Callable

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.planner import (CommandSchedule, StartFeet, VelocityCommand, VelocityPlanner,
                                current_index, support_at)

_EPS_S = 1e-12


def same_command(a: VelocityCommand, b: VelocityCommand) -> bool:
    """True when two commands ask for the same motion (their times aside)."""
    return (a.vx_mps, a.vy_mps, a.yaw_rate_radps, a.com_height_m) == \
        (b.vx_mps, b.vy_mps, b.yaw_rate_radps, b.com_height_m)


class ReceivedCommands:
    """The commands received so far; a command that differs from the last one starts at the
    time it is received (t_s of the VelocityCommand given to receive)."""

    def __init__(self, first: VelocityCommand) -> None:
        self.commands = [first]
        self.schedule = CommandSchedule(self.commands)

    def receive(self, command: VelocityCommand) -> bool:
        """Take the command in force at command.t_s (s); True when it is a new one."""
        last = self.commands[-1]
        if same_command(command, last):
            return False
        if command.t_s <= last.t_s + _EPS_S:   # a schedule's times increase strictly
            self.commands[-1] = command
        else:
            self.commands.append(command)
        self.schedule = CommandSchedule(self.commands)
        return True


MoveFeet = Callable[[tuple[Footstep, ...]], tuple[Footstep, ...]]


def with_support_moved(plan: Plan, t_s: float, move_support: MoveFeet) -> Plan:
    """The plan with its support footsteps at t_s (s) mapped by move_support (to where they
    landed), every other footstep unchanged: an explicit plan follows its landings so."""
    j = current_index(plan, t_s)
    end = j + len(support_at(plan, t_s))
    steps = plan.footsteps
    return Plan(steps[:j] + tuple(move_support(steps[j:end])) + steps[end:])


class OnlinePlanner:
    """A velocity-driven plan replanned online from the feet on the ground.

    planner: the core; start: the standing feet at t0_s (s); first: the command at t0_s.
    keep_history: True keeps every footstep walked in `plan` (plan indices stay valid for
    a caller that counts in them, as the MPC in-process does); False keeps only the
    overhang_margin_steps footsteps before the support (planner.fmu, whose outputs are a
    window from the current support).
    """

    def __init__(self, planner: VelocityPlanner, t0_s: float, start: StartFeet,
                 first: VelocityCommand, keep_history: bool = False) -> None:
        self.planner = planner
        self.commands = ReceivedCommands(first)
        self.keep_history = keep_history
        self.plan = planner.plan_from_standing(t0_s, start, self.commands.schedule)

    @property
    def terrain_stop(self):
        """The first footstep of the current plan that the terrain refused (a TerrainStop of
        ismpc.fmus.planner.reach), None when the plan goes where the commands ask."""
        return self.planner.stops[0] if self.planner.stops else None

    @property
    def history_steps(self) -> int:
        return int(self.planner.params.overhang_margin_steps)

    def kept(self, t_s: float) -> tuple[int, int, int]:
        """Indices in plan of what a replan at t_s keeps: (first, current, end): the history
        footsteps plan[first:current], then the support at t_s plan[current:end] (its last
        footstep is the last one on the ground)."""
        j = current_index(self.plan, t_s)
        return max(j - self.history_steps, 0), j, j + len(support_at(self.plan, t_s))

    def replan(self, t_s: float, move_support: MoveFeet | None = None) -> Plan:
        """Replan at t_s (s) with the commands received so far; move_support maps the support
        footsteps to where they landed (None: as planned). Returns the new plan."""
        first, j, end = self.kept(t_s)
        steps = self.plan.footsteps
        support = steps[j:end] if move_support is None else tuple(move_support(steps[j:end]))
        new = self.planner.plan(t_s, steps[first:j] + support, self.commands.schedule)
        self.plan = Plan((steps[:first] if self.keep_history else ()) + new.footsteps)
        return self.plan

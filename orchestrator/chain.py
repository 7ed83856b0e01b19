"""The controller chain called in-process: planner -> MPC (-> kinematics), one tick at a time.

The same chain runs through FMUs in the co-simulation; this in-process form is the reference
the FMU route is compared with, and the fast path for the point-mass plant.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..fmus.common.plan import Plan
from ..fmus.mpc import ComState, IsMpc, MpcOutput
from ..fmus.planner import (CommandSchedule, FootstepSpec, StartFeet, VelocityCommand, VelocityPlanner,
                            explicit_plan)
from .config import RunConfig

_EPS_S = 1e-9


def command_schedule(cfg: RunConfig) -> CommandSchedule | None:
    if cfg.scenario.command is None:
        return None
    return CommandSchedule(tuple(
        VelocityCommand(c.t_s, c.vx_mps, c.vy_mps, c.yaw_rate_radps, c.com_height_m)
        for c in cfg.scenario.command))


@dataclass
class PlannerStage:
    """Footstep plan of a scenario: velocity-driven (replanned at each touchdown from where the
    feet landed) or an explicit list."""

    cfg: RunConfig

    def __post_init__(self) -> None:
        sc = self.cfg.scenario
        self.commands = command_schedule(self.cfg)
        self.velocity = VelocityPlanner(self.cfg.planner, sc.terrain) if self.commands else None
        start = StartFeet(0.0, 0.0, 0.0)
        if self.velocity is not None:
            self.plan = self.velocity.plan_from_standing(0.0, start, self.commands)
        else:
            specs = [FootstepSpec(f.x_m, f.y_m, f.single_support_s, f.transition_s, f.mode, f.yaw_rad,
                                  f.com_height_m) for f in sc.footsteps]
            self.plan = explicit_plan(specs, start, sc.terrain, self.cfg.planner)
        self.replans = 0


    def on_touchdown(self, t_s: float, out: MpcOutput) -> bool:
        """Record where the feet landed; with a command, replan from there. True when replanned."""
        landed = {int(i): xy for i, xy in zip(out.footstep_indices, out.footsteps_m[:, :2])
                  if i < out.next_footstep_index}
        steps = list(self.plan.footsteps)
        for i, xy in landed.items():
            if steps[i].side != "both":
                steps[i] = replace(steps[i], x_m=float(xy[0]), y_m=float(xy[1]))
        last = out.next_footstep_index - 1
        if self.velocity is None:
            self.plan = Plan(tuple(steps))
            return False
        support = steps[max(last - 2, 0):last + 1]
        self.plan = self.velocity.plan(t_s, support, self.commands)
        # keep the history so that plan indices stay valid for logging and the kinematics
        head = steps[:max(last - 2, 0)]
        self.plan = Plan(tuple(head) + self.plan.footsteps)
        self.replans += 1
        return True

    def commanded_vx_mps(self, t_s: float) -> float:
        return float(self.commands.at(t_s).vx_mps) if self.commands else float("nan")


class InProcessChain:
    """Planner and MPC cores in this process. tick() returns the MPC output for the CoM state."""

    def __init__(self, cfg: RunConfig) -> None:
        self.cfg = cfg
        self.planner = PlannerStage(cfg)
        self.mpc = IsMpc(cfg.mpc)
        self._next_index: int | None = None

    @property
    def plan(self) -> Plan:
        return self.planner.plan

    def tick(self, t_s: float, com: ComState, swing_foot_xy: np.ndarray | None = None) -> tuple[MpcOutput, bool]:
        out = self.mpc.step(t_s, com, self.planner.plan, swing_foot_xy)
        replanned = False
        if self._next_index is not None and out.next_footstep_index > self._next_index:
            replanned = self.planner.on_touchdown(t_s, out)
        self._next_index = out.next_footstep_index
        return out, replanned

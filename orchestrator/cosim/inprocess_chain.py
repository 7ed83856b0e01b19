"""The controller chain called in-process: planner -> MPC (-> kinematics), one tick at a time.

The same chain runs through FMUs in the co-simulation; this in-process form is the reference
the FMU route is compared with, and the fast path for the point-mass plant.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ismpc.fmus.common.plan import Plan
from ismpc.fmus.planner.online import OnlinePlanner
from ismpc.fmus.planner.reach import TerrainStop
from ismpc.fmus.mpc import ComState, IsMpc, MpcOutput
from ismpc.fmus.planner import (CommandSchedule, FootstepSpec, StartFeet, VelocityCommand, VelocityPlanner,
                            explicit_plan)
from ismpc.orchestrator.config import RunConfig


def command_schedule(cfg: RunConfig) -> CommandSchedule | None:
    if cfg.scenario.command is None:
        return None
    return CommandSchedule(tuple(
        VelocityCommand(c.t_s, c.vx_mps, c.vy_mps, c.yaw_rate_radps, c.com_height_m)
        for c in cfg.scenario.command))


@dataclass
class PlannerStage:
    """Footstep plan of a scenario: velocity-driven or an explicit list.

    Velocity-driven, the planner runs online as planner.fmu does (ismpc.fmus.planner.online):
    it knows the commands received so far (before_tick passes it the scenario's command in
    force at each tick, never a later one) and replans at a command change, before the MPC
    tick, and at each touchdown, after it, from where the MPC landed the feet. The plan keeps
    its history, so that plan indices stay valid for the MPC, the logs and the kinematics.
    """

    cfg: RunConfig

    def __post_init__(self) -> None:
        sc = self.cfg.scenario
        self.commands = command_schedule(self.cfg)   # the scenario's schedule (the runner logs it)
        self.online: OnlinePlanner | None = None
        self._explicit: Plan | None = None
        if self.commands:
            self.online = OnlinePlanner(VelocityPlanner(self.cfg.planner, sc.terrain), 0.0,
                                        StartFeet(0.0, 0.0, 0.0), self._command(0.0), keep_history=True)
        else:
            specs = [FootstepSpec(f.x_m, f.y_m, f.single_support_s, f.transition_s, f.mode, f.yaw_rad,
                                  f.com_height_m) for f in sc.footsteps]
            self._explicit = explicit_plan(specs, StartFeet(0.0, 0.0, 0.0), sc.terrain, self.cfg.planner)
        self.replans = 0

    @property
    def plan(self) -> Plan:
        return self.online.plan if self.online is not None else self._explicit

    def _command(self, t_s: float) -> VelocityCommand:
        c = self.commands.at(t_s)
        return VelocityCommand(t_s, c.vx_mps, c.vy_mps, c.yaw_rate_radps, c.com_height_m)

    def before_tick(self, t_s: float) -> bool:
        """Receive the command in force at t_s (s); a new one replans from the feet on the ground
        at t_s. True when replanned."""
        if self.online is None or not self.online.commands.receive(self._command(t_s)):
            return False
        self.online.replan(t_s)
        self.replans += 1
        return True

    def on_touchdown(self, t_s: float, out: MpcOutput) -> bool:
        """Record where the feet landed; with a command, replan from there. True when the plan
        changed: replanned, or (an explicit list) a footstep landed off its listed spot."""
        landed = {int(i): xy for i, xy in zip(out.footstep_indices, out.footsteps_m[:, :2])
                  if i < out.next_footstep_index}
        steps = list(self.plan.footsteps)
        for i, xy in landed.items():
            if steps[i].side != "both":
                steps[i] = replace(steps[i], x_m=float(xy[0]), y_m=float(xy[1]))
        if self.online is None:
            moved = tuple(steps) != self._explicit.footsteps
            self._explicit = Plan(tuple(steps))
            self.replans += int(moved)
            return moved
        self.online.plan = Plan(tuple(steps))
        self.online.replan(t_s)
        self.replans += 1
        return True

    def commanded_vx_mps(self, t_s: float) -> float:
        return float(self.commands.at(t_s).vx_mps) if self.commands else float("nan")


class InProcessChain:
    """Planner and MPC cores in this process. tick() returns the MPC output for the CoM state."""

    def __init__(self, cfg: RunConfig) -> None:
        self.cfg = cfg
        self.estimator = None   # the physics plant runs its in-process StateEstimator
        self.planner = PlannerStage(cfg)
        self.mpc = IsMpc(cfg.mpc)
        self._next_index: int | None = None

    @property
    def plan(self) -> Plan:
        return self.planner.plan

    @property
    def terrain_stop(self) -> TerrainStop | None:
        """Why the planner's current plan stops short of the command (None: it does not)."""
        return self.planner.online.terrain_stop if self.planner.online is not None else None

    def tick(self, t_s: float, com: ComState, swing_foot_xy: np.ndarray | None = None) -> tuple[MpcOutput, bool]:
        """The MPC tick at t_s (s) on the plan, after a replan if the command changed at t_s;
        replanned: the plan changed at this tick (a new command, or a touchdown)."""
        replanned = self.planner.before_tick(t_s)
        out = self.mpc.step(t_s, com, self.planner.plan, swing_foot_xy)
        if self._next_index is not None and out.next_footstep_index > self._next_index:
            replanned = self.planner.on_touchdown(t_s, out) or replanned
        self._next_index = out.next_footstep_index
        return out, replanned

    def close(self) -> None:
        """Nothing to free (the interface of FmuChain)."""

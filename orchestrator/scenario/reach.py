"""Warnings about a valid scenario that the robot cannot carry out, before anything is simulated.

- Terrain: the velocity planner is run over the whole command open loop (no MPC, no physics):
  the first footstep it refuses (a riser above the step-height bound, an overhang lower than the
  robot crouches, a ramp steeper than friction holds, no ground ahead; ismpc.fmus.planner.reach)
  is where the run will stop. Explicit footsteps are checked pair by pair with the same rules.
- Ground friction: a ramp steeper than the plant's own friction (plant.friction) holds.
- Commands beyond the robot's speed range (robots/<robot>/robot.yaml max_speed_mps; without it,
  the longest walking step's speed).

Each warning is a Problem located at the terrain element, footstep or command segment it is
about; `ismpc validate` prints them and still exits 0.
"""
from __future__ import annotations

import math
from dataclasses import replace

from ismpc.fmus.planner import CommandSchedule, StartFeet, VelocityCommand, VelocityPlanner, explicit_plan
from ismpc.fmus.planner import FootstepSpec as PlannerFootstep
from ismpc.fmus.planner.params import PlannerParams
from ismpc.fmus.planner.reach import TerrainStop, footstep_stop
from ismpc.orchestrator.config import RunConfig, resolve
from ismpc.orchestrator.scenario.check import node_at
from ismpc.orchestrator.scenario.types import Problem, Scenario
from ismpc.orchestrator.scenario.yaml_tree import Node

_WARNING = "warning: "
_FIRST_LISTED = 2   # explicit_plan: stance, first support foot, then the listed footsteps


def walking_speed_limit_mps(params: PlannerParams) -> float:
    """The speed whose step is L_max long: v T(v) = L_max with T(v) = T_bar (alpha + v_bar) / (alpha + v)."""
    denominator = params.T_bar_s * (params.alpha + params.v_bar_mps) - params.L_max_m
    return math.inf if denominator <= 0 else params.L_max_m * params.alpha / denominator


def speed_limit_mps(cfg: RunConfig) -> tuple[float, str]:
    """The robot's top commanded speed, and where the figure comes from."""
    if cfg.robot.max_speed_mps is not None:
        return cfg.robot.max_speed_mps, f"robots/{cfg.robot.name}/robot.yaml max_speed_mps"
    return walking_speed_limit_mps(cfg.planner), "the longest walking step (planner.L_max_m)"


def scenario_warnings(scenario: Scenario, root: Node | None = None, file: str = "<string>") -> list[Problem]:
    """Every warning of a valid scenario; root (its located YAML tree) gives the lines."""
    cfg = resolve(scenario)
    where = _Locator(root, file)
    warnings = _terrain_stop_warnings(cfg, where) + _ramp_friction_warnings(cfg, where)
    warnings += _speed_warnings(cfg, where)
    return warnings


class _Locator:
    def __init__(self, root: Node | None, file: str) -> None:
        self.root, self.file = root, file

    def problem(self, tokens: list, message: str) -> Problem:
        line = node_at(self.root, tokens).origin.line if self.root is not None else None
        path = "".join(f"[{t}]" if isinstance(t, int) else (f".{t}" if i else t) for i, t in enumerate(tokens))
        return Problem(self.file, line, path, _WARNING + message)


def _terrain_element(cfg: RunConfig, stop: TerrainStop) -> list:
    """The key path of the terrain element a stop is about (the terrain itself when none): the
    overhang near it; for a riser the nearest surface whose height is the refused one; else the
    surface under it."""
    terrain = cfg.scenario.terrain
    if stop.kind == "overhang":
        for i, o in enumerate(terrain.overhangs):
            if o.y_m[0] <= stop.y_m <= o.y_m[1] and o.x_m[0] - 1.0 <= stop.x_m <= o.x_m[1]:
                return ["terrain", "overhangs", i]
    surfaces = [(["terrain", kind, i], s) for kind in ("ramps", "patches")
                for i, s in enumerate(getattr(terrain, kind))]
    under = [(path, s) for path, s in surfaces
             if s.x_m[0] <= stop.x_m <= s.x_m[1] and s.y_m[0] <= stop.y_m <= s.y_m[1]]
    if stop.kind == "riser" and under:
        z_m = under[0][1].z_m
        other = [(abs(s.x_m[0] - stop.x_m) if s.x_m[0] > stop.x_m else abs(stop.x_m - s.x_m[1]), path)
                 for path, s in surfaces if abs(s.z_m - z_m) > stop.limit]
        if other:
            return min(other)[1]
    return under[0][0] if under else ["terrain"]


def _terrain_stop_warnings(cfg: RunConfig, where: _Locator) -> list[Problem]:
    sc = cfg.scenario
    if sc.command is not None:
        schedule = CommandSchedule(tuple(VelocityCommand(c.t_s, c.vx_mps, c.vy_mps, c.yaw_rate_radps,
                                                         c.com_height_m) for c in sc.command))
        params = replace(cfg.planner, preview_horizon_s=sc.duration_s)
        planner = VelocityPlanner(params, sc.terrain)
        planner.plan_from_standing(0.0, StartFeet(0.0, 0.0, 0.0), schedule)
        stop = planner.stops[0] if planner.stops else None
        if stop is None:
            return []
        return [where.problem(_terrain_element(cfg, stop), stop.message())]
    specs = [PlannerFootstep(f.x_m, f.y_m, f.single_support_s, f.transition_s, f.mode, f.yaw_rad,
                             f.com_height_m) for f in sc.footsteps]
    steps = explicit_plan(specs, StartFeet(0.0, 0.0, 0.0), sc.terrain, cfg.planner).footsteps
    planner = VelocityPlanner(cfg.planner, sc.terrain)
    for i in range(len(specs)):
        j = _FIRST_LISTED + i        # after the stance and the first support footstep
        f = steps[j]
        stop = footstep_stop(steps[j - 1], f.x_m, f.y_m, f.yaw_rad, planner.elevation, cfg.planner)
        if stop is not None:
            message = stop.message().replace("the planner stops before it", "the robot cannot take it")
            return [where.problem(["footsteps", i], message)]
    return []


def _ramp_friction_warnings(cfg: RunConfig, where: _Locator) -> list[Problem]:
    mu = float(cfg.plant.friction)
    out = []
    for i, r in enumerate(cfg.scenario.terrain.ramps):
        if math.tan(math.radians(abs(r.slope_deg))) > mu:
            out.append(where.problem(["terrain", "ramps", i, "slope_deg"], (
                f"{abs(r.slope_deg):g} deg is steeper than the ground's friction {mu:g} holds "
                f"(atan {mu:g} = {math.degrees(math.atan(mu)):.1f} deg): a foot slides on it")))
    return out


def _speed_warnings(cfg: RunConfig, where: _Locator) -> list[Problem]:
    if cfg.scenario.command is None:
        return []
    limit_mps, source = speed_limit_mps(cfg)
    walk_mps = walking_speed_limit_mps(cfg.planner)
    out = []
    for i, c in enumerate(cfg.scenario.command):
        if c.vx_mps > limit_mps + 1e-9:
            out.append(where.problem(["command", i, "vx_mps"], (
                f"{c.vx_mps:g} m/s is beyond {cfg.robot.name}'s speed range (up to {limit_mps:.2f} m/s, "
                f"{source})")))
        elif c.vx_mps < -walk_mps - 1e-9 or abs(c.vy_mps) > walk_mps + 1e-9:
            out.append(where.problem(["command", i], (
                f"({c.vx_mps:g}, {c.vy_mps:g}) m/s backward or sideways is beyond {cfg.robot.name}'s "
                f"walking range ({walk_mps:.2f} m/s, the longest walking step planner.L_max_m); "
                f"the robot runs only forward")))
    return out

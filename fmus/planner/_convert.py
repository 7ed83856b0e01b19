"""The planner's C++ core (ismpc._native.planner, fmus/native) and the conversions to it.

The core takes plain values (bindings/python/planner.cpp): footsteps as 12-tuples, terrains as
tuples of tuples, parameters as its PlannerParams. This module turns the Python dataclasses
(ismpc.fmus.common.plan, terrain; ismpc.fmus.planner.params, commands) into them and back. A
Python Plan made from (or given to) the core keeps its C++ twin, so that the views of a plan
(current_index, support_at, window) convert it once.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Iterable

from ismpc._native import planner as core
from ismpc.fmus.common.plan import Footstep, Plan, Region
from ismpc.fmus.common.terrain import Terrain

_PARAM_FIELDS = (
    "alpha", "T_bar_s", "L_bar_m", "L_max_m", "foot_distance_m", "foot_length_m", "foot_width_m",
    "com_height_m", "head_clearance_m", "min_com_height_m", "double_support_fraction",
    "initial_double_support_s", "preview_horizon_s", "overhang_margin_steps", "first_support_side",
    "time_quantum_s", "max_step_height_m", "friction_coefficient",
    "max_command_accel_mps2")


def footstep_in(f: Footstep) -> tuple:
    r = f.region
    return (f.x_m, f.y_m, f.z_m, f.yaw_rad, f.start_s, f.single_support_s, f.transition_s, f.mode,
            f.com_height_m, f.side,
            None if r is None else (r.x_min_m, r.x_max_m, r.y_min_m, r.y_max_m), f.slope_rad)


def footsteps_in(steps: Iterable[Footstep]) -> list[tuple]:
    return [footstep_in(f) for f in steps]


def footstep_out(t: tuple) -> Footstep:
    region = t[10]
    return Footstep(t[0], t[1], t[2], t[3], t[4], t[5], t[6], t[7], t[8], t[9],
                    None if region is None else Region(*region), t[11])


def plan_in(plan: Plan) -> "core.Plan":
    """The core's twin of plan (made once per plan, kept with it)."""
    twin = plan.__dict__.get("_core")
    if twin is None:
        twin = core.Plan(footsteps_in(plan.footsteps))
        object.__setattr__(plan, "_core", twin)   # a frozen dataclass: its fields stay as they are
    return twin


def plan_out(twin: "core.Plan") -> Plan:
    plan = Plan(tuple(footstep_out(t) for t in twin.footsteps()))
    object.__setattr__(plan, "_core", twin)
    return plan


def terrain_in(terrain: Terrain | None) -> tuple:
    t = terrain if terrain is not None else Terrain()
    return ([(p.x_m[0], p.x_m[1], p.y_m[0], p.y_m[1], p.z_m) for p in t.patches],
            [(r.x_m[0], r.x_m[1], r.y_m[0], r.y_m[1], r.z_m, r.slope_deg) for r in t.ramps],
            [(o.x_m[0], o.x_m[1], o.y_m[0], o.y_m[1], o.z_m[0], o.z_m[1]) for o in t.overhangs])


@lru_cache(maxsize=64)
def params_in(params) -> "core.PlannerParams":
    """The core's PlannerParams of a (frozen, validated) ismpc.fmus.planner.PlannerParams."""
    out = core.PlannerParams()
    for name in _PARAM_FIELDS:
        setattr(out, name, getattr(params, name))
    return out


def start_in(start) -> tuple[float, float, float]:
    return (start.x_m, start.y_m, start.yaw_rad)


def commands_in(schedule) -> "core.CommandSchedule":
    """The core's twin of a CommandSchedule (made once per schedule: its commands are a tuple)."""
    twin = schedule.__dict__.get("_core")
    if twin is None:
        twin = core.CommandSchedule([(c.t_s, c.vx_mps, c.vy_mps, c.yaw_rate_radps, c.com_height_m)
                                     for c in schedule.commands])
        schedule.__dict__["_core"] = twin
    return twin

"""FMI parameters of the planner, MPC, kinematics and estimator FMUs from a resolved run
configuration.

Each FMU rebuilds its core's parameters from its FMI parameters (the robot's
defaults plus the overrides it exposes). check_fmu_parameters() rebuilds them
here the same way, through the FMUs' own mapping functions, and compares with
the run configuration: every PlannerParams and MpcParams field has its FMI
parameter, so this only catches a value that does not survive the trip (a new
field without a parameter, a terrain whose text form does not read back), as a
ConfigError naming it, before anything is instantiated, rather than a silently
different run.
"""
from __future__ import annotations

import json
from dataclasses import fields
from typing import Any

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Plan
from ismpc.fmus.fmi.terrain_codec import terrain_from_text, terrain_to_text
from ismpc.orchestrator.config import RunConfig

# planner parameters that only size the planner's own lookahead: the FMU replans every step
# and raises its preview to cover the window, so they need not agree
_PLANNER_FREE = ("preview_horizon_s",)
KINEMATICS_ITERATIONS = 4   # IK iterations per tick, as the in-process physics plant uses
_CAST = {"Real": float, "Integer": int, "String": str}


def _footsteps_text(cfg: RunConfig) -> str:
    if cfg.scenario.footsteps is None:
        return ""
    items = []
    for f in cfg.scenario.footsteps:
        item = {"x_m": f.x_m, "y_m": f.y_m, "single_support_s": f.single_support_s,
                "transition_s": f.transition_s, "mode": f.mode, "yaw_rad": f.yaw_rad}
        if f.com_height_m is not None:
            item["com_height_m"] = f.com_height_m
        items.append(item)
    return json.dumps(items)


def planner_parameters(cfg: RunConfig) -> dict[str, Any]:
    """planner.fmu parameters: robot, terrain and footsteps as text, the start pose (the
    origin, as the in-process planner), every planner setting, the MPC's preview as window."""
    from ismpc.fmus.fmi.planner_io import SETTINGS

    values: dict[str, Any] = {"robot": cfg.scenario.robot, "terrain": terrain_to_text(cfg.scenario.terrain),
                              "footsteps": _footsteps_text(cfg), "start_x_m": 0.0, "start_y_m": 0.0,
                              "start_yaw_rad": 0.0, "window_horizon_s": float(cfg.mpc.preview_horizon_s)}
    values.update({f"planner_{name}": _CAST[typ](getattr(cfg.planner, name)) for name, typ, _, _ in SETTINGS})
    return values


def mpc_parameters(cfg: RunConfig) -> dict[str, Any]:
    """mpc.fmu parameters: the robot and every MPC setting."""
    from ismpc.fmus.fmi.mpc_io import SETTINGS

    values: dict[str, Any] = {"robot": cfg.scenario.robot,
                              "footstep_adaptation": bool(cfg.mpc.footstep_adaptation)}
    values.update({name: _CAST[typ](getattr(cfg.mpc, name)) for name, typ, _, _ in SETTINGS})
    return values


def kinematics_parameters(cfg: RunConfig, plan: Plan) -> dict[str, Any]:
    """kinematics.fmu parameters: the robot, the control period, the swing apex, the terrain,
    and the start as the physics plant resets its controller: on the feet of the plan's first
    footstep (ismpc.orchestrator.plant.adapters.initial_feet), CoM at its reference height above it."""
    from ismpc.fmus.fmi.kinematics_io import start_pose_values
    from ismpc.orchestrator.plant.adapters import initial_feet

    f0 = plan.footsteps[0]
    feet = initial_feet(plan, cfg.planner.foot_distance_m)
    values: dict[str, Any] = {"robot": cfg.scenario.robot, "delta_s": float(cfg.mpc.delta_s),
                              "swing_height_m": float(cfg.swing_height_m),
                              "iterations_per_tick": KINEMATICS_ITERATIONS,
                              "terrain": terrain_to_text(cfg.scenario.terrain),
                              "flight_attitude_gain": float(cfg.plant.flight_attitude_gain)}
    values.update(start_pose_values(feet["left"], feet["right"], (f0.x_m, f0.y_m, f0.z_m + f0.com_height_m)))
    return values


def estimator_parameters(cfg: RunConfig, base_position_m) -> dict[str, Any]:
    """estimator.fmu parameters: those of the physics plant's in-process StateEstimator
    (ismpc.orchestrator.plant.adapters.state_estimator), and the base link origin of the start
    pose (m)."""
    from ismpc.orchestrator.plant.adapters import estimator_force_noise_std_N

    robot = cfg.robot
    values: dict[str, Any] = {"robot": cfg.scenario.robot, "delta_s": float(cfg.mpc.delta_s),
                              "foot_length_m": float(robot.foot_length_m),
                              "foot_width_m": float(robot.foot_width_m),
                              "force_noise_std_N": float(estimator_force_noise_std_N(cfg)),
                              "terrain": terrain_to_text(cfg.scenario.terrain)}
    values.update({f"start_base_{a}_m": float(base_position_m[i]) for i, a in enumerate("xyz")})
    return values


def _differences(want, got, skip=()) -> list[str]:
    return [f"{f.name} = {getattr(want, f.name)!r} (the FMU would use {getattr(got, f.name)!r})"
            for f in fields(want) if f.name not in skip and getattr(want, f.name) != getattr(got, f.name)]


def _with_inputs(variables, parameters: dict[str, Any]) -> dict[str, Any]:
    from ismpc.fmus.fmi.variables import initial_values

    values = initial_values(variables)
    values.update(parameters)
    return values


def check_fmu_parameters(cfg: RunConfig) -> None:
    """ConfigError listing every setting of cfg that the FMUs' parameters cannot reproduce."""
    from ismpc.fmus.fmi import mpc_io as fmi_mpc_io, planner_io as fmi_planner_io

    problems = []
    planner = fmi_planner_io.planner_params(_with_inputs(fmi_planner_io.VARIABLES, planner_parameters(cfg)))
    problems += [f"planner.{d}" for d in _differences(cfg.planner, planner, _PLANNER_FREE)]
    mpc = fmi_mpc_io.mpc_params(_with_inputs(fmi_mpc_io.VARIABLES, mpc_parameters(cfg)))
    problems += [f"mpc.{d}" for d in _differences(cfg.mpc, mpc)]
    if cfg.mpc.solver != "proxqp":
        problems.append(f"mpc.solver = {cfg.mpc.solver!r}: the native mpc.fmu solves with proxqp only "
                        f"(the other solvers run in the MPC's Python implementation)")
    if terrain_from_text(terrain_to_text(cfg.scenario.terrain)) != cfg.scenario.terrain:
        problems.append("terrain: its text form (the planner's String parameter) does not read back equal")
    if problems:
        raise ConfigError("the FMUs cannot run this configuration (no FMI parameter carries these "
                          "settings): " + "; ".join(problems) + ". Leave them at the robot's "
                          "defaults, or run the controllers in-process (--controllers inprocess)")

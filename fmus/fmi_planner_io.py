"""The planner FMU interface: its variables and the mapping to the footstep planner core.

Pure data mapping (no FMI calls): parameters -> PlannerParams, terrain and
explicit footsteps (String parameters, YAML or JSON), inputs -> velocity
command and landed feet, plan window -> outputs plan[i].* (the same names as
the MPC FMU's inputs, see ismpc.fmus.fmi_plan_codec).
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any, Mapping

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.fmi_plan_codec import N_PLAN, encode_plan, plan_variables
from ismpc.fmus.fmi_variables import FmiVar, check_unique
from ismpc.fmus.planner.commands import VelocityCommand
from ismpc.fmus.planner.params import PlannerParams, hrp4_planner_params, op3_planner_params
from ismpc.fmus.planner.stance import StartFeet
from ismpc.robots import load_robot

WINDOW_MARGIN_S = 0.2   # planner preview beyond the window, covers the communication step
_FACTORIES = {"hrp4": hrp4_planner_params, "op3": op3_planner_params}
# overridable planner parameters: name, unit, description
TUNABLE = (
    ("alpha", "m/s", "alpha of section 6 (Delta L = alpha Delta T)"),
    ("T_bar_s", "s", "cruise step duration T_bar"),
    ("L_bar_m", "m", "cruise step length L_bar"),
    ("L_max_m", "m", "walk/run threshold on the step length L_max"),
    ("double_support_fraction", "1", "part of each step in double support (walk) or flight (run)"),
    ("com_height_m", "m", "default reference CoM height over the ZMP"),
)

PARAMETERS = (
    FmiVar("robot", "String", "parameter", "robot whose planner defaults are used: hrp4 or op3",
           start="hrp4"),
    FmiVar("terrain", "String", "parameter", "terrain as YAML or JSON, keys of the scenario's terrain "
           "section (patches, ramps, overhangs); empty: flat ground at z = 0", start=""),
    FmiVar("footsteps", "String", "parameter", "explicit footstep list as YAML or JSON (scenario "
           "footsteps entries); empty: plan from the velocity command inputs", start=""),
    FmiVar("start_x_m", "Real", "parameter", "start feet midpoint x, world frame", unit="m", start=0.0),
    FmiVar("start_y_m", "Real", "parameter", "start feet midpoint y, world frame", unit="m", start=0.0),
    FmiVar("start_yaw_rad", "Real", "parameter", "start heading", unit="rad", start=0.0),
    *(FmiVar(f"planner_{name}", "Real", "parameter", f"{text}; <= 0: the robot's default",
             unit=unit, start=0.0) for name, unit, text in TUNABLE),
    FmiVar("window_horizon_s", "Real", "parameter", "the plan window covers [t, t + this + step]: "
           "the MPC's preview horizon T_p (the planner's own preview is raised to this + 0.2 s "
           "when shorter)", unit="s", start=1.8),
)

INPUTS = (
    FmiVar("vx_mps", "Real", "input", "commanded forward velocity, heading frame", unit="m/s", start=0.0),
    FmiVar("vy_mps", "Real", "input", "commanded leftward velocity, heading frame", unit="m/s", start=0.0),
    FmiVar("yaw_rate_radps", "Real", "input", "commanded turning rate about z", unit="rad/s", start=0.0),
    FmiVar("com_height_m", "Real", "input", "commanded reference CoM height; <= 0: the default",
           unit="m", start=0.0),
    FmiVar("use_measured_feet", "Boolean", "input",
           "true: replan from the measured foot positions below (where the feet landed)", start=False),
    FmiVar("left_foot_x_m", "Real", "input", "measured left sole x, world frame", unit="m", start=0.0),
    FmiVar("left_foot_y_m", "Real", "input", "measured left sole y, world frame", unit="m", start=0.0),
    FmiVar("right_foot_x_m", "Real", "input", "measured right sole x, world frame", unit="m", start=0.0),
    FmiVar("right_foot_y_m", "Real", "input", "measured right sole y, world frame", unit="m", start=0.0),
)

OUTPUTS = (
    *plan_variables("output"),
    FmiVar("window_truncated", "Boolean", "output",
           f"true: the window needed more than {N_PLAN} footsteps and was cut"),
)

VARIABLES = check_unique(PARAMETERS + INPUTS + OUTPUTS)


def planner_params(values: Mapping[str, Any]) -> PlannerParams:
    """The robot's planner defaults (robots/<robot>/robot.yaml) with the FMI overrides applied."""
    spec = load_robot(str(values["robot"]))        # ConfigError listing the robots
    overrides = dict(spec.planner)
    overrides.update({name: float(values[f"planner_{name}"]) for name, _, _ in TUNABLE
                      if values[f"planner_{name}"] > 0})
    params = _FACTORIES[spec.name](**overrides)
    # the plan must reach past the window (plus a communication step)
    needed_s = float(values["window_horizon_s"]) + WINDOW_MARGIN_S
    if params.preview_horizon_s < needed_s:
        params = params.with_overrides({"preview_horizon_s": needed_s})
    return params


def start_feet(values: Mapping[str, Any]) -> StartFeet:
    return StartFeet(float(values["start_x_m"]), float(values["start_y_m"]),
                     float(values["start_yaw_rad"]))


def command(values: Mapping[str, Any], t_s: float) -> VelocityCommand:
    h = float(values["com_height_m"])
    return VelocityCommand(t_s, float(values["vx_mps"]), float(values["vy_mps"]),
                           float(values["yaw_rate_radps"]), h if h > 0 else None)


def same_command(a: VelocityCommand, b: VelocityCommand) -> bool:
    return (a.vx_mps, a.vy_mps, a.yaw_rate_radps, a.com_height_m) == \
        (b.vx_mps, b.vy_mps, b.yaw_rate_radps, b.com_height_m)


def landed(support: tuple[Footstep, ...], values: Mapping[str, Any]) -> tuple[Footstep, ...]:
    """The support footsteps at the measured foot positions (a stance: their midpoint)."""
    if not values["use_measured_feet"]:
        return support
    feet = {"left": (values["left_foot_x_m"], values["left_foot_y_m"]),
            "right": (values["right_foot_x_m"], values["right_foot_y_m"])}
    feet["both"] = tuple(0.5 * (a + b) for a, b in zip(feet["left"], feet["right"]))
    return tuple(replace(f, x_m=float(feet[f.side][0]), y_m=float(feet[f.side][1])) for f in support)


def output_values(window: Plan) -> dict[str, Any]:
    """Outputs of a plan window (cut to N_PLAN footsteps)."""
    values = encode_plan(Plan(window.footsteps[:N_PLAN]))
    values["window_truncated"] = len(window.footsteps) > N_PLAN
    return values

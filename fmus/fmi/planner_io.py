"""The planner FMU interface: its variables and the mapping to the footstep planner core.

Pure data mapping (no FMI calls): parameters -> PlannerParams, terrain and
explicit footsteps (String parameters, YAML or JSON), inputs -> velocity
command and landed feet, plan window -> outputs plan[i].* (the same names as
the MPC FMU's inputs, see ismpc.fmus.fmi.plan_codec).
"""
from __future__ import annotations

from dataclasses import replace
from typing import Any, Mapping

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.fmi.plan_codec import N_PLAN, encode_plan, plan_variables
from ismpc.fmus.fmi.variables import FmiVar, check_unique
from ismpc.fmus.planner.commands import VelocityCommand
from ismpc.fmus.planner.params import PlannerParams, hrp4_planner_params, op3_planner_params
from ismpc.fmus.planner.reach import TerrainStop
from ismpc.fmus.planner.stance import StartFeet
from ismpc.robots import load_robot

WINDOW_MARGIN_S = 0.2   # planner preview beyond the window, covers the communication step
_FACTORIES = {"hrp4": hrp4_planner_params, "op3": op3_planner_params}
# one parameter planner_<field> per PlannerParams field: field, FMI type, unit, description;
# a Real or Integer below 0, or an empty String, means the robot's default
SETTINGS = (
    ("alpha", "Real", "m/s", "alpha of section 6 (Delta L = alpha Delta T)"),
    ("T_bar_s", "Real", "s", "cruise step duration T_bar"),
    ("L_bar_m", "Real", "m", "cruise step length L_bar"),
    ("L_max_m", "Real", "m", "walk/run threshold on the step length L_max"),
    ("foot_distance_m", "Real", "m", "lateral distance between the feet, centre to centre"),
    ("foot_length_m", "Real", "m", "footprint along the foot's x axis"),
    ("foot_width_m", "Real", "m", "footprint along the foot's y axis"),
    ("com_height_m", "Real", "m", "default reference CoM height over the ZMP"),
    ("head_clearance_m", "Real", "m", "top of the head above the CoM, with a safety margin"),
    ("min_com_height_m", "Real", "m", "lowest reference CoM height under an overhang"),
    ("double_support_fraction", "Real", "1",
     "part of each step in double support (walk) or flight (run)"),
    ("initial_double_support_s", "Real", "s", "first weight shift from standing"),
    ("preview_horizon_s", "Real", "s", "the plan covers at least [t, t + this]; raised to "
     "window_horizon_s + 0.2 s when shorter"),
    ("overhang_margin_steps", "Integer", "", "steps over which the CoM height blends down before "
     "an overhang and up after"),
    ("first_support_side", "String", "", "support foot of the first step from standing: left or right"),
    ("time_quantum_s", "Real", "s", "> 0: phase durations rounded to multiples of this"),
    ("max_step_height_m", "Real", "m", "largest rise or drop between footsteps (the MPC's "
     "Delta z_f^max): the plan stops before a higher riser"),
    ("friction_coefficient", "Real", "1", "ground friction the planner assumes: the plan stops "
     "before a ramp with tan(slope) above it"),
    ("max_command_accel_mps2", "Real", "m/s2", "fastest change of the commanded horizontal "
     "velocity that the plan follows: a step of the command becomes a ramp; 0: no limit"),
)
_UNSET = {"Real": -1.0, "Integer": -1, "String": ""}


def _planner_parameter(name: str, typ: str, unit: str, text: str) -> FmiVar:
    unset = "empty" if typ == "String" else "< 0"
    return FmiVar(f"planner_{name}", typ, "parameter", f"{text}; {unset}: the robot's default",
                  unit=unit, start=_UNSET[typ])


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
    *(_planner_parameter(*setting) for setting in SETTINGS),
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
    FmiVar("terrain_stop", "Integer", "output",
           "why the plan stops short of the command: 0 it does not, 1 a riser above "
           "planner_max_step_height_m, 2 an overhang lower than the robot crouches, 3 a ramp "
           "steeper than friction holds, 4 no ground ahead"),
    FmiVar("terrain_stop_x_m", "Real", "output", "where the refused footstep would have gone, x",
           unit="m"),
    FmiVar("terrain_stop_y_m", "Real", "output", "where the refused footstep would have gone, y",
           unit="m"),
    FmiVar("terrain_stop_value", "Real", "output", "the refused terrain's figure: riser height (m), "
           "CoM height left under the overhang (m), ramp slope (deg)", unit="1"),
    FmiVar("terrain_stop_limit", "Real", "output", "the bound it exceeds, in the same unit", unit="1"),
)

VARIABLES = check_unique(PARAMETERS + INPUTS + OUTPUTS)


def planner_params(values: Mapping[str, Any]) -> PlannerParams:
    """The robot's planner defaults (robots/<robot>/robot.yaml) with the FMI parameters given
    (those below 0, or empty) applied."""
    spec = load_robot(str(values["robot"]))        # ConfigError listing the robots
    overrides = dict(spec.planner)
    for name, typ, _, _ in SETTINGS:
        value = values[f"planner_{name}"]
        if (value != "") if typ == "String" else (value >= 0):
            overrides[name] = value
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


def landed(support: tuple[Footstep, ...], values: Mapping[str, Any]) -> tuple[Footstep, ...]:
    """The support footsteps at the measured foot positions (a stance: their midpoint)."""
    if not values["use_measured_feet"]:
        return support
    feet = {"left": (values["left_foot_x_m"], values["left_foot_y_m"]),
            "right": (values["right_foot_x_m"], values["right_foot_y_m"])}
    feet["both"] = tuple(0.5 * (a + b) for a, b in zip(feet["left"], feet["right"]))
    return tuple(replace(f, x_m=float(feet[f.side][0]), y_m=float(feet[f.side][1])) for f in support)


def output_values(window: Plan, stop: TerrainStop | None = None) -> dict[str, Any]:
    """Outputs of a plan window (cut to N_PLAN footsteps) and of the terrain stop of its plan."""
    values = encode_plan(Plan(window.footsteps[:N_PLAN]))
    values["window_truncated"] = len(window.footsteps) > N_PLAN
    values["terrain_stop"] = 0 if stop is None else stop.code
    for name in ("x_m", "y_m", "value", "limit"):
        values[f"terrain_stop_{name}"] = 0.0 if stop is None else float(getattr(stop, name))
    return values

"""The MPC FMU interface: its variables and the mapping between them and the IS-MPC core types.

Pure data mapping (no FMI calls, no math): parameters -> MpcParams, inputs ->
ComState / Plan / swing foot, MpcOutput -> output values. Indexed outputs
footstep[i].* follow the indexing of the plan window inputs plan[i].*.
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ismpc.fmus.common.plan import Footstep, Plan
from ismpc.fmus.fmi.plan_codec import N_PLAN, plan_variables
from ismpc.fmus.fmi.variables import FmiVar, check_unique
from ismpc.fmus.mpc.controller import ComState, MpcOutput
from ismpc.fmus.mpc.params import MpcParams
from ismpc.robots import load_robot

PHASE_CODES = {"single": 0, "double": 1, "flight": 2}
SUPPORT_CODES = {"both": 0, "left": 1, "right": 2, "none": 3}
FALLBACK_CODES = {"": 0, "relaxed_stability": 1, "shifted_previous": 2}
QP_SOLVED = ("PROXQP_SOLVED", "BOXQP_SOLVED", "ACTIVESET_SOLVED", "solved")  # statuses meaning solved
_AXES = ("x", "y", "z")


def _solved(status: str) -> bool:
    """A status of the MPC's QPs (per-axis statuses separated by spaces) means all solved."""
    return all(part in QP_SOLVED for part in status.split())


def _xyz(prefix: str, suffix: str, causality: str, unit: str, text: str, start=None) -> list[FmiVar]:
    return [FmiVar(f"{prefix}{a}{suffix}", "Real", causality, f"{text}, {a}", unit=unit, start=start)
            for a in _AXES]


# one parameter per MpcParams field: field, FMI type, unit, description; a Real below 0 (delta_s:
# not above 0), an Integer below 1 or an empty String means the robot's default
SETTINGS = (
    ("mass_kg", "Real", "kg", "total robot mass m"),
    ("delta_s", "Real", "s", "MPC sampling time = communication step"),
    ("control_horizon_s", "Real", "s", "control horizon T_c"),
    ("preview_horizon_s", "Real", "s", "preview horizon T_p"),
    ("f_min_N", "Real", "N", "minimum vertical force in support, eq. (9)"),
    ("zmp_box_x_m", "Real", "m", "ZMP moving constraint region d_z,x, eq. (13)"),
    ("zmp_box_y_m", "Real", "m", "ZMP moving constraint region d_z,y, eq. (13)"),
    ("kin_box_x_m", "Real", "m", "kinematic admissible region d_a,x, eq. (15)"),
    ("kin_box_y_m", "Real", "m", "kinematic admissible region d_a,y, eq. (15)"),
    ("lateral_displacement_m", "Real", "m", "lateral displacement l between the feet, eq. (15)"),
    ("alpha_z", "Real", "1", "QP-z weight on the CoM vertical velocity"),
    ("beta_z", "Real", "1", "QP-z weight on the f_z increments (f_z in N)"),
    ("alpha_xy", "Real", "1", "QP-xy weight on the ZMP increments"),
    ("beta_xy", "Real", "1", "QP-xy weight on the footstep deviation from the plan"),
    ("kin_sigma", "Real", "1", "sigma of the height-dependent kinematic box"),
    ("kin_max_step_height_m", "Real", "m", "largest step height Delta z_f^max"),
    ("swing_speed_max_mps", "Real", "m/s", "largest swing foot speed v_sw^max, eq. (16)"),
    ("friction_coefficient", "Real", "1", "friction coefficient mu (f_min on tilted patches)"),
    ("swing_zmp_gain_m_per_mps2", "Real", "s2", "the centre of pressure's shift per m/s^2 of swing "
     "foot acceleration (the swing leg's momentum), taken off the ZMP's region; 0: the VH-IP alone"),
    ("max_footsteps", "Integer", "", "adaptable footsteps F in the control horizon"),
    ("solver", "String", "", "QP solver: proxqp (exact active sets, warm-started ProxQP when "
     "they do not settle) or any installed qpsolvers name"),
    ("gravity_mps2", "Real", "m/s2", "gravity acceleration"),
)
_UNSET = {"Real": -1.0, "Integer": 0, "String": ""}


def _setting(name: str, typ: str, unit: str, text: str) -> FmiVar:
    if name == "delta_s":
        return FmiVar(name, typ, "parameter", f"{text}; <= 0: the robot's default (hrp4 0.01, "
                      "op3 0.025)", unit=unit, start=0.0)
    unset = {"Real": "< 0", "Integer": "< 1", "String": "empty"}[typ]
    return FmiVar(name, typ, "parameter", f"{text}; {unset}: the robot's default", unit=unit,
                  start=_UNSET[typ])


PARAMETERS = (
    FmiVar("robot", "String", "parameter", "robot whose MPC parameters are used: hrp4 or op3",
           start="hrp4"),
    *(_setting(*setting) for setting in SETTINGS),
    FmiVar("footstep_adaptation", "Boolean", "parameter",
           "true: QP-xy adapts the footsteps; false: footsteps pinned to the plan", start=True),
)

INPUTS = (
    *_xyz("com_", "_m", "input", "m", "measured CoM position, world frame", 0.0),
    *_xyz("com_v", "_mps", "input", "m/s", "measured CoM velocity, world frame", 0.0),
    FmiVar("use_measured_state", "Boolean", "input",
           "true: each tick starts from the measured CoM inputs; false: from the MPC's own "
           "prediction (the measured inputs are read at the first step only)", start=False),
    FmiVar("use_swing_foot", "Boolean", "input",
           "true: the swing foot constraint, eq. (16), uses swing_foot_x_m / swing_foot_y_m", start=False),
    FmiVar("swing_foot_x_m", "Real", "input", "current swing foot position x, world frame",
           unit="m", start=0.0),
    FmiVar("swing_foot_y_m", "Real", "input", "current swing foot position y, world frame",
           unit="m", start=0.0),
    *plan_variables("input"),
)


def _footstep_outputs() -> list[FmiVar]:
    out = []
    for i in range(N_PLAN):
        for field, unit, text in (("x_m", "m", "x"), ("y_m", "m", "y"), ("z_m", "m", "z"),
                                  ("yaw_rad", "rad", "yaw")):
            out.append(FmiVar(f"footstep[{i}].{field}", "Real", "output",
                              f"window footstep i after adaptation, {text} (the plan's "
                              f"value where the MPC does not move it)", unit=unit))
    return out


OUTPUTS = (
    *_xyz("com_ref_", "_m", "output", "m", "CoM position predicted at t + delta"),
    *_xyz("com_ref_v", "_mps", "output", "m/s", "CoM velocity predicted at t + delta"),
    *_xyz("com_ref_a", "_mps2", "output", "m/s2", "CoM acceleration over [t, t + delta)"),
    *_xyz("zmp_", "_m", "output", "m", "ZMP over [t, t + delta) (NaN in flight)"),
    FmiVar("f_z_N", "Real", "output", "vertical ground reaction force, QP-z first input", unit="N"),
    FmiVar("lambda_1ps2", "Real", "output", "VH-IP lambda = f_z / (m (z_c - z_z)), eq. (6)",
           unit="1/s2"),
    FmiVar("com_height_ref_m", "Real", "output", "reference CoM height z_z + h at t + delta, eq. (11)",
           unit="m"),
    FmiVar("phase", "Integer", "output", "gait phase at t: 0 single support, 1 double support, 2 flight"),
    FmiVar("support_side", "Integer", "output", "support foot at t: 0 both, 1 left, 2 right, 3 none"),
    FmiVar("phase_time_left_s", "Real", "output", "time left in the current phase", unit="s"),
    FmiVar("next_footstep_index", "Integer", "output",
           "plan window index of the first footstep that has not touched the ground"),
    FmiVar("next_footstep_x_m", "Real", "output", "next footstep after adaptation, x", unit="m"),
    FmiVar("next_footstep_y_m", "Real", "output", "next footstep after adaptation, y", unit="m"),
    FmiVar("next_footstep_z_m", "Real", "output", "next footstep, z", unit="m"),
    FmiVar("next_footstep_yaw_rad", "Real", "output", "next footstep, yaw", unit="rad"),
    *_footstep_outputs(),
    FmiVar("qp_z_status", "Integer", "output", "QP-z of this tick: 0 solved, 1 not solved"),
    FmiVar("qp_xy_status", "Integer", "output", "last QP-xy solve of this tick: 0 solved, 1 not solved"),
    FmiVar("fallback_active", "Boolean", "output", "true: this tick used a QP-xy fallback"),
    FmiVar("fallback_kind", "Integer", "output",
           "fallback of this tick: 0 none, 1 relaxed stability constraint, 2 shifted previous solution"),
    FmiVar("fallback_count", "Integer", "output", "QP-xy fallbacks since initialisation"),
    FmiVar("tick", "Integer", "output", "MPC ticks since initialisation"),
    FmiVar("qp_z_ms", "Real", "output", "wall time of the QP-z solve", unit="ms"),
    FmiVar("qp_xy_ms", "Real", "output", "wall time of the QP-xy solve(s)", unit="ms"),
    FmiVar("tick_ms", "Real", "output", "wall time of the whole MPC tick", unit="ms"),
)

VARIABLES = check_unique(PARAMETERS + INPUTS + OUTPUTS)


def mpc_params(values: Mapping[str, Any]) -> MpcParams:
    """The robot's MPC parameters (robots/<robot>/robot.yaml) with the FMI parameters given
    (see SETTINGS for the values that mean the default) applied."""
    overrides: dict[str, Any] = {"footstep_adaptation": bool(values["footstep_adaptation"])}
    for name, typ, _, _ in SETTINGS:
        value = values[name]
        if typ == "String":
            given = value != ""
        elif typ == "Integer":
            given = value >= 1
        else:
            given = value > 0 if name == "delta_s" else value >= 0
        if given:
            overrides[name] = value
    return load_robot(str(values["robot"])).mpc_params().with_overrides(overrides)


def measured_com(values: Mapping[str, Any]) -> ComState:
    """The measured CoM inputs; a height not above 0 (the inputs left at their start values, nothing
    connected) stands for the robot standing: its CoM height above the soles, at rest."""
    z_m = float(values["com_z_m"])
    if not z_m > 0.0:
        robot = load_robot(str(values["robot"]))
        return ComState(np.array([values["com_x_m"], values["com_y_m"], robot.com_height_m], dtype=float),
                        np.zeros(3))
    return ComState(np.array([values["com_x_m"], values["com_y_m"], z_m], dtype=float),
                    np.array([values["com_vx_mps"], values["com_vy_mps"], values["com_vz_mps"]],
                             dtype=float))


def standing_plan(com: ComState, t_s: float, horizon_s: float) -> Plan:
    """The plan without plan inputs (plan_count 0: nothing connected): standing in place, a stance
    under the CoM on flat ground at its height, over the preview horizon from t_s."""
    return Plan((Footstep(x_m=float(com.position_m[0]), y_m=float(com.position_m[1]), z_m=0.0, yaw_rad=0.0,
                          start_s=0.0, single_support_s=t_s + 2.0 * horizon_s + 1.0, transition_s=0.0,
                          mode="walk", com_height_m=float(com.position_m[2]), side="both"),))


def swing_foot_xy(values: Mapping[str, Any]) -> np.ndarray | None:
    if not values["use_swing_foot"]:
        return None
    return np.array([values["swing_foot_x_m"], values["swing_foot_y_m"]], dtype=float)


def initial_outputs(values: Mapping[str, Any]) -> dict[str, Any]:
    """Outputs before the first tick: the CoM reference is the measured CoM inputs, or the robot
    standing when they are unset (so that a master reading outputs at initialisation, as a
    Jacobi one does, gets a sensible CoM)."""
    try:
        com = measured_com(values)
    except Exception:   # an unknown robot: exit_initialization_mode reports it
        com = ComState(np.array([float(values[f"com_{a}_m"]) for a in _AXES]),
                       np.array([float(values[f"com_v{a}_mps"]) for a in _AXES]))
    v = {f"com_ref_{a}_m": float(com.position_m[i]) for i, a in enumerate(_AXES)}
    v.update({f"com_ref_v{a}_mps": float(com.velocity_mps[i]) for i, a in enumerate(_AXES)})
    v["com_height_ref_m"] = float(com.position_m[2])
    return v


def predicted_com(out: MpcOutput) -> ComState:
    """The CoM state the MPC predicts for the next tick (its own-model loop)."""
    return ComState(out.com_position_m.copy(), out.com_velocity_mps.copy())


def output_values(out: MpcOutput, plan_values: Mapping[str, Any], fallback_count: int,
                  tick: int) -> dict[str, Any]:
    """name -> value of every output of one tick."""
    v: dict[str, Any] = {}
    for k, a in enumerate(_AXES):
        v[f"com_ref_{a}_m"] = float(out.com_position_m[k])
        v[f"com_ref_v{a}_mps"] = float(out.com_velocity_mps[k])
        v[f"com_ref_a{a}_mps2"] = float(out.com_acceleration_mps2[k])
        v[f"zmp_{a}_m"] = float(out.zmp_m[k])
    v.update(f_z_N=out.f_z_N, lambda_1ps2=out.lambda_1ps2, com_height_ref_m=out.com_height_ref_m,
             phase=PHASE_CODES[out.phase], support_side=SUPPORT_CODES[out.support_side],
             phase_time_left_s=out.phase_time_left_s,
             next_footstep_index=int(out.next_footstep_index))
    # the plan window as given, overwritten where the MPC adapted a footstep
    for i in range(N_PLAN):
        for field in ("x_m", "y_m", "z_m", "yaw_rad"):
            v[f"footstep[{i}].{field}"] = float(plan_values[f"plan[{i}].{field}"])
    count = int(plan_values["plan_count"])
    nxt = None
    for row, j in zip(out.footsteps_m, out.footstep_indices):
        if j < count:
            for field, value in zip(("x_m", "y_m", "z_m", "yaw_rad"), row):
                v[f"footstep[{int(j)}].{field}"] = float(value)
        if j == out.next_footstep_index:
            nxt = row
    if nxt is None:   # the next footstep lies beyond the window: the last one stands
        j = min(int(out.next_footstep_index), count - 1)
        nxt = [v[f"footstep[{j}].{f}"] for f in ("x_m", "y_m", "z_m", "yaw_rad")]
    v.update(next_footstep_x_m=float(nxt[0]), next_footstep_y_m=float(nxt[1]),
             next_footstep_z_m=float(nxt[2]), next_footstep_yaw_rad=float(nxt[3]))
    v.update(qp_z_status=0 if _solved(out.qp_z_status) else 1,
             qp_xy_status=0 if _solved(out.qp_xy_status) else 1,
             fallback_active=bool(out.fallback), fallback_kind=FALLBACK_CODES.get(out.fallback, 2),
             fallback_count=int(fallback_count), tick=int(tick),
             qp_z_ms=out.qp_z_ms, qp_xy_ms=out.qp_xy_ms, tick_ms=out.tick_ms)
    return v

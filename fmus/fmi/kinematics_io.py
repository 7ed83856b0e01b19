"""The kinematics FMU interface: its variables and the mapping to the kinematic controller core.

Pure data mapping (no FMI calls). Inputs carry the names of the MPC FMU's
outputs (com_ref_*, next_footstep_*, phase, support_side, phase_time_left_s)
and of the planner FMU's plan window (plan[i].*), so that the wiring is name to
name. Joint outputs q[i], qd[i] follow the robot's URDF joint order
(ismpc.fmus.fmi.joints).
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ismpc.fmus.fmi.joints import JOINT_NAMES, N_JOINTS, joint_text
from ismpc.fmus.fmi.plan_codec import N_PLAN, plan_variables
from ismpc.fmus.fmi.terrain_codec import terrain_from_text
from ismpc.fmus.fmi.variables import FmiVar, check_unique
from ismpc.fmus.kinematics.controller import ControllerOutput, KinematicController, PhaseInfo
from ismpc.fmus.kinematics.stabiliser import SupportFeedback
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.robots import ROBOT_NAMES, load_robot

PHASES = ("single", "double", "flight")
SUPPORTS = ("both", "left", "right", "none")
_AXES = ("x", "y", "z")
# FootPose fields of a start sole: field, unit, description
_POSE_FIELDS = (("x_m", "m", "x, world frame"), ("y_m", "m", "y, world frame"),
                ("z_m", "m", "z (the ground under it)"), ("yaw_rad", "rad", "heading"),
                ("slope_rad", "rad", "pitch of the ground under it, rising along +x"))


PARAMETERS = (
    FmiVar("robot", "String", "parameter", f"robot model: {' or '.join(ROBOT_NAMES)}", start="hrp4"),
    FmiVar("delta_s", "Real", "parameter", "control period = communication step; <= 0: the robot's "
           "MPC sampling time", unit="s", start=0.0),
    FmiVar("swing_height_m", "Real", "parameter", "swing foot apex above the higher ground",
           unit="m", start=0.08),
    FmiVar("iterations_per_tick", "Integer", "parameter", "at most this many IK iterations per step",
           start=4),
    FmiVar("flight_attitude_gain", "Real", "parameter", "in a flight, the sole targets turn about the "
           "CoM against the measured base pitch error (measured_base_pitch_rad less the IK's) times "
           "this gain in [0, 1]; 0: off", unit="1", start=0.0),
    FmiVar("terrain", "String", "parameter", "terrain as YAML or JSON (the planner's terrain "
           "parameter): swing feet pass its risers above the higher tread; empty: no clearance "
           "from the terrain", start=""),
    FmiVar("start_x_m", "Real", "parameter", "without use_start_pose: start feet midpoint x, world "
           "frame", unit="m", start=0.0),
    FmiVar("start_y_m", "Real", "parameter", "without use_start_pose: start feet midpoint y, world "
           "frame", unit="m", start=0.0),
    FmiVar("start_yaw_rad", "Real", "parameter", "without use_start_pose: start heading",
           unit="rad", start=0.0),
    FmiVar("use_start_pose", "Boolean", "parameter", "true: the robot starts standing on the "
           "start_*_sole_* poses with its CoM at start_com_*; false: on the posture's own standing "
           "feet moved to start_x_m, start_y_m, start_yaw_rad, CoM of the posture over them",
           start=False),
    *(FmiVar(f"start_{side}_sole_{field}", "Real", "parameter",
             f"with use_start_pose: {side} sole at the start, {text}", unit=unit, start=0.0)
      for side in ("left", "right") for field, unit, text in _POSE_FIELDS),
    *(FmiVar(f"start_com_{a}_m", "Real", "parameter", f"with use_start_pose: CoM at the start, {a}, "
             "world frame", unit="m", start=0.0) for a in _AXES),
)

INPUTS = (
    *(FmiVar(f"com_ref_{a}_m", "Real", "input", f"CoM position reference at t + h, {a}", unit="m",
             start=0.0) for a in _AXES),
    *(FmiVar(f"com_ref_v{a}_mps", "Real", "input", f"CoM velocity reference at t + h, {a}",
             unit="m/s", start=0.0) for a in _AXES),
    FmiVar("use_next_footstep", "Boolean", "input",
           "true: the swing foot lands on next_footstep_* (the MPC's adapted footstep); "
           "false: on the plan's footstep", start=True),
    FmiVar("next_footstep_index", "Integer", "input",
           "plan window index of the next footstep (its slope is taken from the plan)", start=1),
    FmiVar("next_footstep_x_m", "Real", "input", "next footstep (adapted), x", unit="m", start=0.0),
    FmiVar("next_footstep_y_m", "Real", "input", "next footstep (adapted), y", unit="m", start=0.0),
    FmiVar("next_footstep_z_m", "Real", "input", "next footstep, z", unit="m", start=0.0),
    FmiVar("next_footstep_yaw_rad", "Real", "input", "next footstep, yaw", unit="rad", start=0.0),
    FmiVar("phase", "Integer", "input", "MPC phase (0 single, 1 double, 2 flight): checked only",
           start=1),
    FmiVar("support_side", "Integer", "input", "MPC support (0 both, 1 left, 2 right, 3 none): "
           "checked only", start=0),
    FmiVar("phase_time_left_s", "Real", "input", "MPC time left in the phase: checked only",
           unit="s", start=0.0),
    *(FmiVar(f"zmp_{a}_m", "Real", "input", f"MPC ZMP over [t, t + delta), {a} (NaN in flight): "
             f"the running stabiliser's reference", unit="m", start=0.0) for a in "xy"),
    FmiVar("use_support_feedback", "Boolean", "input", "true: measured_com_*, measured_cop_*, "
           "measured_*_sole_yaw_rad and measured_*_sole_*_m hold the plant's measurement at t (the "
           "running stabiliser and the heading correction use them)", start=False),
    *(FmiVar(f"measured_com_{a}_m", "Real", "input", f"measured CoM at t, {a}", unit="m", start=0.0)
      for a in "xy"),
    *(FmiVar(f"measured_cop_{a}_m", "Real", "input", f"measured centre of pressure at t, {a} (NaN: "
             f"no contact)", unit="m", start=0.0) for a in "xy"),
    *(FmiVar(f"measured_{side}_sole_yaw_rad", "Real", "input", f"measured heading of the {side} sole "
             f"at t (NaN: no contact), given with use_support_feedback: the heading correction", unit="rad",
             start=0.0)
      for side in ("left", "right")),
    *(FmiVar(f"measured_{side}_sole_{a}_m", "Real", "input", f"measured position of the {side} sole "
             f"centre at t, {a} (NaN: no contact), given with use_support_feedback: the heading "
             f"correction's anchor", unit="m", start=0.0)
      for side in ("left", "right") for a in "xy"),
    FmiVar("measured_base_pitch_rad", "Real", "input", "measured base pitch at t about the world y "
           "axis, nose-down positive, given with use_support_feedback: the flight attitude feedback",
           unit="rad", start=0.0),
    *plan_variables("input"),
)

OUTPUTS = (
    FmiVar("joint_count", "Integer", "output", "number of valid q[i] / qd[i] for the robot"),
    *(FmiVar(f"q[{i}]", "Real", "output", f"joint position target: {joint_text(i)}", unit="rad")
      for i in range(N_JOINTS)),
    *(FmiVar(f"qd[{i}]", "Real", "output", f"joint velocity feed-forward: {joint_text(i)}",
             unit="rad/s") for i in range(N_JOINTS)),
    *(FmiVar(f"{side}_sole_{a}_m", "Real", "output", f"{side} sole target given to the IK, {a}",
             unit="m") for side in ("left", "right") for a in _AXES),
    FmiVar("left_on_ground", "Boolean", "output", "true: the left foot is on the ground"),
    FmiVar("right_on_ground", "Boolean", "output", "true: the right foot is on the ground"),
    FmiVar("com_error_m", "Real", "output", "IK CoM task error", unit="m"),
    FmiVar("foot_error_m", "Real", "output", "largest IK sole position error", unit="m"),
    FmiVar("rotation_error_rad", "Real", "output", "largest IK sole / torso rotation error", unit="rad"),
    FmiVar("ik_iterations", "Integer", "output", "IK iterations of the last step"),
    FmiVar("phase_agrees", "Boolean", "output", "true: the MPC phase inputs match the plan timing"),
)

VARIABLES = check_unique(PARAMETERS + INPUTS + OUTPUTS)


def make_controller(values: Mapping[str, Any]) -> KinematicController:
    """The controller of the robot parameter (ConfigError listing the robots), with the
    terrain's riser clearance when the terrain parameter is given."""
    spec = load_robot(str(values["robot"]))
    delta = float(values["delta_s"]) if values["delta_s"] > 0 else None
    text = str(values["terrain"])
    terrain = terrain_from_text(text) if text.strip() else None
    return KinematicController.from_robot(spec, float(values["swing_height_m"]), delta, terrain=terrain,
                                          iterations_per_tick=int(values["iterations_per_tick"]),
                                          flight_attitude_gain=float(values["flight_attitude_gain"]))


def start_soles(ctrl: KinematicController, values: Mapping[str, Any]) -> tuple[FootPose, FootPose]:
    """The sole poses the controller starts on: the start_*_sole_* parameters with
    use_start_pose, else the controller's standing feet moved to the start pose (midpoint,
    heading)."""
    if values.get("use_start_pose", False):
        return tuple(FootPose(*(float(values[f"start_{side}_sole_{f}"]) for f, _, _ in _POSE_FIELDS))
                     for side in ("left", "right"))
    yaw, x0, y0 = float(values["start_yaw_rad"]), float(values["start_x_m"]), float(values["start_y_m"])
    c, s = np.cos(yaw), np.sin(yaw)
    return tuple(FootPose(x0 + c * f.x_m - s * f.y_m, y0 + s * f.x_m + c * f.y_m, f.z_m,
                          f.yaw_rad + yaw, f.slope_rad) for f in ctrl.standing_feet())


def start_com(values: Mapping[str, Any]) -> np.ndarray | None:
    """The CoM position the controller starts at (m) with use_start_pose, else None (the
    posture's CoM over the feet midpoint)."""
    if not values.get("use_start_pose", False):
        return None
    return np.array([values[f"start_com_{a}_m"] for a in _AXES], dtype=float)


def start_pose_values(left: FootPose, right: FootPose, com_m) -> dict[str, Any]:
    """Parameter values (use_start_pose and start_*) of a start on these soles, CoM at com_m (m)."""
    values: dict[str, Any] = {"use_start_pose": True}
    for side, pose in (("left", left), ("right", right)):
        values.update({f"start_{side}_sole_{f}": float(getattr(pose, f)) for f, _, _ in _POSE_FIELDS})
    values.update({f"start_com_{a}_m": float(com_m[i]) for i, a in enumerate(_AXES)})
    return values


def com_reference(values: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    return (np.array([values[f"com_ref_{a}_m"] for a in _AXES], dtype=float),
            np.array([values[f"com_ref_v{a}_mps"] for a in _AXES], dtype=float))


def next_footstep(values: Mapping[str, Any]) -> FootPose | None:
    if not values["use_next_footstep"]:
        return None
    j = min(max(int(values["next_footstep_index"]), 0), N_PLAN - 1)
    return FootPose(float(values["next_footstep_x_m"]), float(values["next_footstep_y_m"]),
                    float(values["next_footstep_z_m"]), float(values["next_footstep_yaw_rad"]),
                    float(values[f"plan[{j}].slope_rad"]))


def support_feedback(values: Mapping[str, Any], delta_s: float) -> SupportFeedback | None:
    """The plant's measurement and the MPC's ZMP and CoM at t, for the running stabiliser (the
    MPC's CoM at t: its reference at t + delta less delta times its velocity)."""
    if not values["use_support_feedback"]:
        return None
    com_m, com_mps = com_reference(values)

    def xy0(prefix: str) -> np.ndarray:
        return np.array([values[f"{prefix}x_m"], values[f"{prefix}y_m"], 0.0], dtype=float)

    return SupportFeedback(xy0("measured_com_"), xy0("measured_cop_"), xy0("zmp_"),
                           com_m - delta_s * com_mps,
                           (float(values["measured_left_sole_yaw_rad"]), float(values["measured_right_sole_yaw_rad"])),
                           tuple((float(values[f"measured_{side}_sole_x_m"]), float(values[f"measured_{side}_sole_y_m"]))
                                 for side in ("left", "right")),
                           float(values["measured_base_pitch_rad"]))


def phase_info(values: Mapping[str, Any]) -> PhaseInfo:
    return PhaseInfo(PHASES[int(values["phase"]) % 3], SUPPORTS[int(values["support_side"]) % 4],
                     float(values["phase_time_left_s"]))


def output_values(out: ControllerOutput, robot: str) -> dict[str, Any]:
    names = JOINT_NAMES[robot]
    v: dict[str, Any] = {"joint_count": len(names)}
    for i in range(N_JOINTS):
        v[f"q[{i}]"] = float(out.joint_positions_rad[names[i]]) if i < len(names) else 0.0
        v[f"qd[{i}]"] = float(out.joint_velocities_radps[names[i]]) if i < len(names) else 0.0
    for side, pose in (("left", out.left_sole), ("right", out.right_sole)):
        v.update({f"{side}_sole_x_m": pose.x_m, f"{side}_sole_y_m": pose.y_m,
                  f"{side}_sole_z_m": pose.z_m})
    e = out.errors
    v.update(left_on_ground=bool(out.left_on_ground), right_on_ground=bool(out.right_on_ground),
             com_error_m=float(e.com_m), foot_error_m=float(max(e.left_sole_m, e.right_sole_m)),
             rotation_error_rad=float(e.max_rotation_rad), ik_iterations=int(out.ik_iterations),
             phase_agrees=bool(out.phase_agrees))
    return v

"""The kinematic controller's C++ core (ismpc._native.kinematics.KinematicController,
fmus/native/src/kinematics) and the conversions to it.

The core is built from plain data: the robot model as model_data's description, the joint
limits, the initial posture by joint name, the sole and torso frame names (``robot_arguments``)
and the settings as a dict keyed by the C++ KinematicParams' field names (``native_params``),
JSON-serialisable, so that the kinematics FMU can store it as a resource. Inputs cross as tuples
(sole poses (x, y, z, yaw, slope), the phase as its FMI codes, the feedback's fields in order),
the plan as the planner core's twin (ismpc.fmus.planner._convert.plan_in), and the core's
output comes back as a ControllerOutput.
"""
from __future__ import annotations

from dataclasses import asdict

import numpy as np

from ismpc.fmus.estimator.model_data import model_description
from ismpc.fmus.kinematics.ik import TaskErrors
from ismpc.fmus.kinematics.swing import FootPose

PHASE_CODES = {"single": 0, "double": 1, "flight": 2}
SUPPORT_CODES = {"both": 0, "left": 1, "right": 2, "none": 3}


def _terrain_dict(terrain) -> dict:
    """The ground of a Terrain (patches and ramps; overhangs are not under a sole) as lists."""
    return {"patches": [{"x_m": list(p.x_m), "y_m": list(p.y_m), "z_m": float(p.z_m)} for p in terrain.patches],
            "ramps": [{"x_m": list(r.x_m), "y_m": list(r.y_m), "z_m": float(r.z_m), "slope_deg": float(r.slope_deg)}
                      for r in terrain.ramps]}


def native_params(controller) -> dict:
    """The settings of a Python KinematicController as the core's KinematicParams, field by field
    (None: an optional part absent); only JSON types (dicts, lists, numbers, strings, None)."""
    c = controller
    clearance = None if c.clearance is None else {
        "terrain": _terrain_dict(c.clearance.terrain), "foot_length_m": float(c.clearance.foot_length_m),
        "foot_width_m": float(c.clearance.foot_width_m), "margin_m": float(c.clearance.margin_m)}
    lean = None if c.crouch_lean is None else {k: float(v) for k, v in asdict(c.crouch_lean).items()}
    arms = None if c.arm_swing is None else asdict(c.arm_swing)
    stabiliser = None if c.stabiliser is None else {k: float(v) for k, v in asdict(c.stabiliser).items()}
    waist = c.ik._frames.get("waist")
    return {
        "delta_s": float(c.delta_s), "swing_height_m": float(c.swing_height_m),
        "weights": {k: float(v) for k, v in asdict(c.ik.weights).items()},
        "iterations_per_tick": int(c.iterations_per_tick), "tolerance_m": float(c.tolerance_m),
        "waist_frame": None if waist is None else c.ik.model.frames[waist].name,
        "clearance": clearance, "toe_off_foot_length_m": _optional(c.toe_off_foot_length_m),
        "crouch_lean": lean, "crouch_heel_lift_below_m": _optional(c.crouch_heel_lift_below_m),
        "arm_swing": arms, "stabiliser": stabiliser,
        "heading_time_constant_s": _optional(c.heading_time_constant_s),
        "flight_attitude_gain": float(c.flight_attitude_gain),
    }


def native_params_of_robot(spec, swing_height_m: float, delta_s: float | None = None, terrain=None,
                           **kwargs) -> dict:
    """native_params of KinematicController.from_robot(spec, swing_height_m, delta_s, terrain, **kwargs)."""
    from ismpc.fmus.kinematics.controller import KinematicController

    return native_params(KinematicController.from_robot(spec, swing_height_m, delta_s, terrain, **kwargs))


def _optional(value) -> float | None:
    return None if value is None else float(value)


def robot_arguments(controller) -> tuple:
    """The core's robot arguments of a Python KinematicController: (joints, frames) of its model,
    the joint limits, the reference posture by name, the left sole, right sole and torso frames."""
    ik = controller.ik
    joints, frames = model_description(ik.model)
    names = {role: ik.model.frames[fid].name for role, fid in ik._frames.items()}
    posture = {n: float(v) for n, v in zip(ik.joint_names, ik.reference_posture_rad)}
    return (joints, frames, np.asarray(ik.lower_rad, dtype=float), np.asarray(ik.upper_rad, dtype=float), posture,
            names["left"], names["right"], names["torso"])


def make_core(controller):
    """The core's KinematicController with the configuration of a Python one."""
    from ismpc._native import kinematics as core

    return core.KinematicController(*robot_arguments(controller), native_params(controller))


def pose_in(pose) -> tuple | None:
    """A FootPose (or a tuple of 3 to 5 values) as the core's 5-tuple; None stays None."""
    if pose is None:
        return None
    if not isinstance(pose, FootPose):
        pose = FootPose(*(float(v) for v in pose))
    return (float(pose.x_m), float(pose.y_m), float(pose.z_m), float(pose.yaw_rad), float(pose.slope_rad))


def phase_in(phase) -> tuple | None:
    if phase is None:
        return None
    return (PHASE_CODES[phase.phase], SUPPORT_CODES[phase.support], float(phase.time_left_s))


def _vector3(values) -> np.ndarray:
    v = np.zeros(3)
    a = np.asarray(values, dtype=float).ravel()[:3]
    v[:a.size] = a
    return v


def feedback_in(feedback) -> tuple | None:
    """A SupportFeedback as the core's tuple (its horizontal vectors padded to 3 values)."""
    if feedback is None:
        return None
    f = feedback
    soles = np.array([np.asarray(p, dtype=float).ravel()[:2] for p in f.sole_position_m], dtype=float)
    return (_vector3(f.com_position_m), _vector3(f.cop_m), _vector3(f.zmp_ref_m), _vector3(f.com_ref_position_m),
            [float(y) for y in f.sole_yaw_rad], soles, float(f.base_pitch_rad))


def output_out(result: tuple, joint_names):
    """The core's output tuple as a ControllerOutput."""
    from ismpc.fmus.kinematics.controller import ControllerOutput

    q, v, errors, left, right, left_on_ground, right_on_ground, iterations, agrees = result
    return ControllerOutput(
        joint_positions_rad={n: float(x) for n, x in zip(joint_names, q[7:])},
        joint_velocities_radps={n: float(x) for n, x in zip(joint_names, v[6:])},
        errors=TaskErrors(*errors), q=q, v=v, left_sole=FootPose(*left), right_sole=FootPose(*right),
        left_on_ground=bool(left_on_ground), right_on_ground=bool(right_on_ground),
        ik_iterations=int(iterations), phase_agrees=bool(agrees))


def base_in(base_in_world) -> tuple:
    """(rotation, translation) of a pin.SE3 base pose, or (None, None)."""
    if base_in_world is None:
        return None, None
    return np.array(base_in_world.rotation, dtype=float), np.array(base_in_world.translation, dtype=float)


__all__ = ["feedback_in", "make_core", "native_params", "native_params_of_robot", "output_out", "phase_in",
           "pose_in", "robot_arguments"]

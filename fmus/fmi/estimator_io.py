"""The estimator FMU interface: its variables and the host's mapping to them.

Pure data mapping (no FMI calls); the FMU itself is native (fmus/native/fmi/estimator_fmu.cpp,
whose compiled-in table the build checks against VARIABLES). The inputs are the fields of one
control period's SensorReadings (ismpc.fmus.estimator.readings): the encoders q_meas[i], qd_meas[i] in the
robot's URDF joint order (ismpc.fmus.fmi.joints), the waist IMU and the two ankle force/torque
sensors. The outputs are the fields of the Estimate (ismpc.fmus.estimator.estimator), vectors
as one scalar per axis. readings_values() and estimate_from_values() are the host's side of the
mapping: a SensorReadings to input values, output values to an Estimate.
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from ismpc.fmus.estimator import com_filter
from ismpc.fmus.estimator.estimator import Estimate
from ismpc.fmus.estimator.leg_kinematics import SIDES
from ismpc.fmus.estimator.readings import SensorReadings
from ismpc.fmus.fmi.joints import N_JOINTS, joint_text
from ismpc.fmus.fmi.variables import FmiVar, check_unique
from ismpc.robots import ROBOT_NAMES

_AXES = ("x", "y", "z")
_QUAT = ("x", "y", "z", "w")

PARAMETERS = (
    FmiVar("robot", "String", "parameter", f"robot model: {' or '.join(ROBOT_NAMES)}", start="hrp4"),
    FmiVar("delta_s", "Real", "parameter", "control period = communication step (> 0)", unit="s",
           start=0.01),
    FmiVar("foot_length_m", "Real", "parameter", "sole length (the anchored feet rest on their "
           "corners); <= 0: the robot's", unit="m", start=0.0),
    FmiVar("foot_width_m", "Real", "parameter", "sole width; <= 0: the robot's", unit="m", start=0.0),
    FmiVar("force_noise_std_N", "Real", "parameter", "standard deviation of the force sensors' "
           "noise (>= 0): a foot touches the ground above three of them", unit="N", start=0.0),
    FmiVar("horizontal", "String", "parameter", "horizontal model of the CoM filter: "
           f"{' or '.join(sorted(com_filter.ACCEL_STD_MPS2))}; empty: {com_filter.HORIZONTAL_MODEL}",
           start=""),
    FmiVar("terrain", "String", "parameter", "terrain as JSON (the planner's terrain parameter): "
           "the ground the anchored feet rest on; empty: flat ground at z = 0", start=""),
    *(FmiVar(f"start_base_{a}_m", "Real", "parameter", f"base link origin at the start, standing "
             f"still on both feet, {a}, world frame", unit="m", start=0.0) for a in _AXES),
)

INPUTS = (
    FmiVar("readings_t_s", "Real", "input", "time of the sensor readings (the end of the control "
           "period they cover); readings that do not advance leave the estimate as it was",
           unit="s", start=0.0),
    *(FmiVar(f"q_meas[{i}]", "Real", "input", f"joint encoder position: {joint_text(i)}",
             unit="rad", start=0.0) for i in range(N_JOINTS)),
    *(FmiVar(f"qd_meas[{i}]", "Real", "input", f"joint encoder velocity: {joint_text(i)}",
             unit="rad/s", start=0.0) for i in range(N_JOINTS)),
    *(FmiVar(f"imu_quat_{c}", "Real", "input", f"IMU orientation quaternion (base link frame in "
             f"the world), {c}", unit="1", start=1.0 if c == "w" else 0.0) for c in _QUAT),
    *(FmiVar(f"imu_angular_velocity_{a}_radps", "Real", "input", f"IMU angular velocity, base "
             f"frame, {a}", unit="rad/s", start=0.0) for a in _AXES),
    *(FmiVar(f"imu_specific_force_{a}_mps2", "Real", "input", f"IMU specific force (acceleration "
             f"less gravity, +g up at rest), base frame, {a}", unit="m/s2", start=0.0) for a in _AXES),
    *(FmiVar(f"{side}_force_{a}_N", "Real", "input", f"ground force on the {side} foot, {side} "
             f"sole frame, mean over the control period, {a}", unit="N", start=0.0)
      for side in SIDES for a in _AXES),
    *(FmiVar(f"{side}_cop_{a}_m", "Real", "input", f"centre of pressure on the {side} sole, sole "
             f"frame, {a} (NaN: no force in the period)", unit="m", start=0.0)
      for side in SIDES for a in _AXES[:2]),
)

OUTPUTS = (
    FmiVar("estimate_t_s", "Real", "output", "time of the estimate (the readings' time)", unit="s"),
    *(FmiVar(f"com_position_{a}_m", "Real", "output", f"CoM position, CoM filter, {a}, world frame",
             unit="m") for a in _AXES),
    *(FmiVar(f"com_velocity_{a}_mps", "Real", "output", f"CoM velocity, CoM filter, {a}, world "
             "frame", unit="m/s") for a in _AXES),
    *(FmiVar(f"kinematic_com_{a}_m", "Real", "output", f"CoM of the leg kinematics, before the "
             f"filter, {a} (NaN: no foot anchored)", unit="m") for a in _AXES),
    *(FmiVar(f"zmp_{a}_m", "Real", "output", f"centre of pressure of both feet, {a}, world frame "
             "(NaN: no force)", unit="m") for a in _AXES),
    *(FmiVar(f"base_position_{a}_m", "Real", "output", f"base link origin, {a}, world frame "
             "(NaN: unknown)", unit="m") for a in _AXES),
    *(FmiVar(f"base_quat_{c}", "Real", "output", f"base link orientation quaternion (the IMU's), {c}",
             unit="1") for c in _QUAT),
    *(FmiVar(f"{side}_contact", "Boolean", "output", f"true: the {side} foot stands on the ground "
             "(anchored by the leg kinematics)") for side in SIDES),
    FmiVar("sole_contact", "Boolean", "output", "true: a foot's sensor read a force in the period"),
    *(FmiVar(f"{side}_sole_yaw_rad", "Real", "output", f"heading of the {side} sole (NaN: off the "
             "ground)", unit="rad") for side in SIDES),
    *(FmiVar(f"{side}_sole_{a}_m", "Real", "output", f"{side} sole frame origin, {a}, world frame "
             "(NaN: off the ground)", unit="m") for side in SIDES for a in _AXES),
    *(FmiVar(f"{side}_placed_base", "Boolean", "output", f"true: the base was placed from the "
             f"{side} foot") for side in SIDES),
)

VARIABLES = check_unique(PARAMETERS + INPUTS + OUTPUTS)


def _vector(values: Mapping[str, Any], names) -> np.ndarray:
    return np.array([values[n] for n in names], dtype=float)


def readings_values(r: SensorReadings) -> dict[str, float]:
    """Input values of a SensorReadings (q_meas[i], qd_meas[i] past the robot's joints: 0)."""
    q, qd = np.asarray(r.joint_positions_rad, float), np.asarray(r.joint_velocities_radps, float)
    v = {"readings_t_s": float(r.t_s)}
    v.update({f"q_meas[{i}]": float(q[i]) if i < len(q) else 0.0 for i in range(N_JOINTS)})
    v.update({f"qd_meas[{i}]": float(qd[i]) if i < len(qd) else 0.0 for i in range(N_JOINTS)})
    for prefix, vector, comps in (("imu_quat_{}", r.imu_orientation_quat_xyzw, _QUAT),
                                  ("imu_angular_velocity_{}_radps", r.imu_angular_velocity_radps, _AXES),
                                  ("imu_specific_force_{}_mps2", r.imu_specific_force_mps2, _AXES),
                                  ("left_force_{}_N", r.left_force_N, _AXES),
                                  ("right_force_{}_N", r.right_force_N, _AXES),
                                  ("left_cop_{}_m", r.left_cop_m, _AXES[:2]),
                                  ("right_cop_{}_m", r.right_cop_m, _AXES[:2])):
        v.update({prefix.format(c): float(x) for c, x in zip(comps, vector)})
    return v


def output_values(e: Estimate) -> dict[str, Any]:
    """Output values of an Estimate."""
    v: dict[str, Any] = {"estimate_t_s": float(e.t_s), "sole_contact": bool(e.sole_contact)}
    for name, vector in (("com_position_{}_m", e.com_position_m), ("com_velocity_{}_mps", e.com_velocity_mps),
                         ("kinematic_com_{}_m", e.kinematic_com_m), ("zmp_{}_m", e.zmp_m),
                         ("base_position_{}_m", e.base_position_m),
                         ("left_sole_{}_m", e.left_sole_position_m), ("right_sole_{}_m", e.right_sole_position_m)):
        v.update({name.format(a): float(x) for a, x in zip(_AXES, vector)})
    v.update({f"base_quat_{c}": float(x) for c, x in zip(_QUAT, e.base_orientation_quat_xyzw)})
    for side in SIDES:
        v[f"{side}_contact"] = bool(getattr(e, f"{side}_contact"))
        v[f"{side}_sole_yaw_rad"] = float(getattr(e, f"{side}_sole_yaw_rad"))
        v[f"{side}_placed_base"] = side in e.stance
    return v


def estimate_from_values(v: Mapping[str, Any]) -> Estimate:
    """The Estimate of the output values (output_values' inverse)."""
    return Estimate(
        t_s=float(v["estimate_t_s"]), com_position_m=_vector(v, (f"com_position_{a}_m" for a in _AXES)),
        com_velocity_mps=_vector(v, (f"com_velocity_{a}_mps" for a in _AXES)),
        kinematic_com_m=_vector(v, (f"kinematic_com_{a}_m" for a in _AXES)),
        zmp_m=_vector(v, (f"zmp_{a}_m" for a in _AXES)),
        base_position_m=_vector(v, (f"base_position_{a}_m" for a in _AXES)),
        base_orientation_quat_xyzw=_vector(v, (f"base_quat_{c}" for c in _QUAT)),
        left_contact=bool(v["left_contact"]), right_contact=bool(v["right_contact"]),
        sole_contact=bool(v["sole_contact"]),
        left_sole_yaw_rad=float(v["left_sole_yaw_rad"]), right_sole_yaw_rad=float(v["right_sole_yaw_rad"]),
        left_sole_position_m=tuple(float(v[f"left_sole_{a}_m"]) for a in _AXES),
        right_sole_position_m=tuple(float(v[f"right_sole_{a}_m"]) for a in _AXES),
        stance=tuple(s for s in SIDES if v[f"{s}_placed_base"]))

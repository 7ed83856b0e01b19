"""The MCAP log's topics and their JSON schemas (one place for every channel).

Every message is a JSON object that carries its simulated time `t_s` (s) and
is also stamped with it (log_time = publish_time = t_s in ns), so Foxglove can
plot any numeric field against either. Schemas allow extra fields
(additionalProperties true): a producer may add signals without changing them.

Topics:
- /run/info           once at start: robot, scenario name, footprint size
- /mpc/output         each tick: the IS-MPC output (CoM reference, ZMP, f_z, phase, ...)
- /planner/plan       each tick: the footstep plan window and the velocity command
- /plant/state        each tick: the plant's measurements
- /kinematics/command each tick: the joint targets and the IK task errors
- /estimator/state    each tick, physics runs only (PHYSICS_TOPIC_SCHEMAS): the state estimate
                      the controllers read, and its error against /plant/state
- /events             when something happens: push, QP fallback, phase change, fall, ...

For Foxglove's 3D panel (orchestrator/log/foxglove.py; a physics run, the first three):
- /robot_description  once at start: the robot's URDF ({"data": text}, schema named std_msgs/String)
- /tf                 each tick: foxglove.FrameTransforms, world -> base link and parent -> child
                      link for every URDF joint (protobuf, Foxglove's published schema)
- /scene/terrain      once at start: foxglove.SceneUpdate, the terrain's boxes
- /scene/footsteps    with each /planner/plan: foxglove.SceneUpdate, the plan's footsteps
- /scene/gait         each tick: foxglove.SceneUpdate, ZMP, CoM, measured CoP, adapted next
                      footstep, a push while it acts
"""
from __future__ import annotations

import dataclasses
from typing import Any

from ismpc.fmus.common.plan import Footstep
from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain

NUMBER = {"type": "number"}
NULLABLE_NUMBER = {"type": ["number", "null"]}


def _num(description: str, nullable: bool = False) -> dict:
    return {"type": ["number", "null"] if nullable else "number", "description": description}


def _vec(n: int, description: str, nullable: bool = False) -> dict:
    return {
        "type": ["array", "null"] if nullable else "array",
        "items": NULLABLE_NUMBER,
        "minItems": n,
        "maxItems": n,
        "description": description,
    }


def _str(description: str, enum: list | None = None) -> dict:
    schema: dict[str, Any] = {"type": "string", "description": description}
    if enum is not None:
        schema["enum"] = enum
    return schema


def _joint_map(description: str) -> dict:
    return {"type": "object", "additionalProperties": NUMBER, "description": description}


def _object(title: str, description: str, properties: dict, required: list[str]) -> dict:
    return {
        "$schema": "http://json-schema.org/draft-07/schema#",
        "title": title,
        "description": description,
        "type": "object",
        "properties": {"t_s": _num("simulated time (s)"), **properties},
        "required": ["t_s", *required],
        "additionalProperties": True,
    }


RUN_INFO = _object(
    "ismpc.RunInfo",
    "Written once at the start of a run.",
    {
        "name": _str("scenario name"),
        "robot": _str("robot name (hrp4, op3)"),
        "foot_length_m": _num("sole length along the foot x axis (m)"),
        "foot_width_m": _num("sole width along the foot y axis (m)"),
        "delta_s": _num("communication step / MPC sampling time (s)"),
        "plant": _str("plant kind (pybullet, model)"),
        "terrain": {"type": "object", "description": "the scenario's terrain (terrain_payload): "
                    "patches, ramps, overhangs; no patches: flat ground at z = 0",
                    "properties": {
                        "patches": {"type": "array", "items": {"type": "object", "required": ["x_m", "y_m", "z_m"]}},
                        "ramps": {"type": "array", "items": {"type": "object",
                                                             "required": ["x_m", "y_m", "z_m", "slope_deg"]}},
                        "overhangs": {"type": "array", "items": {"type": "object", "required": ["x_m", "y_m", "z_m"]}},
                    }},
    },
    ["robot"],
)

MPC_OUTPUT = _object(
    "ismpc.MpcOutput",
    "IS-MPC output of one control tick (world frame).",
    {
        "com_position_m": _vec(3, "CoM position reference x, y, z (m)"),
        "com_velocity_mps": _vec(3, "CoM velocity reference (m/s)"),
        "com_acceleration_mps2": _vec(3, "CoM acceleration reference (m/s^2)"),
        "zmp_m": _vec(3, "ZMP x, y, z_z (m), eq. (3)"),
        "f_z_N": _num("vertical ground reaction force from QP-z (N)"),
        "lambda_1ps2": _num("lambda = f_z / (m (z_c - z_z)) (1/s^2), eq. (6)"),
        "com_height_ref_m": _num("CoM height reference (m): z_z + h, eq. (11); on a ramp h above it under the CoM"),
        "phase": _str("gait phase", ["single", "double", "flight"]),
        "support_side": {"type": ["string", "null"], "description": "support foot: left, right, both; null in flight"},
        "phase_time_left_s": _num("time left in the current phase (s)"),
        "next_footstep_m": _vec(3, "adapted next footstep x, y, z (m)", nullable=True),
        "next_footstep_yaw_rad": _num("yaw of the next footstep (rad)", nullable=True),
        "qp_z_status": {"type": ["string", "integer"], "description": "QP-z solver status"},
        "qp_xy_status": {"type": ["string", "integer"], "description": "QP-xy solver status"},
        "fallback": {"type": "boolean", "description": "true when a QP failed and the fallback was applied"},
        "tick_ms": _num("wall time of the MPC tick (ms)"),
    },
    ["com_position_m", "com_velocity_mps", "com_acceleration_mps2", "zmp_m", "f_z_N",
     "lambda_1ps2", "com_height_ref_m", "phase", "support_side", "phase_time_left_s",
     "next_footstep_m", "next_footstep_yaw_rad", "qp_z_status", "qp_xy_status", "fallback", "tick_ms"],
)

FOOTSTEP = {
    "type": "object",
    "properties": {
        "x_m": _num("footstep centre x (m)"),
        "y_m": _num("footstep centre y (m)"),
        "z_m": _num("footstep height (m)"),
        "yaw_rad": _num("footstep yaw (rad)"),
        "start_s": _num("start of the single support on this footstep (s)"),
        "single_support_s": _num("single support duration (s)"),
        "transition_s": _num("double support (walk) or flight (run) duration after it (s)"),
        "mode": _str("how the robot reaches the next footstep", ["walk", "run"]),
        "com_height_m": _num("reference CoM height over the ZMP during this step (m)"),
        "side": _str("foot", ["left", "right", "both"]),
    },
    "required": ["x_m", "y_m", "z_m", "yaw_rad", "start_s", "single_support_s", "transition_s",
                 "mode", "com_height_m", "side"],
    "additionalProperties": True,
}

PLANNER_PLAN = _object(
    "ismpc.PlannerPlan",
    "Footstep plan window of one tick (footsteps[0] is the current support) and the command.",
    {
        "footsteps": {"type": "array", "items": FOOTSTEP, "description": "footstep plan window"},
        "commanded_vx_mps": _num("commanded sagittal velocity (m/s)"),
        "commanded_vy_mps": _num("commanded lateral velocity (m/s)"),
        "commanded_yaw_rate_radps": _num("commanded yaw rate (rad/s)"),
    },
    ["footsteps", "commanded_vx_mps", "commanded_vy_mps", "commanded_yaw_rate_radps"],
)

PLANT_STATE = _object(
    "ismpc.PlantState",
    "Plant measurements of one tick (world frame).",
    {
        "com_position_m": _vec(3, "measured whole-body CoM (m)"),
        "com_velocity_mps": _vec(3, "measured CoM velocity (m/s)"),
        "base_position_m": _vec(3, "base link position (m)"),
        "base_orientation_quat_xyzw": _vec(4, "base orientation quaternion x, y, z, w"),
        "left_force_N": _num("total normal contact force on the left sole (N)"),
        "right_force_N": _num("total normal contact force on the right sole (N)"),
        "zmp_measured_m": _vec(3, "measured ZMP (m); null in flight", nullable=True),
        "joint_positions_rad": _joint_map("joint angles by joint name (rad)"),
    },
    ["com_position_m", "com_velocity_mps", "base_position_m", "base_orientation_quat_xyzw",
     "left_force_N", "right_force_N", "zmp_measured_m", "joint_positions_rad"],
)

ESTIMATOR_STATE = _object(
    "ismpc.EstimatorState",
    "The state estimate of one tick from the sensors (leg kinematics and the CoM Kalman filter; "
    "world frame), and its error against the ground truth of the same tick (/plant/state).",
    {
        "estimate_t_s": _num("time of the sensor readings estimated from (s; t_s less the sensor delay)"),
        "com_position_m": _vec(3, "estimated CoM (m)"),
        "com_velocity_mps": _vec(3, "estimated CoM velocity (m/s)"),
        "com_error_m": _vec(3, "estimated less true CoM (m)"),
        "com_velocity_error_mps": _vec(3, "estimated less true CoM velocity (m/s)"),
        "com_error_norm_m": _num("norm of com_error_m (m)"),
        "kinematic_com_m": _vec(3, "the leg kinematics' CoM before the filter (m); null in flight", nullable=True),
        "zmp_m": _vec(3, "estimated ZMP from the ankle force/torque sensors (m); null without force",
                      nullable=True),
        "zmp_error_m": _vec(3, "estimated less measured ZMP (m); null without force", nullable=True),
        "base_position_m": _vec(3, "estimated base link position (m)", nullable=True),
        "base_error_m": _vec(3, "estimated less true base link position (m)", nullable=True),
        "left_contact": {"type": "boolean", "description": "the left ankle sensor reads a force"},
        "right_contact": {"type": "boolean", "description": "the right ankle sensor reads a force"},
        "stance": {"type": "array", "items": _str("foot", ["left", "right"]),
                   "description": "the feet the base was placed from (empty in flight)"},
    },
    ["com_position_m", "com_velocity_mps", "com_error_m", "com_velocity_error_mps", "zmp_m",
     "left_contact", "right_contact"],
)

KINEMATICS_COMMAND = _object(
    "ismpc.KinematicsCommand",
    "Joint position commands of one tick and the IK task errors.",
    {
        "joint_targets_rad": _joint_map("joint position targets by joint name (rad)"),
        "com_error_m": _num("norm of the CoM task error (m)"),
        "foot_error_m": _num("largest foot position task error (m)"),
    },
    ["joint_targets_rad", "com_error_m", "foot_error_m"],
)

EVENT_KINDS = ["push", "qp_fallback", "phase_change", "fall", "terrain_stop", "run_end", "error"]

EVENTS = _object(
    "ismpc.Event",
    "Something that happened during the run.",
    {
        "kind": _str("event kind", EVENT_KINDS),
        "detail": _str("human-readable description"),
        "data": {"type": "object", "additionalProperties": True, "description": "kind-specific data"},
    },
    ["kind", "detail"],
)

ROBOT_DESCRIPTION = {
    "$schema": "http://json-schema.org/draft-07/schema#",
    "title": "std_msgs/String",     # the name Foxglove's 3D panel looks for a URDF under
    "description": "The robot's URDF (ismpc.RobotDescription), written once at the start of a physics run.",
    "type": "object",
    "properties": {"t_s": _num("simulated time (s)"), "data": _str("URDF XML text")},
    "required": ["t_s", "data"],
    "additionalProperties": True,
}

# topic -> JSON schema of its messages
TOPIC_SCHEMAS: dict[str, dict] = {
    "/run/info": RUN_INFO,
    "/mpc/output": MPC_OUTPUT,
    "/planner/plan": PLANNER_PLAN,
    "/plant/state": PLANT_STATE,
    "/kinematics/command": KINEMATICS_COMMAND,
    "/events": EVENTS,
}

# JSON topics of physics runs only, registered by the runner (McapLog.register_topic) when its
# plant has a state estimator
PHYSICS_TOPIC_SCHEMAS: dict[str, dict] = {"/estimator/state": ESTIMATOR_STATE}

# JSON topics for Foxglove's 3D panel, written by physics runs only
FOXGLOVE_JSON_SCHEMAS: dict[str, dict] = {"/robot_description": ROBOT_DESCRIPTION}

# protobuf topics for Foxglove's 3D panel -> their schema (Foxglove's own, from foxglove-sdk)
FOXGLOVE_TOPICS: dict[str, str] = {
    "/tf": "foxglove.FrameTransforms",
    "/scene/terrain": "foxglove.SceneUpdate",
    "/scene/footsteps": "foxglove.SceneUpdate",
    "/scene/gait": "foxglove.SceneUpdate",
}


def terrain_payload(terrain: Terrain) -> dict:
    """A Terrain as the /run/info "terrain" object (lists of its patches, ramps and overhangs)."""
    return dataclasses.asdict(terrain)


def terrain_from_payload(payload: dict | None) -> Terrain:
    """The Terrain of a /run/info "terrain" object; None (a log from before it was logged): flat."""
    if not payload:
        return Terrain()
    pair = lambda v: (float(v[0]), float(v[1]))
    return Terrain(
        patches=tuple(Patch(pair(p["x_m"]), pair(p["y_m"]), float(p["z_m"])) for p in payload.get("patches", [])),
        ramps=tuple(Ramp(pair(r["x_m"]), pair(r["y_m"]), float(r["z_m"]), float(r["slope_deg"]))
                    for r in payload.get("ramps", [])),
        overhangs=tuple(Overhang(pair(o["x_m"]), pair(o["y_m"]), pair(o["z_m"]))
                        for o in payload.get("overhangs", [])))


def footstep_payload(footstep: Footstep) -> dict:
    """A Footstep as a /planner/plan footsteps item (region and slope included when set)."""
    payload = dataclasses.asdict(footstep)
    if footstep.region is None:
        payload.pop("region")
    return payload


def validation_errors(topic: str, payload: dict) -> list[str]:
    """Messages of every way `payload` breaks the schema of `topic` (needs the jsonschema package)."""
    import jsonschema

    validator = jsonschema.Draft7Validator({**TOPIC_SCHEMAS, **PHYSICS_TOPIC_SCHEMAS}[topic])
    return [f"{'.'.join(map(str, e.path)) or '<root>'}: {e.message}" for e in validator.iter_errors(payload)]

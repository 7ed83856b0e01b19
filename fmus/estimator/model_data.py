"""The robot's kinematic tree as plain data, for the estimator's C++ core.

The core has no URDF parser: it builds its Pinocchio model (fmus/native/src/estimator/
robot_model.cpp) from the description that model_description() makes of the Python
pinocchio.Model (built from the URDF with a free-flyer root), joint by joint and frame by frame
in the model's order, so that joint, frame and configuration indices are the same in both.

A joint is (name, kind, parent joint, axis, rotation 3x3, translation m, mass kg, CoM m,
rotational inertia kg m^2 about the CoM): kind "free_flyer", "revolute_x", "revolute_y",
"revolute_z" or "revolute" (about the unit axis; (0, 0, 1) for the others), the placement in the
parent joint's frame, the inertia of all the bodies the joint carries in its frame. A frame is
(name, kind, parent joint, parent frame, rotation 3x3, translation m): kind "op", "joint",
"fixed_joint", "body" or "sensor", the placement in the parent joint's frame. Joint 0 and frame
0 (the universe) are left out: every model has them.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from ismpc.fmus.common.errors import ConfigError

_AXIS_KINDS = {"JointModelRX": "revolute_x", "JointModelRY": "revolute_y", "JointModelRZ": "revolute_z"}
_FRAME_KINDS = {"OP_FRAME": "op", "JOINT": "joint", "FIXED_JOINT": "fixed_joint", "BODY": "body",
                "SENSOR": "sensor"}


def _joint_kind(joint) -> tuple[str, np.ndarray]:
    name = joint.shortname()
    if name == "JointModelFreeFlyer":
        return "free_flyer", np.array([0.0, 0.0, 1.0])
    if name in _AXIS_KINDS:
        return _AXIS_KINDS[name], np.array([0.0, 0.0, 1.0])
    if name == "JointModelRevoluteUnaligned":
        return "revolute", np.array(joint.extract().axis, dtype=float)
    raise ConfigError(f"a {name} joint: the estimator's C++ core knows free-flyer and revolute joints only")


def model_description(model: pin.Model) -> tuple[list[tuple], list[tuple]]:
    """(joints, frames) of model, from joint 1 and frame 1 on (see the module docstring)."""
    if model.inertias[0].mass != 0.0:
        raise ConfigError("the universe of the robot model carries a mass: no root joint to hold it")
    joints = []
    for j in range(1, model.njoints):
        kind, axis = _joint_kind(model.joints[j])
        placement, inertia = model.jointPlacements[j], model.inertias[j]
        joints.append((model.names[j], kind, int(model.parents[j]), axis, np.array(placement.rotation),
                       np.array(placement.translation), float(inertia.mass), np.array(inertia.lever),
                       np.array(inertia.inertia)))
    frames = [(f.name, _FRAME_KINDS[f.type.name], int(f.parentJoint), int(f.parentFrame),
               np.array(f.placement.rotation), np.array(f.placement.translation))
              for f in list(model.frames)[1:]]
    return joints, frames

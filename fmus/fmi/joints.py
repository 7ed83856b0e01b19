"""The joints of the shipped robots as FMI indices: q[i] of the kinematics FMU, q_meas[i] of the
estimator FMU. Index i is the i-th joint of a robot's URDF joint order; an FMU has room for the
robot with the most joints, and each description names the joint of every robot."""
from __future__ import annotations

from ismpc.robots import ROBOT_NAMES, load_robot

JOINT_NAMES = {name: load_robot(name).joint_names for name in ROBOT_NAMES}
N_JOINTS = max(len(j) for j in JOINT_NAMES.values())


def joint_text(i: int) -> str:
    """The joint of index i of every robot ("hrp4 <name>, op3 <name>"; "(unused)" past its last)."""
    return ", ".join(f"{robot} {names[i] if i < len(names) else '(unused)'}"
                     for robot, names in JOINT_NAMES.items())

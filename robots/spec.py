"""RobotSpec: a robot's URDF, frames, stance and gait defaults, loaded from robots/<name>/robot.yaml."""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import yaml

from ..fmus.common.errors import ConfigError

ROBOTS_DIR = Path(__file__).resolve().parent
ROBOT_NAMES = ("hrp4", "op3")
PLANNER_KEYS = ("alpha", "T_bar_s", "L_bar_m", "L_max_m", "double_support_fraction", "foot_distance_m")
CROUCH_KEYS = ("lean_start_m", "lean_full_m", "lean_max_deg", "heel_lift_below_m")


@dataclass(frozen=True)
class RobotSpec:
    """Everything the controllers and the plant need to know about one robot. Lengths in m."""

    name: str
    urdf_path: Path                       # absolute
    mass_kg: float                        # total, summed over the URDF's links
    base_link: str                        # root link (waist)
    torso_link: str                       # frame whose orientation the IK keeps upright
    left_sole_frame: str                  # sole centre, on the sole surface, z up
    right_sole_frame: str
    foot_length_m: float                  # sole box, along the foot's x
    foot_width_m: float
    initial_posture_rad: dict[str, float]  # every actuated joint: the bent-knee stance
    com_height_m: float                   # CoM above the soles in that stance (default reference)
    fall_base_height_m: float             # base link origin below this height above ground: fallen
    head_height_m: float                  # top of the head above the soles in the stance
    mpc: dict[str, Any]                   # ismpc.fmus.mpc.params.MpcParams fields (mass from URDF)
    planner: dict[str, float]             # alpha, T_bar_s, L_bar_m, L_max_m, double_support_fraction,
                                          # foot_distance_m
    joint_names: tuple[str, ...]          # actuated joints in URDF order
    crouch: dict[str, float] = field(default_factory=dict)   # CROUCH_KEYS (kinematics in a crouch); {}: none
    arm_swing: dict[str, Any] | None = None   # ismpc.fmus.kinematics.arm_swing.ArmSwing fields; None: none
    run_stabiliser: dict[str, float] | None = None   # ismpc.fmus.kinematics.stabiliser.RunStabiliser fields
    heading_time_constant_s: float | None = None     # ismpc.fmus.kinematics.heading filter; None: off
    max_speed_mps: float | None = None    # top commanded forward speed measured; None: the walking limit
    actuators: dict[str, Any] | None = None   # drive figures (orchestrator/plant/actuators.py); None: ideal

    def mpc_params(self):
        """The MPC parameters as an MpcParams (ConfigError if a field is unknown)."""
        from ..fmus.mpc.params import MpcParams

        names = {f.name for f in fields(MpcParams)}
        unknown = sorted(set(self.mpc) - names)
        if unknown:
            raise ConfigError(f"robots/{self.name}/robot.yaml: unknown mpc field(s) {unknown}; "
                              f"valid: {sorted(names)}")
        return MpcParams(**self.mpc)


def urdf_mass_and_joints(urdf_path: Path) -> tuple[float, tuple[str, ...], dict[str, tuple[float, float]]]:
    """Total mass (kg), actuated joint names in file order and their (lower, upper) limits (rad)."""
    root = ET.parse(urdf_path).getroot()
    mass = round(sum(float(m.get("value")) for m in root.iter("mass")), 9)
    names, limits = [], {}
    for joint in root.iter("joint"):
        if joint.get("type") in ("revolute", "prismatic", "continuous"):
            names.append(joint.get("name"))
            lim = joint.find("limit")
            limits[joint.get("name")] = (float(lim.get("lower", -math.inf)),
                                         float(lim.get("upper", math.inf)))
    return mass, tuple(names), limits


def _require(data: dict, key: str, where: str) -> Any:
    if key not in data:
        raise ConfigError(f"{where}: missing key '{key}'; add it (see robots/hrp4/robot.yaml)")
    return data[key]


def load_robot(name: str) -> RobotSpec:
    """The RobotSpec of robot name ('hrp4' or 'op3'); unknown names raise ConfigError."""
    if name not in ROBOT_NAMES:
        raise ConfigError(f"unknown robot {name!r}; valid robots: {', '.join(ROBOT_NAMES)}")
    yaml_path = ROBOTS_DIR / name / "robot.yaml"
    where = str(yaml_path)
    data = yaml.safe_load(yaml_path.read_text())
    urdf_path = (yaml_path.parent / _require(data, "urdf", where)).resolve()
    if not urdf_path.exists():
        raise ConfigError(f"{where}: URDF {urdf_path} not found; run python -m ismpc.robots.urdf_gen")
    mass_kg, joint_names, limits = urdf_mass_and_joints(urdf_path)

    posture = {j: 0.0 for j in joint_names}
    for joint, angle_deg in _require(data, "initial_posture_deg", where).items():
        if joint not in posture:
            raise ConfigError(f"{where}: initial_posture_deg names unknown joint {joint!r}; "
                              f"valid: {', '.join(joint_names)}")
        lo, hi = limits[joint]
        angle = math.radians(float(angle_deg))
        if not lo <= angle <= hi:
            raise ConfigError(f"{where}: initial posture of {joint} ({angle_deg} deg) is outside "
                              f"its limits [{math.degrees(lo):.1f}, {math.degrees(hi):.1f}] deg")
        posture[joint] = angle

    planner = {k: float(v) for k, v in _require(data, "planner", where).items()}
    missing = [k for k in PLANNER_KEYS if k not in planner]
    if missing:
        raise ConfigError(f"{where}: planner lacks {missing}")
    mpc = dict(_require(data, "mpc", where))
    mpc["mass_kg"] = mass_kg
    crouch = {k: float(v) for k, v in (data.get("crouch") or {}).items()}
    if crouch and sorted(crouch) != sorted(CROUCH_KEYS):
        raise ConfigError(f"{where}: crouch needs exactly {list(CROUCH_KEYS)}, got {sorted(crouch)}")
    return RobotSpec(
        name=name, urdf_path=urdf_path, mass_kg=mass_kg,
        base_link=_require(data, "base_link", where), torso_link=_require(data, "torso_link", where),
        left_sole_frame=_require(data, "left_sole_frame", where),
        right_sole_frame=_require(data, "right_sole_frame", where),
        foot_length_m=float(_require(data, "foot_length_m", where)),
        foot_width_m=float(_require(data, "foot_width_m", where)),
        initial_posture_rad=posture,
        com_height_m=float(_require(data, "com_height_m", where)),
        fall_base_height_m=float(_require(data, "fall_base_height_m", where)),
        head_height_m=float(_require(data, "head_height_m", where)),
        mpc=mpc, planner=planner, joint_names=joint_names, crouch=crouch,
        arm_swing=_arm_swing(data, joint_names, where),
        run_stabiliser=_run_stabiliser(data),
        heading_time_constant_s=_positive_or_none(data, "heading_time_constant_s", where),
        max_speed_mps=_positive_or_none(data, "max_speed_mps", where),
        actuators=data.get("actuators"),
    )


def _positive_or_none(data: dict, key: str, where: str) -> float | None:
    """An optional positive number of robot.yaml (None when absent)."""
    value = data.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise ConfigError(f"{where}: {key} must be a positive number, got {value!r}")
    return float(value)


def _run_stabiliser(data: dict) -> dict[str, float] | None:
    """The optional run_stabiliser mapping of robot.yaml (RunStabiliser fields, floats)."""
    stab = data.get("run_stabiliser")
    return None if stab is None else {key: float(value) for key, value in stab.items()}


def _arm_swing(data: dict, joint_names: tuple[str, ...], where: str) -> dict[str, Any] | None:
    """The optional arm_swing mapping of robot.yaml, its joints checked against the URDF."""
    arm = data.get("arm_swing")
    if arm is None:
        return None
    for key in ("left_joint", "right_joint"):
        if _require(arm, key, f"{where}: arm_swing") not in joint_names:
            raise ConfigError(f"{where}: arm_swing.{key} names unknown joint {arm[key]!r}; "
                              f"valid: {', '.join(joint_names)}")
    return dict(arm)

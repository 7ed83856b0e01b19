"""The robot's drives in the physics: a speed limit, a torque-speed envelope, damping, friction and
reflected rotor inertia per joint (robots/<robot>/robot.yaml `actuators`, figures in
robots/README.md).

- Speed: PyBullet clamps each joint's velocity to its no-load speed (changeDynamics
  maxJointVelocity), whatever drives it.
- Torque: a linear motor curve. Driving (torque and velocity of one sign) the torque available
  falls from the stall torque at rest to zero at the no-load speed, tau <= tau_s (1 - |w| / w_0),
  so the mechanical power is at most tau_s w_0 / 4; braking, the full stall torque is
  available. The position servo's force limit is set to that bound before every physics step,
  from the joint's velocity and the sign of the torque it applied in the last one.
- Coulomb friction takes friction_Nm off what the motor delivers at the joint; viscous damping is
  PyBullet's joint damping (tau = -d w).
- Reflected rotor inertia (I_rotor N^2 of a rotor behind an N:1 gear) is added to the child
  link's inertia about the joint axis: PyBullet has no joint armature, and about its own axis the
  two are the same (the coupling to the other joints through the link's rotation is neglected).
"""
from __future__ import annotations

import fnmatch
from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import ConfigError

FIELDS = ("no_load_speed_radps", "damping_Nmsprad", "friction_Nm", "rotor_inertia_kgm2")
_MIN_FORCE_N_M = 1e-3      # PyBullet treats force 0 as "no motor"; keep a token servo force


@dataclass(frozen=True)
class Actuators:
    """Per-joint drive figures, in the robot's joint order (arrays of len(joints))."""

    joints: tuple[str, ...]
    stall_torque_Nm: np.ndarray
    no_load_speed_radps: np.ndarray
    damping_Nmsprad: np.ndarray
    friction_Nm: np.ndarray
    rotor_inertia_kgm2: np.ndarray

    def force_limits_Nm(self, velocities_radps: np.ndarray, applied_Nm: np.ndarray) -> np.ndarray:
        """The servo force limit of each joint for the next physics step (see the module)."""
        w = np.asarray(velocities_radps, float)
        braking = np.asarray(applied_Nm, float) * w < 0.0
        driving = self.stall_torque_Nm * np.maximum(1.0 - np.abs(w) / self.no_load_speed_radps, 0.0)
        limit = np.where(braking, self.stall_torque_Nm, driving) - self.friction_Nm
        return np.maximum(limit, _MIN_FORCE_N_M)

    def peak_power_W(self) -> np.ndarray:
        """tau_s w_0 / 4: the most power a linear motor curve delivers (at half the no-load speed)."""
        return self.stall_torque_Nm * self.no_load_speed_radps / 4.0


def actuators_from_spec(table: dict, joints: tuple[str, ...], efforts_Nm: np.ndarray,
                        where: str) -> Actuators:
    """The Actuators of robot.yaml's `actuators` mapping: `default` figures, then `joints`
    entries whose name patterns (fnmatch, e.g. "*_HIP_P") match a joint, later entries winning;
    `stall_torque_Nm` defaults to the URDF effort limit."""
    if not isinstance(table, dict) or "default" not in table:
        raise ConfigError(f"{where}: actuators needs a `default` mapping of {', '.join(FIELDS)}")
    rows = {}
    for i, joint in enumerate(joints):
        row = {"stall_torque_Nm": float(efforts_Nm[i]), **table["default"]}
        for pattern, values in (table.get("joints") or {}).items():
            if fnmatch.fnmatchcase(joint, pattern):
                row.update(values)
        unknown = sorted(set(row) - set(FIELDS) - {"stall_torque_Nm"})
        missing = [f for f in FIELDS if f not in row]
        if unknown or missing:
            raise ConfigError(f"{where}: actuators of {joint}: unknown {unknown}, missing {missing}; "
                              f"the fields are stall_torque_Nm, {', '.join(FIELDS)}")
        rows[joint] = row
    columns = {f: np.array([float(rows[j][f]) for j in joints]) for f in ("stall_torque_Nm", *FIELDS)}
    for name, values in columns.items():
        floor_ok = values > 0 if name in ("stall_torque_Nm", "no_load_speed_radps") else values >= 0
        if not np.all(floor_ok & np.isfinite(values)):
            bad = [j for j, ok in zip(joints, floor_ok & np.isfinite(values)) if not ok]
            raise ConfigError(f"{where}: actuators {name} of {bad} must be "
                              f"{'> 0' if name in ('stall_torque_Nm', 'no_load_speed_radps') else '>= 0'}")
    return Actuators(tuple(joints), **columns)

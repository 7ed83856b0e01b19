"""The estimator: SensorReadings in, what the controllers read (an Estimate) out.

Each control period, from the readings of its end (SensorReadings, readings.py):

1. forward kinematics from the IMU orientation and the encoders: the soles' rotations, which
   turn each ankle force/torque sensor's force and centre of pressure into the world;
2. the CoM filter's prediction over the period from the measured force (where the CoM should be);
3. the leg kinematics (leg_kinematics.py): the feet bearing load (a normal force above
   load_threshold_N, 5 % of the robot's weight) place the base, the soles and the kinematic CoM;
   a foot without load stays anchored while it agrees with the prediction of step 2, which also
   places the first foot to land after a flight;
4. the ZMP: the feet's CoPs in the world, weighted by their normal forces;
5. the CoM filter (com_filter.py) predicts with the ZMP and the force, and fuses the kinematic CoM.

The filter's mass is weighed on the force sensors over the first WEIGH_S, from rest (the
URDF's before): a mass error of the model (plant.mass_scale) would otherwise bias Newton's law
by the error times g.

A foot touches the ground when its normal force exceeds touch_threshold_N (three standard
deviations of the force noise; any force without noise): its CoP then counts in the ZMP, and
sole_contact is set (PlantState.sole_contact's meaning). A foot stands on the ground while it is
anchored, from its first period with load until it leaves its spot without load; its sole pose
is reported then (NaN otherwise, as for the plant's ground truth). Readings that do not advance
in time (a delay's first periods) leave the estimate as it was. With a sensor delay the estimate
is of the readings' instant: no prediction to the present.

The estimate is the C++ core's (ismpc._native.estimator, fmus/native/src/estimator: the same
steps) unless StateEstimator.use_native_core is False or the terrain map is a function it cannot
take (the core takes partial(ismpc.fmus.common.terrain.ground_height_m, terrain) or none); the
Python implementation below is the reference of the tests.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.constants import GRAVITY_MPS2
from ismpc.fmus.estimator import com_filter, native_core
from ismpc.fmus.estimator.com_filter import ComFilter
from ismpc.fmus.estimator.leg_kinematics import SIDES, LegKinematics

CONTACT_FORCE_MIN_N = 1e-6      # the PyBullet plant's contact threshold
LOAD_FRACTION = 0.05            # a foot bears load above this fraction of the robot's weight
WEIGH_S = 0.5                   # the robot weighs itself on its sensors over its first WEIGH_S, from rest
NAN3 = (float("nan"),) * 3


@dataclass(frozen=True)
class Estimate:
    """The estimated state at t_s (the readings' time), world frame; NaN where unknown."""

    t_s: float
    com_position_m: np.ndarray
    com_velocity_mps: np.ndarray
    kinematic_com_m: np.ndarray        # the leg kinematics' CoM, before the filter (NaN in a flight)
    zmp_m: np.ndarray                  # the feet's centre of pressure; NaN without force
    base_position_m: np.ndarray
    base_orientation_quat_xyzw: np.ndarray
    left_contact: bool                 # the foot stands on the ground (anchored by the leg kinematics)
    right_contact: bool
    sole_contact: bool                 # a foot's sensor read a force (touch_threshold_N) in the period
    left_sole_yaw_rad: float = float("nan")     # NaN for a foot off the ground
    right_sole_yaw_rad: float = float("nan")
    left_sole_position_m: tuple[float, float, float] = NAN3
    right_sole_position_m: tuple[float, float, float] = NAN3
    stance: tuple[str, ...] = ()       # the feet the base was placed from


class StateEstimator:
    """Leg kinematics and the CoM filter of one robot at the control period period_s. The foot
    size and the terrain map (ground_height_m(x, y) -> m or None) set the soles' heights
    (leg_kinematics.py); force_noise_std_N the contact threshold; horizontal the CoM filter's
    horizontal model (com_filter.py; None: its default)."""

    # the estimate is the C++ core's; False: the Python implementation (a reference path for
    # the tests, which set it on a subclass or for the time of a check)
    use_native_core = True

    def __init__(self, urdf_path: str, left_sole_frame: str, right_sole_frame: str,
                 joint_names: tuple[str, ...], period_s: float, foot_length_m: float = 0.0,
                 foot_width_m: float = 0.0, force_noise_std_N: float = 0.0, horizontal: str | None = None,
                 ground_height_m=None) -> None:
        if not period_s > 0:
            raise ConfigError(f"the estimator's period must be positive, got {period_s!r}")
        self.legs = LegKinematics(urdf_path, left_sole_frame, right_sole_frame, joint_names, foot_length_m,
                                  foot_width_m, ground_height_m)
        self.period_s = float(period_s)
        self.force_noise_std_N = float(force_noise_std_N)
        self.touch_threshold_N = max(CONTACT_FORCE_MIN_N, 3.0 * force_noise_std_N)
        self.load_threshold_N = max(self.touch_threshold_N, LOAD_FRACTION * self.legs.mass_kg * GRAVITY_MPS2)
        self.horizontal = com_filter.HORIZONTAL_MODEL if horizontal is None else horizontal
        self.filter: ComFilter | None = None
        self._weighing: dict | None = None   # the force's integrals, the CoM z at 0 and at the last anchor
        self.estimate: Estimate | None = None
        self._native = None
        if self.use_native_core:
            self._native = native_core.make_core(self.legs.model, left_sole_frame, right_sole_frame, joint_names,
                                                 self.period_s, foot_length_m, foot_width_m, self.force_noise_std_N,
                                                 self.horizontal, ground_height_m)

    def reset(self, readings, base_position_m) -> Estimate:
        """Standing still on both feet, the base link origin at base_position_m (the start pose)."""
        if self._native is not None:
            base = [float(x) for x in np.asarray(base_position_m, dtype=float)]
            self.estimate = _estimate_out(self._native.reset(*native_core.readings_in(readings), base))
            return self.estimate
        kin = self.legs.reset(base_position_m, readings.imu_orientation_quat_xyzw, readings.joint_positions_rad)
        self.filter = ComFilter(self.period_s, self.legs.mass_kg, kin.com_position_m,
                                accel_std_mps2=self._accel_std_mps2(), horizontal=self.horizontal)
        self._weighing = {"impulse_Ns": 0.0, "integral_Ns2": 0.0, "z0_m": float(kin.com_position_m[2]),
                          "at": None}
        _, normals, zmp = self._contacts(readings, kin)
        self.estimate = self._estimate(readings, kin, zmp, normals)
        return self.estimate

    def _accel_std_mps2(self) -> tuple[float, float, float]:
        """The CoM filter's process noise: its model's, and the force noise of both feet over the
        mass where Newton's law uses the measured force."""
        model = com_filter.ACCEL_STD_MPS2[self.horizontal]
        force = math.sqrt(2.0) * self.force_noise_std_N / self.legs.mass_kg
        newton = (False, False, True) if self.horizontal == "pendulum" else (True,) * 3
        return tuple(math.hypot(a, force) if n else a for a, n in zip(model, newton))

    def update(self, readings) -> Estimate:
        """The estimate for one control period's readings (SensorReadings)."""
        if self.estimate is None:
            raise ConfigError("StateEstimator.update before reset(): reset it on the robot's feet")
        if readings.t_s <= self.estimate.t_s + 1e-9:
            return self.estimate
        if self._native is not None:
            self.estimate = _estimate_out(self._native.update(*native_core.readings_in(readings)))
            return self.estimate
        quat, joints = readings.imu_orientation_quat_xyzw, readings.joint_positions_rad
        offsets = self.legs.offsets(quat, joints)
        rotations = offsets[2]
        normals = {s: float(readings.force_N(s)[2]) for s in SIDES}
        load = {s: normals[s] if normals[s] > self.load_threshold_N else 0.0 for s in SIDES}
        touching = [s for s in SIDES if normals[s] > self.touch_threshold_N]
        force_N = sum((rotations[s] @ readings.force_N(s) for s in touching), np.zeros(3))
        guess = self.filter.predicted_position_m(None, force_N)   # (the CoP needs the soles' positions)
        kin = self.legs.locate(offsets, load, guess)
        forces, normals, zmp = self._contacts(readings, kin)
        force_N = sum((forces[s] for s in touching), np.zeros(3))
        self._weigh(readings.t_s, float(force_N[2]), kin)
        self.filter.predict(zmp, force_N)
        if kin.anchored:
            self.filter.update(kin.com_position_m)
        self.estimate = self._estimate(readings, kin, zmp, normals)
        return self.estimate

    def _weigh(self, t_s: float, vertical_force_N: float, kin) -> None:
        """The robot weighs itself over its first WEIGH_S, from rest: with I(t) the double integral
        of the measured vertical force, its CoM rises by I / m - g t^2 / 2 (the leg kinematics',
        at the last period of the window with a foot anchored), so m = I / (rise + g t^2 / 2):
        the CoM filter's mass from then on (the URDF's until then, or when the mass found is off
        from it by more than a factor of 2)."""
        if self._weighing is None:
            return
        w, t = self._weighing, self.period_s
        if t_s <= WEIGH_S + 1e-9:
            w["integral_Ns2"] += w["impulse_Ns"] * t + vertical_force_N * t * t / 2
            w["impulse_Ns"] += vertical_force_N * t
            if kin.anchored:
                w["at"] = (t_s, w["integral_Ns2"], float(kin.com_position_m[2]))
            return
        self._weighing = None
        if w["at"] is None:
            return
        t_end, integral_Ns2, z_m = w["at"]
        divisor = z_m - w["z0_m"] + GRAVITY_MPS2 * t_end ** 2 / 2
        mass_kg = integral_Ns2 / divisor if divisor > 0 else 0.0
        if 0.5 < mass_kg / self.legs.mass_kg < 2.0:
            self.filter.mass_kg = mass_kg

    def _contacts(self, readings, kin) -> tuple[dict, dict, np.ndarray]:
        """({side: force N, world}, {side: normal force N}, ZMP m: NaN without force)."""
        forces, normals, weighted, total = {}, {}, np.zeros(3), 0.0
        for s in SIDES:
            rot, f_sole = kin.sole_rotations[s], np.asarray(readings.force_N(s), float)
            forces[s], normals[s] = rot @ f_sole, float(f_sole[2])
            cop = np.asarray(readings.cop_m(s), float)
            if normals[s] > self.touch_threshold_N and np.all(np.isfinite(cop)):
                point = kin.sole_positions_m[s] + rot @ np.array([cop[0], cop[1], 0.0])
                if np.all(np.isfinite(point)):
                    weighted, total = weighted + normals[s] * point, total + normals[s]
        return forces, normals, weighted / total if total > 0 else np.full(3, np.nan)

    def _estimate(self, readings, kin, zmp: np.ndarray, normals: dict) -> Estimate:
        ground = {s: s in self.legs.anchors for s in SIDES}
        sole = {s: (tuple(float(v) for v in kin.sole_positions_m[s]), kin.sole_yaw_rad(s)) if ground[s]
                else (NAN3, float("nan")) for s in SIDES}
        return Estimate(
            t_s=float(readings.t_s), com_position_m=self.filter.position_m,
            com_velocity_mps=self.filter.velocity_mps,
            kinematic_com_m=kin.com_position_m if kin.anchored else np.full(3, np.nan), zmp_m=zmp,
            base_position_m=kin.base_position_m,
            base_orientation_quat_xyzw=np.asarray(readings.imu_orientation_quat_xyzw, float),
            left_contact=ground["left"], right_contact=ground["right"],
            sole_contact=any(normals[s] > self.touch_threshold_N for s in SIDES),
            left_sole_yaw_rad=sole["left"][1], right_sole_yaw_rad=sole["right"][1],
            left_sole_position_m=sole["left"][0], right_sole_position_m=sole["right"][0],
            stance=kin.anchored)


def _estimate_out(d: dict) -> Estimate:
    """The Estimate of the C++ core's fields."""
    return Estimate(**d)

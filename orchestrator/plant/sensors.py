"""What a humanoid's sensors give: joint encoders, an IMU in the waist and a 6-axis
force/torque sensor at each ankle, read from the PyBullet plant at each control period.

- Encoders: joint positions (rad) and velocities (rad/s), spec.joint_names order.
- IMU (the base link frame): orientation quaternion xyzw (world from base), angular velocity
  in the base frame, and the specific force (linear acceleration minus gravity, so +g up when
  at rest) of the base link origin in the base frame, from its velocity change over the period.
- F/T per ankle: the ground's force on the foot (N) averaged over the period's physics steps
  (a sensor with its filter) and the foot's centre of pressure, both in the sole frame (the
  sensor's axes; the CoP on the sole plane, x and y). The period's world-frame sums are turned
  into the sole frame of the period's end (exact for a foot at rest on the ground). The CoP is
  NaN for a foot that carried no force in the period.

Noise (plant.sensor_noise, seeded by the scenario's seed) is white and Gaussian, per component:

| signal                          | standard deviation |
|---------------------------------|--------------------|
| encoder position                | 1e-4 rad           |
| encoder velocity                | 0.01 rad/s         |
| IMU orientation (small rotation about each base axis) | 0.002 rad |
| gyro (angular velocity)         | 0.005 rad/s        |
| accelerometer (specific force)  | 0.05 m/s^2         |
| F/T force                       | 2 N                |
| F/T centre of pressure          | 2 mm               |

A delay (plant.sensor_delay_ticks = k) hands out the readings of k control periods earlier (a
FIFO; before k periods have passed, the first reading).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import replace

import numpy as np

from ismpc.fmus.common.constants import GRAVITY_MPS2
from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.estimator.readings import SensorReadings
from ismpc.orchestrator.plant.measurement import CONTACT_FORCE_MIN_N, frozen, scan_contacts

SIDES = ("left", "right")
NOISE_STD = {"encoder_rad": 1e-4, "encoder_radps": 0.01, "orientation_rad": 0.002,
             "gyro_radps": 0.005, "accelerometer_mps2": 0.05, "force_N": 2.0, "cop_m": 0.002}


class FootWrenches:
    """The ground's contact forces on each foot summed over the physics steps of a control period
    (world frame): force (3), normal force and the contact points weighted by the normal force."""

    def __init__(self, foot_links: dict[str, int]) -> None:
        self.feet = tuple(foot_links[s] for s in SIDES)
        self.steps = 0
        self.sums = [[0.0] * 7 for _ in SIDES]   # fx, fy, fz, f_normal, weighted x, y, z

    def add(self, points, world) -> None:
        """One physics step's getContactPoints(bodyA=robot) tuples (the plant adds its own with
        measurement.scan_contacts, which also gives the step's events)."""
        self.steps += 1
        scan_contacts(points, self.feet, world, self.sums)

    def means(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """(mean force N, centre of pressure m: NaN without force) of a foot, world frame."""
        s = self.sums[SIDES.index(side)]
        force = np.array(s[:3]) / max(self.steps, 1)
        cop = np.array(s[4:]) / s[3] if s[3] > CONTACT_FORCE_MIN_N * max(self.steps, 1) else np.full(3, np.nan)
        return force, cop


def read_sensors(plant, measurement, previous_velocity_mps: np.ndarray | None,
                 period_s: float) -> tuple[SensorReadings, np.ndarray]:
    """The clean readings of the PyBullet plant (plant.PybulletPlant) at its measurement, and the
    base link origin's world velocity for the next call (the accelerometer's difference over
    period_s; None: at rest before, as at the start)."""
    m = measurement
    rot = _matrix(m.base_orientation_quat_xyzw)
    velocity = np.asarray(m.base_linear_velocity_mps, float)
    accel = np.zeros(3) if previous_velocity_mps is None else (velocity - previous_velocity_mps) / period_s
    names = plant.spec.joint_names
    wrenches = plant.foot_wrenches
    if wrenches is None:   # before any step: the instant's contacts
        wrenches = FootWrenches(plant.body.foot_links)
        wrenches.add(plant.client.getContactPoints(bodyA=plant.body.body_id), plant.world)
    ft = {}
    for side in SIDES:
        frame = plant.spec.left_sole_frame if side == "left" else plant.spec.right_sole_frame
        origin, quat = plant.client.getLinkState(plant.body.body_id, plant.body.link_index[frame])[4:6]
        sole = _matrix(quat)
        force, cop = wrenches.means(side)
        ft[side] = (sole.T @ force, (sole.T @ (cop - np.asarray(origin)))[:2])
    readings = SensorReadings(
        t_s=m.t_s,
        joint_positions_rad=frozen([m.joint_positions_rad[j] for j in names]),
        joint_velocities_radps=frozen([m.joint_velocities_radps[j] for j in names]),
        imu_orientation_quat_xyzw=frozen(m.base_orientation_quat_xyzw),
        imu_angular_velocity_radps=frozen(rot.T @ np.asarray(m.base_angular_velocity_radps, float)),
        imu_specific_force_mps2=frozen(rot.T @ (accel + np.array([0.0, 0.0, GRAVITY_MPS2]))),
        left_force_N=frozen(ft["left"][0]), right_force_N=frozen(ft["right"][0]),
        left_cop_m=frozen(ft["left"][1]), right_cop_m=frozen(ft["right"][1]))
    return readings, velocity


class SensorChannel:
    """Noise (optional, seeded) and a delay of whole control periods on the readings."""

    def __init__(self, noise: bool = False, delay_ticks: int = 0, seed: int = 0) -> None:
        if isinstance(delay_ticks, bool) or int(delay_ticks) != delay_ticks or delay_ticks < 0:
            raise ConfigError(f"plant.sensor_delay_ticks must be an integer >= 0, got {delay_ticks!r}")
        self.noise = bool(noise)
        self.delay_ticks = int(delay_ticks)
        self.rng = np.random.default_rng(seed)
        self._fifo: deque[SensorReadings] = deque(maxlen=self.delay_ticks + 1)

    def __call__(self, clean: SensorReadings) -> SensorReadings:
        """The reading handed out now for the clean reading of this period."""
        self._fifo.append(self.noisy(clean) if self.noise else clean)
        return self._fifo[0]

    def noisy(self, r: SensorReadings) -> SensorReadings:
        """r with the white noise of NOISE_STD added."""
        std, rng = NOISE_STD, self.rng
        add = lambda a, s: frozen(np.asarray(a) + rng.normal(0.0, s, np.shape(a)))
        turn = _quat_from_rotvec(rng.normal(0.0, std["orientation_rad"], 3))
        return replace(
            r, joint_positions_rad=add(r.joint_positions_rad, std["encoder_rad"]),
            joint_velocities_radps=add(r.joint_velocities_radps, std["encoder_radps"]),
            imu_orientation_quat_xyzw=frozen(_quat_multiply(r.imu_orientation_quat_xyzw, turn)),
            imu_angular_velocity_radps=add(r.imu_angular_velocity_radps, std["gyro_radps"]),
            imu_specific_force_mps2=add(r.imu_specific_force_mps2, std["accelerometer_mps2"]),
            left_force_N=add(r.left_force_N, std["force_N"]), right_force_N=add(r.right_force_N, std["force_N"]),
            left_cop_m=add(r.left_cop_m, std["cop_m"]), right_cop_m=add(r.right_cop_m, std["cop_m"]))


def _matrix(quat_xyzw) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in quat_xyzw)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def _quat_from_rotvec(v: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(v))
    if angle < 1e-12:
        return np.array([0.0, 0.0, 0.0, 1.0])
    axis = v / angle
    return np.array([*(axis * math.sin(angle / 2)), math.cos(angle / 2)])


def _quat_multiply(a, b) -> np.ndarray:
    """a * b (xyzw): b applied in a's frame."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz])

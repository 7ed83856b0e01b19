"""What the plant measures: the frozen Measurement, and contact forces, ZMP and contact events."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ismpc.orchestrator.plant.robot import RobotBody
from ismpc.orchestrator.plant.world import World

CONTACT_FORCE_MIN_N = 1e-6     # a foot is in contact when its normal forces sum above this

# indices into a PyBullet contact point tuple
_BODY_B, _LINK_A, _POS_ON_B, _NORMAL_ON_B, _NORMAL_FORCE = 2, 3, 6, 7, 9
_FRICTION_1, _DIR_1, _FRICTION_2, _DIR_2 = 10, 11, 12, 13


@dataclass(frozen=True)
class Measurement:
    """The robot's state at t_s, world frame, z up. Arrays are read-only numpy arrays."""

    t_s: float
    com_position_m: np.ndarray            # whole body, from the link masses
    com_velocity_mps: np.ndarray
    base_position_m: np.ndarray           # URDF base link frame origin (not its CoM)
    base_orientation_quat_xyzw: np.ndarray
    base_linear_velocity_mps: np.ndarray  # of the base link frame origin
    base_angular_velocity_radps: np.ndarray
    joint_positions_rad: dict[str, float]
    joint_velocities_radps: dict[str, float]
    left_force_N: float                   # normal force on the left foot, mean over the last control period
    right_force_N: float
    left_contact: bool
    right_contact: bool
    zmp_m: np.ndarray                     # centre of pressure over the last control period; NaN without force
    fallen: bool                          # latched from the first fall on
    fall_reason: str                      # "" while not fallen
    fall_time_s: float | None
    overhang_contact: bool                # some link touched an overhang since the last measure()
    sole_contact: bool                    # a sole touched the ground in a physics step since the last measure()
    left_sole_yaw_rad: float = float("nan")    # the sole's heading about z; NaN while it has no contact
    right_sole_yaw_rad: float = float("nan")
    # the sole frame's origin (world, m); NaN while the sole has no contact
    left_sole_position_m: tuple[float, float, float] = (float("nan"),) * 3
    right_sole_position_m: tuple[float, float, float] = (float("nan"),) * 3

    @property
    def total_force_N(self) -> float:
        return self.left_force_N + self.right_force_N


@dataclass(frozen=True)
class ContactSummary:
    """Ground contacts of the robot in the current physics state."""

    left_force_N: float
    right_force_N: float
    zmp_m: np.ndarray
    non_foot_ground_link: int | None      # a link other than a foot touching the ground, if any
    overhang: bool


def summarize_contacts(points, robot: RobotBody, world: World) -> ContactSummary:
    """Sum normal forces per foot, the centre of pressure and the contact events, from
    getContactPoints(bodyA=robot) tuples."""
    left, right = robot.foot_links["left"], robot.foot_links["right"]
    force = {left: 0.0, right: 0.0}
    weighted = np.zeros(3)
    total = 0.0
    non_foot, overhang = None, False
    for pt in points:
        body_b, link_a, f_n = pt[_BODY_B], pt[_LINK_A], pt[_NORMAL_FORCE]
        if body_b in world.overhang_ids:
            overhang = True
            continue
        if body_b not in world.ground_ids:
            continue
        if link_a in force:
            force[link_a] += f_n
        elif non_foot is None:
            non_foot = link_a
        weighted += f_n * np.asarray(pt[_POS_ON_B])
        total += f_n
    zmp = weighted / total if total > CONTACT_FORCE_MIN_N else np.full(3, np.nan)
    return ContactSummary(force[left], force[right], zmp, non_foot, overhang)


def scan_contacts(points, feet: tuple[int, int], world: World, wrench_sums: list[list[float]]):
    """One pass over a physics step's getContactPoints(bodyA=robot) tuples.

    Returns (left N, right N: the ground's normal forces on the feet; the sum of the ground
    contact points weighted by their normal forces, N m, as three floats; a non-foot link touching
    the ground or None; any overhang contact; a sole pressing on the ground with more than
    CONTACT_FORCE_MIN_N), and adds each foot's force (3), normal force and weighted points to
    wrench_sums[0] (left) and [1] (right) (sensors.FootWrenches.sums)."""
    left, right = feet
    ground, overhangs = world.ground_ids, world.overhang_ids
    f_left = f_right = 0.0
    wx = wy = wz = 0.0
    non_foot, overhang, sole = None, False, False
    for pt in points:
        body_b = pt[_BODY_B]
        if body_b in overhangs:
            overhang = True
            continue
        if body_b not in ground:
            continue
        f_n, link, p = pt[_NORMAL_FORCE], pt[_LINK_A], pt[_POS_ON_B]
        if link == left or link == right:
            if link == left:
                f_left += f_n
                s = wrench_sums[0]
            else:
                f_right += f_n
                s = wrench_sums[1]
            sole = sole or f_n > CONTACT_FORCE_MIN_N
            f1, f2, n, d1, d2 = pt[_FRICTION_1], pt[_FRICTION_2], pt[_NORMAL_ON_B], pt[_DIR_1], pt[_DIR_2]
            for a in range(3):
                s[a] += f_n * n[a] + f1 * d1[a] + f2 * d2[a]
                s[4 + a] += f_n * p[a]
            s[3] += f_n
        elif non_foot is None:
            non_foot = link
        wx += f_n * p[0]
        wy += f_n * p[1]
        wz += f_n * p[2]
    return f_left, f_right, (wx, wy, wz), non_foot, overhang, sole


@dataclass
class PeriodContacts:
    """Ground contact forces summed over the physics steps of a control period: their means are
    what a 6-axis force/torque sensor at each ankle gives once filtered over the period."""

    steps: int = 0
    left_N: float = 0.0
    right_N: float = 0.0
    weighted_x_Nm: float = 0.0
    weighted_y_Nm: float = 0.0
    weighted_z_Nm: float = 0.0

    def add(self, left_N: float, right_N: float, weighted_Nm) -> None:
        """One physics step's normal forces (N) and force-weighted contact points (3, N m)."""
        self.steps += 1
        self.left_N += left_N
        self.right_N += right_N
        self.weighted_x_Nm += weighted_Nm[0]
        self.weighted_y_Nm += weighted_Nm[1]
        self.weighted_z_Nm += weighted_Nm[2]

    def means(self) -> tuple[float, float, np.ndarray]:
        """(left N, right N, centre of pressure m: NaN without force) averaged over the steps."""
        total = self.left_N + self.right_N
        weighted = np.array([self.weighted_x_Nm, self.weighted_y_Nm, self.weighted_z_Nm])
        cop = weighted / total if total > CONTACT_FORCE_MIN_N else np.full(3, np.nan)
        return self.left_N / self.steps, self.right_N / self.steps, cop


def frozen(values) -> np.ndarray:
    """A read-only float array."""
    arr = np.array(values, dtype=float)
    arr.setflags(write=False)
    return arr

"""What the plant measures: the frozen Measurement, and contact forces, ZMP and contact events."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ismpc.orchestrator.plant.robot import RobotBody
from ismpc.orchestrator.plant.world import World

CONTACT_FORCE_MIN_N = 1e-6     # a foot is in contact when its normal forces sum above this

# indices into a PyBullet contact point tuple
_LINK_A, _BODY_B, _POS_ON_B, _NORMAL_FORCE = 3, 2, 6, 9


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


def foot_forces_N(points, robot: RobotBody, world: World) -> tuple[float, float, np.ndarray]:
    """(left, right) sums of the ground's normal forces on the feet (N), and the sum of the
    ground contact points weighted by their normal forces (N m, for the centre of pressure)."""
    left, right = robot.foot_links["left"], robot.foot_links["right"]
    f_left = f_right = 0.0
    weighted = np.zeros(3)
    for pt in points:
        if pt[_BODY_B] in world.ground_ids:
            f_n = pt[_NORMAL_FORCE]
            if pt[_LINK_A] == left:
                f_left += f_n
            elif pt[_LINK_A] == right:
                f_right += f_n
            weighted += f_n * np.asarray(pt[_POS_ON_B])
    return f_left, f_right, weighted


@dataclass
class PeriodContacts:
    """Ground contact forces summed over the physics steps of a control period: their means are
    what a 6-axis force/torque sensor at each ankle gives once filtered over the period."""

    steps: int = 0
    left_N: float = 0.0
    right_N: float = 0.0
    weighted_Nm: np.ndarray = None

    def add(self, left_N: float, right_N: float, weighted_Nm: np.ndarray) -> None:
        self.steps += 1
        self.left_N += left_N
        self.right_N += right_N
        self.weighted_Nm = weighted_Nm if self.weighted_Nm is None else self.weighted_Nm + weighted_Nm

    def means(self) -> tuple[float, float, np.ndarray]:
        """(left N, right N, centre of pressure m: NaN without force) averaged over the steps."""
        total = self.left_N + self.right_N
        cop = self.weighted_Nm / total if total > CONTACT_FORCE_MIN_N else np.full(3, np.nan)
        return self.left_N / self.steps, self.right_N / self.steps, cop


def events_only(points, robot: RobotBody, world: World) -> tuple[int | None, bool, bool]:
    """(a non-foot link touching the ground or None, any overhang contact, a sole pressing on the
    ground with more than CONTACT_FORCE_MIN_N): the per-substep check."""
    feet = set(robot.foot_links.values())
    non_foot, overhang, sole = None, False, False
    for pt in points:
        body_b = pt[_BODY_B]
        if body_b in world.overhang_ids:
            overhang = True
        elif body_b in world.ground_ids:
            if pt[_LINK_A] in feet:
                sole = sole or pt[_NORMAL_FORCE] > CONTACT_FORCE_MIN_N
            elif non_foot is None:
                non_foot = pt[_LINK_A]
    return non_foot, overhang, sole


def frozen(values) -> np.ndarray:
    """A read-only float array."""
    arr = np.array(values, dtype=float)
    arr.setflags(write=False)
    return arr

"""Swing foot trajectories: polynomials from lift-off to the (adapted) landing footstep.

A foot pose is (x, y, z, yaw, slope): the sole centre in the world frame (m), the
heading about the world z axis (rad) and the pitch of the ground under the sole
(rad, a ramp rising along +x, as ``Footstep.slope_rad``). Its rotation is
R = R_y(-slope) R_z(yaw): the sole lies flat on the ramp, toes pointing along yaw.

x, y, yaw and slope follow one quintic each from the lift-off state to the target
with zero velocity and acceleration at touchdown. z follows two quintics joined at
the apex, max(z_liftoff, z_target) + apex_height_m, reached halfway through the
swing with zero vertical velocity and acceleration; a foot lifting off at rest
therefore never rises above the apex, and lands with zero vertical velocity and
acceleration. A running take-off leaves the ground moving up with the body and
lands moving down with it (see plan_swing); its rise may then pass the apex by a
few millimetres, and its descent start by rising a millimetre or two past it.

When the target moves during the swing (footstep adaptation), ``retarget_swing``
re-plans every polynomial from the current position, velocity and acceleration
over the remaining time, so the trajectory stays C2. An apex still ahead is
raised if the new target is higher but never lowered. A change of the touchdown
time after the apex re-plans the descent from the current state; a much later
touchdown can then dip below the target height before landing (the plan's
timing of the current step is not expected to change that late).
Endpoints that follow the adapted footsteps as in Scianca et al. (2017), cited by
the paper's footnote 4.

With a ``SoleClearance`` (the terrain under the sole), the horizontal motion (x, y,
yaw, slope) is confined to the part of the swing that lets the sole pass a riser
above the higher tread: it starts later when stepping up close to a riser, ends
earlier when stepping down; on level ground, or without one, it spans the swing.
Near a riser the apex may come earlier than half-way when that widens the window.

A running swing (``toe_down_rad`` > 0) pitches the sole toe-down while it is behind the body:
its slope goes from the lift-off slope to min(lift-off slope, target slope, 0) - toe_down_rad by
TOE_DOWN_UNTIL of the swing, then to the target slope by PITCH_SET_BY of it (C2, at rest at both
ends of each part). A rear foot held at the ramp's tilt, or flat, behind a body running at
1.1 m/s needs more than HRP-4's 56.7 deg of ankle dorsiflexion (with the hip at its 24 deg of
extension): on run_ramps' plan the IK then missed the swing foot by up to 2.7 cm (1.0 cm with
the toe-down), on the MPC's own model already. A walking swing keeps one quintic.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ismpc.fmus.common.errors import PlanError
from ismpc.fmus.kinematics.clearance import SoleClearance

# Below this remaining time a retarget cannot be followed smoothly: the trajectory
# jumps to the new target (the MPC's swing foot constraint, eq. (16), keeps such
# late changes small).
MIN_RETARGET_S = 1e-4
# Near a riser the apex may come earlier than half-way (these parts of the swing are tried):
# when that lets the horizontal motion start sooner, the forward swing is slower and gentler
# on the stance foot, whose grip a fast swing of the other leg would break.
EARLY_APEX_FRACTIONS = (0.4, 0.3)
# A running swing's toe-down pitch (see the module docstring): reached by this part of the swing,
# and the landing pitch by the next
TOE_DOWN_UNTIL = 0.3
PITCH_SET_BY = 0.8


@dataclass(frozen=True)
class FootPose:
    """Sole pose: position (m, world), yaw about world z (rad), ground slope along +x (rad)."""

    x_m: float
    y_m: float
    z_m: float
    yaw_rad: float = 0.0
    slope_rad: float = 0.0

    def as_array(self) -> np.ndarray:
        return np.array([self.x_m, self.y_m, self.z_m, self.yaw_rad, self.slope_rad])

    @staticmethod
    def from_array(values: np.ndarray) -> FootPose:
        return FootPose(*(float(v) for v in values[:5]))

    def rotation(self) -> np.ndarray:
        """Rotation matrix of the sole in the world frame, R_y(-slope) R_z(yaw)."""
        return sole_rotation(self.yaw_rad, self.slope_rad)


def sole_rotation(yaw_rad: float, slope_rad: float) -> np.ndarray:
    """R_y(-slope) R_z(yaw): the sole normal is the normal of a ramp rising along +x by slope."""
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    cs, ss = math.cos(-slope_rad), math.sin(-slope_rad)
    r_y = np.array([[cs, 0.0, ss], [0.0, 1.0, 0.0], [-ss, 0.0, cs]])
    r_z = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return r_y @ r_z


@dataclass(frozen=True)
class Quintic:
    """Polynomial sum_k c_k tau^k in tau = (t - t0_s) / (t1_s - t0_s), held constant outside [t0, t1]."""

    t0_s: float
    t1_s: float
    coeffs: tuple[float, ...]   # c_0 .. c_5

    def sample(self, t_s: float) -> tuple[float, float, float]:
        """Value, first and second time derivative at t_s (units of the value per s, s^2)."""
        c = self.coeffs
        duration_s = self.t1_s - self.t0_s
        if duration_s <= 0.0 or t_s >= self.t1_s:
            return sum(c), 0.0, 0.0
        if t_s <= self.t0_s:
            return c[0], c[1] / duration_s, 2 * c[2] / duration_s**2
        tau = (t_s - self.t0_s) / duration_s
        p = ((((c[5] * tau + c[4]) * tau + c[3]) * tau + c[2]) * tau + c[1]) * tau + c[0]
        dp = (((5 * c[5] * tau + 4 * c[4]) * tau + 3 * c[3]) * tau + 2 * c[2]) * tau + c[1]
        ddp = ((20 * c[5] * tau + 12 * c[4]) * tau + 6 * c[3]) * tau + 2 * c[2]
        return p, dp / duration_s, ddp / duration_s**2


@dataclass(frozen=True)
class Piecewise:
    """Quintics one after the other, each starting where the one before ends."""

    parts: tuple[Quintic, ...]

    def sample(self, t_s: float) -> tuple[float, float, float]:
        for part in self.parts[:-1]:
            if t_s < part.t1_s:
                return part.sample(t_s)
        return self.parts[-1].sample(t_s)


def quintic(t0_s: float, t1_s: float, start: tuple[float, float, float],
            end: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Quintic:
    """Quintic from (p, v, a) at t0_s to (p, v, a) at t1_s; a non-positive duration gives a constant."""
    p0, v0, a0 = start
    p1, v1, a1 = end
    duration_s = t1_s - t0_s
    if duration_s <= 0.0:
        return Quintic(t0_s, t0_s, (p1, 0.0, 0.0, 0.0, 0.0, 0.0))
    c0, c1, c2 = p0, v0 * duration_s, 0.5 * a0 * duration_s**2
    # end conditions in normalised time tau = 1
    r0 = p1 - (c0 + c1 + c2)
    r1 = v1 * duration_s - (c1 + 2 * c2)
    r2 = a1 * duration_s**2 - 2 * c2
    c3 = 10 * r0 - 4 * r1 + 0.5 * r2
    c4 = -15 * r0 + 7 * r1 - r2
    c5 = 6 * r0 - 3 * r1 + 0.5 * r2
    return Quintic(t0_s, t1_s, (c0, c1, c2, c3, c4, c5))


@dataclass(frozen=True)
class SwingSample:
    """Swing foot pose, velocity and acceleration at one instant: arrays over (x, y, z, yaw, slope)."""

    pose: FootPose
    velocity: np.ndarray       # m/s, m/s, m/s, rad/s, rad/s
    acceleration: np.ndarray   # m/s^2, ..., rad/s^2


@dataclass(frozen=True)
class SwingTrajectory:
    """State of one swing: the polynomials, the target and the timing (s)."""

    liftoff_s: float
    apex_s: float
    touchdown_s: float
    apex_height_m: float
    liftoff_z_m: float          # ground height the foot left (m)
    apex_z_m: float
    target: FootPose
    axes: tuple[Quintic | Piecewise, ...]   # x, y, yaw, slope over the remaining swing
    rise: Quintic               # z up to the apex (constant at apex_z_m after apex_s)
    fall: Quintic               # z from the apex to the target
    move_start_s: float = -math.inf   # horizontal motion window (see the module docstring)
    move_end_s: float = math.inf
    clearance: SoleClearance | None = None
    landing_velocity_z_mps: float = 0.0   # vertical velocity at touchdown (<= 0; 0: at rest)
    liftoff_slope_rad: float = 0.0        # the ground's slope the foot left (rad)
    toe_down_rad: float = 0.0             # a running swing's toe-down pitch (rad; 0: none)

    def sample(self, t_s: float) -> SwingSample:
        """Pose, velocity and acceleration at t_s (held at the ends outside the swing)."""
        x, y, yaw, slope = (axis.sample(t_s) for axis in self.axes)
        z = self.rise.sample(t_s) if t_s < self.apex_s else self.fall.sample(t_s)
        rows = (x, y, z, yaw, slope)
        return SwingSample(
            pose=FootPose(*(r[0] for r in rows)),
            velocity=np.array([r[1] for r in rows]),
            acceleration=np.array([r[2] for r in rows]),
        )


def _unwrap_near(angle_rad: float, reference_rad: float) -> float:
    """angle + 2 pi k closest to reference (yaw interpolation takes the short way round)."""
    return reference_rad + math.remainder(angle_rad - reference_rad, 2.0 * math.pi)


def plan_swing(liftoff: FootPose, target: FootPose, liftoff_s: float, touchdown_s: float,
               apex_height_m: float, clearance: SoleClearance | None = None,
               liftoff_velocity_z_mps: float = 0.0, landing_velocity_z_mps: float = 0.0,
               toe_down_rad: float = 0.0) -> SwingTrajectory:
    """Swing from a foot on the ground at liftoff_s to target at touchdown_s (clearance: the
    terrain under the sole, to pass risers; None: level ground assumed).

    liftoff_velocity_z_mps (>= 0): the vertical velocity the foot leaves the ground with; 0 (a
    walking step): it starts at rest. A running take-off gives the body's vertical velocity,
    so that the leg stops extending when the flight begins instead of pressing the sole on
    along the ground (a quintic from rest leaves a 0.06 m apex swing 2 mm above the ground
    50 ms after lift-off).

    landing_velocity_z_mps (<= 0): the vertical velocity the foot reaches the ground with; 0:
    at rest. A running step lands with the body's (falling) vertical velocity, so that the
    leg does not shorten in the air at the end of the flight: a sole coming to rest while the
    body falls at 0.7 m/s swings the legs' pitch angular momentum (about the CoM) by about
    3 kg m^2/s in a flight, which no force can give a body in the air: the whole robot
    pitches forward instead and lands on its toes.

    toe_down_rad (>= 0): a running swing's toe-down pitch behind the body (module docstring)."""
    if liftoff_velocity_z_mps < 0.0:
        raise PlanError(f"lift-off velocity {liftoff_velocity_z_mps} m/s points into the ground: give >= 0")
    if landing_velocity_z_mps > 0.0:
        raise PlanError(f"landing velocity {landing_velocity_z_mps} m/s points away from the ground: give <= 0")
    if not touchdown_s >= liftoff_s:
        raise PlanError(f"swing touchdown at {touchdown_s:.4f} s precedes lift-off at {liftoff_s:.4f} s: "
                        "the plan's step timing must increase")
    if apex_height_m < 0.0:
        raise PlanError(f"swing apex height {apex_height_m} m is negative: give a height >= 0 m")
    if toe_down_rad < 0.0:
        raise PlanError(f"swing toe-down pitch {toe_down_rad} rad is negative: give >= 0")
    rest = np.zeros(5)
    start_velocity = np.array([0.0, 0.0, liftoff_velocity_z_mps, 0.0, 0.0])
    trajectory = SwingTrajectory(
        liftoff_s=liftoff_s, apex_s=0.5 * (liftoff_s + touchdown_s), touchdown_s=touchdown_s,
        apex_height_m=apex_height_m, liftoff_z_m=liftoff.z_m, apex_z_m=liftoff.z_m, target=liftoff,
        axes=(), rise=quintic(liftoff_s, liftoff_s, (0, 0, 0), (liftoff.z_m, 0, 0)),
        fall=quintic(liftoff_s, liftoff_s, (0, 0, 0), (liftoff.z_m, 0, 0)), clearance=clearance,
        landing_velocity_z_mps=landing_velocity_z_mps, liftoff_slope_rad=liftoff.slope_rad,
        toe_down_rad=toe_down_rad,
    )
    best = _replan(trajectory, liftoff_s, liftoff.as_array(), start_velocity, rest, target, touchdown_s,
                   liftoff.z_m)
    if clearance is not None and not clearance.level:
        duration_s = touchdown_s - liftoff_s
        for fraction in EARLY_APEX_FRACTIONS:
            early = _replan(replace(trajectory, apex_s=liftoff_s + fraction * duration_s), liftoff_s,
                            liftoff.as_array(), start_velocity, rest, target, touchdown_s, liftoff.z_m)
            if early.move_end_s - early.move_start_s > best.move_end_s - best.move_start_s + 0.02 * duration_s:
                best = early
    return best


def retarget_swing(trajectory: SwingTrajectory, t_s: float, target: FootPose,
                   touchdown_s: float | None = None) -> SwingTrajectory:
    """Re-plan from the state at t_s to a new target (and touchdown time), C2 at t_s."""
    touchdown_s = trajectory.touchdown_s if touchdown_s is None else touchdown_s
    now = trajectory.sample(t_s)
    return _replan(trajectory, t_s, now.pose.as_array(), now.velocity, now.acceleration, target,
                   touchdown_s, trajectory.liftoff_z_m)


def _replan(trajectory: SwingTrajectory, t_s: float, pose: np.ndarray, velocity: np.ndarray,
            acceleration: np.ndarray, target: FootPose, touchdown_s: float,
            liftoff_ground_z_m: float) -> SwingTrajectory:
    goal = target.as_array()
    goal[3] = _unwrap_near(goal[3], pose[3])
    if touchdown_s - t_s < MIN_RETARGET_S:
        hold = tuple(quintic(t_s, t_s, (0, 0, 0), (g, 0, 0)) for g in goal)
        return replace(trajectory, apex_s=t_s, touchdown_s=max(touchdown_s, t_s), target=target,
                       axes=(hold[0], hold[1], hold[3], hold[4]), rise=hold[2], fall=hold[2])
    apex_z_m = max(liftoff_ground_z_m, goal[2]) + trajectory.apex_height_m
    # Never lower an apex still ahead: the re-planned rise is then the old one plus a monotone
    # correction, so it cannot overshoot, and the clearance planned at lift-off is kept.
    apex_z_m = max(apex_z_m, trajectory.apex_z_m, pose[2])
    z_state = (pose[2], velocity[2], acceleration[2])
    landing = (goal[2], trajectory.landing_velocity_z_mps, 0.0)
    apex_s = trajectory.apex_s
    if not t_s < apex_s < touchdown_s:
        # apex already passed (or pushed past the new touchdown): only the descent is left
        apex_s = t_s if t_s >= trajectory.apex_s else 0.5 * (t_s + touchdown_s)
    if apex_s > t_s:
        rise = quintic(t_s, apex_s, z_state, (apex_z_m, 0, 0))
        fall = quintic(apex_s, touchdown_s, (apex_z_m, 0, 0), landing)
    else:
        rise = quintic(t_s, t_s, (0, 0, 0), (pose[2], 0, 0))
        fall = quintic(t_s, touchdown_s, z_state, landing)
    move_start_s, move_end_s = t_s, touchdown_s
    if trajectory.clearance is not None:
        def z_at(times: np.ndarray) -> np.ndarray:
            return np.array([(rise if t < apex_s else fall).sample(t)[0] for t in times])

        move_start_s, move_end_s = trajectory.clearance.move_window(
            t_s, touchdown_s, pose[[0, 1, 3]], goal[[0, 1, 3]], liftoff_ground_z_m, z_at)
        if np.any(np.abs(velocity[[0, 1, 3, 4]]) > 1e-9):
            move_start_s = t_s      # already moving: keep going (C2), only the end may come earlier
    if move_start_s > t_s:      # at rest horizontally until the window opens
        axes = tuple(quintic(move_start_s, move_end_s, (pose[i], 0, 0), (goal[i], 0, 0)) for i in (0, 1, 3, 4))
    else:
        axes = tuple(quintic(t_s, move_end_s, (pose[i], velocity[i], acceleration[i]), (goal[i], 0, 0))
                     for i in (0, 1, 3, 4))
        if trajectory.toe_down_rad > 0.0:
            axes = axes[:3] + (_toe_down_slope(trajectory, t_s, move_end_s, touchdown_s,
                                               (pose[4], velocity[4], acceleration[4]), goal[4]),)
    return replace(trajectory, apex_s=apex_s, touchdown_s=touchdown_s, apex_z_m=apex_z_m,
                   target=target, axes=axes, rise=rise, fall=fall, move_start_s=move_start_s,
                   move_end_s=move_end_s)


def _toe_down_slope(trajectory: SwingTrajectory, t_s: float, move_end_s: float, touchdown_s: float,
                    state: tuple[float, float, float], goal_rad: float) -> Quintic | Piecewise:
    """The slope axis of a running swing from state at t_s: toe-down until TOE_DOWN_UNTIL of the
    swing, at goal_rad from PITCH_SET_BY of it (or the end of the horizontal motion, if sooner)."""
    span_s = touchdown_s - trajectory.liftoff_s
    set_s = max(min(trajectory.liftoff_s + PITCH_SET_BY * span_s, move_end_s), t_s)
    down_s = min(trajectory.liftoff_s + TOE_DOWN_UNTIL * span_s, set_s)
    if t_s >= down_s:
        return quintic(t_s, set_s, state, (goal_rad, 0.0, 0.0))
    down_rad = min(trajectory.liftoff_slope_rad, goal_rad, 0.0) - trajectory.toe_down_rad
    return Piecewise((quintic(t_s, down_s, state, (down_rad, 0.0, 0.0)),
                      quintic(down_s, set_s, (down_rad, 0.0, 0.0), (goal_rad, 0.0, 0.0))))

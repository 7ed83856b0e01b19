"""Kinematic controller: CoM reference + footstep plan -> joint position targets, once per MPC tick.

Feet on the ground stay at their landed poses; a foot in the air follows a swing
trajectory (``swing``) from its lift-off pose to its landing footstep, re-planned
C2 whenever the MPC adapts that footstep. Which foot swings and when follows the
plan's timing (``schedule``). The waist (when given a waist frame) is kept upright
with the mean yaw of the feet, the torso too except in a crouch, where the chest leans
forward with the depth of the plan's reference CoM height (``crouch``); the joints are
pulled toward the initial posture in the null space of the tasks, and a few IK
iterations (``ik``) per tick give the joint targets. The rear foot lifts its heel
before a step down or in a deep crouch (``toe_off``). From a plan's first running step on, the
measured CoP shifts the CoM target (``stabiliser``); on a plan that runs, the measured
stance-sole yaw turns the targets back to the plan's heading (``heading``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal, Mapping

import numpy as np
import pinocchio as pin

from ismpc.fmus.common.errors import ConfigError, PlanError
from ismpc.fmus.common.plan import Plan
from ismpc.fmus.common.terrain import Terrain
from ismpc.fmus.kinematics.arm_swing import ArmSwing
from ismpc.fmus.kinematics.attitude import base_pitch_rad, turned_against_pitch
from ismpc.fmus.kinematics.clearance import SoleClearance
from ismpc.fmus.kinematics.crouch import CrouchLean, plan_height_m
from ismpc.fmus.kinematics.heading import HeadingCorrection
from ismpc.fmus.kinematics.ik import IkTargets, IkWeights, TaskErrors, WholeBodyIk
from ismpc.fmus.kinematics.schedule import gait_schedule
from ismpc.fmus.kinematics.stabiliser import RunStabiliser, SupportFeedback
from ismpc.fmus.kinematics.swing import FootPose, SwingTrajectory, plan_swing, retarget_swing, sole_rotation
from ismpc.fmus.kinematics.toe_off import crouched, heel_lift_motion, heel_lift_start_s, steps_down


@dataclass(frozen=True)
class PhaseInfo:
    """The MPC's view of the gait phase: checked against the plan timing (within one tick) and
    reported in ``ControllerOutput.phase_agrees``; the plan alone drives the feet."""

    phase: Literal["single", "double", "flight"]
    support: Literal["left", "right", "both"]
    time_left_s: float


@dataclass
class FootState:
    on_ground: bool
    pose: FootPose                      # landed pose, or the lift-off pose while swinging
    swing: SwingTrajectory | None = None
    lifted: FootPose | None = None      # heel-lifted pose of the last tick (toe_off), the lift-off pose


@dataclass
class ControllerState:
    """Everything the controller carries from one tick to the next."""

    t_s: float
    q: np.ndarray
    feet: dict[str, FootState] = field(default_factory=dict)
    lean_rad: float = 0.0               # forward lean of the chest (crouch) given to the IK last tick
    com_offset_m: np.ndarray = field(default_factory=lambda: np.zeros(2))   # stabiliser's CoM shift
    heading: HeadingCorrection = HeadingCorrection()   # plan world -> IK world (heading)
    ran: bool = False                   # a running footstep of a plan given has started


@dataclass(frozen=True)
class ControllerOutput:
    joint_positions_rad: dict[str, float]
    joint_velocities_radps: dict[str, float]   # feed-forward realising the task velocities
    errors: TaskErrors
    q: np.ndarray                               # IK configuration (Pinocchio order, free-flyer first)
    v: np.ndarray                               # its generalised velocity (nv), base twist first
    left_sole: FootPose                         # sole targets given to the IK
    right_sole: FootPose
    left_on_ground: bool
    right_on_ground: bool
    ik_iterations: int
    phase_agrees: bool                          # the PhaseInfo given (if any) matches the plan


def foot_se3(pose: FootPose) -> pin.SE3:
    return pin.SE3(sole_rotation(pose.yaw_rad, pose.slope_rad), np.array([pose.x_m, pose.y_m, pose.z_m]))


def foot_twist(pose: FootPose, velocity: np.ndarray) -> np.ndarray:
    """(linear, angular) world velocity of a sole moving with (x, y, z, yaw, slope) rates."""
    # R = R_y(-slope) R_z(yaw): omega = -slope_rate e_y + R_y(-slope) yaw_rate e_z
    tilt = sole_rotation(0.0, pose.slope_rad)
    omega = -velocity[4] * np.array([0.0, 1.0, 0.0]) + tilt @ np.array([0.0, 0.0, velocity[3]])
    return np.concatenate([velocity[:3], omega])


RESET_TOLERANCE = 1e-7   # m and rad: the IK converges this far on reset
# A swing foot between treads of different heights yields to the CoM where both cannot be
# reached (a rear foot lifting high behind the body meets the hip and ankle limits first): its
# task weight is scaled by SWING_WEIGHT_MIN until SWING_YIELD_UNTIL of the swing, then rises
# smoothly to 1 at SWING_FIRM_FROM, so that it lands exactly where planned. On level ground
# (height change below SWING_LEVEL_M) it keeps its full weight: a crouch deeper than the legs
# allow then costs CoM accuracy, not a stray swing foot.
SWING_WEIGHT_MIN = 0.05
SWING_YIELD_UNTIL = 0.4
SWING_FIRM_FROM = 0.8
SWING_LEVEL_M = 0.01
# Toe-down pitch of a swing foot taking off into a flight, while it is behind the body (swing.py):
# the ankle then stays within its dorsiflexion range (on run_ramps' plan, run on the MPC's own
# model, the IK missed the rear foot by up to 2.7 cm without it, by 1.0 cm with it).
RUNNING_SWING_TOE_DOWN_RAD = math.radians(10.0)
# Fastest change of the chest lean (rad/s): a crouch's lean, 25 deg, builds up over about a step.
LEAN_RATE_RADPS = 0.5


def standing_at(plan: Plan, index: int) -> bool:
    """Whether the plan stands at its footstep index: a stance (side both), or past the plan."""
    return index >= len(plan.footsteps) or plan.footsteps[index].side == "both"


def runs_at(plan: Plan, index: int) -> bool:
    """Whether the plan's footstep index is reached by running (a flight before it)."""
    return index < len(plan.footsteps) and plan.footsteps[index].mode == "run"


def swing_weight(t_s: float, swing: SwingTrajectory) -> float:
    """Scale of a swing foot's IK weight at t_s (1 on the ground)."""
    duration_s = swing.touchdown_s - swing.liftoff_s
    if duration_s <= 0.0 or abs(swing.target.z_m - swing.liftoff_z_m) < SWING_LEVEL_M:
        return 1.0
    u = ((t_s - swing.liftoff_s) / duration_s - SWING_YIELD_UNTIL) / (SWING_FIRM_FROM - SWING_YIELD_UNTIL)
    u = min(max(u, 0.0), 1.0)
    return SWING_WEIGHT_MIN + (1.0 - SWING_WEIGHT_MIN) * u * u * (3.0 - 2.0 * u)


class KinematicController:
    """Tracks the MPC's CoM and the footstep plan with whole-body IK (pure core, Pinocchio).

    delta_s: control period (s); swing_height_m: swing apex above the higher ground (m);
    iterations_per_tick: at most this many IK iterations per step(), fewer once every task
    error is within tolerance_m (m, and the same number in rad). toe_off_foot_length_m: sole
    length (m) about whose toe edge the rear foot lifts its heel before a step down (toe_off);
    None: feet stay flat on the ground. crouch_lean: the chest's forward lean from the plan's
    reference CoM height (None: upright); crouch_heel_lift_below_m: the rear heel also lifts when
    the double support ends with the CoM less than this (m) above the rear tread (None: only before
    a step down). arm_swing: it drives the shoulder pitch joints (against the legs on running
    steps, at the stance angles otherwise), the IK the other joints; None: the IK moves every joint.

    use_native_core: reset() and step() run on the C++ core (ismpc._native.kinematics, the same
    steps; native_core.py builds it from this controller's configuration at each reset), a
    class attribute, on by default: the core kinematics.fmu runs too, so that both routes run the
    same code. False keeps this Python implementation, the tests' reference. On the core,
    ``state`` stays None (the core holds the state).
    """

    use_native_core = True

    def __init__(self, robot_urdf_path: str, left_sole_frame: str, right_sole_frame: str, torso_frame: str,
                 initial_posture_rad: Mapping[str, float], delta_s: float, swing_height_m: float,
                 weights: IkWeights = IkWeights(), iterations_per_tick: int = 4,
                 tolerance_m: float = 1e-5, waist_frame: str | None = None,
                 clearance: SoleClearance | None = None, toe_off_foot_length_m: float | None = None,
                 crouch_lean: CrouchLean | None = None, crouch_heel_lift_below_m: float | None = None,
                 arm_swing: ArmSwing | None = None, stabiliser: RunStabiliser | None = None,
                 heading_time_constant_s: float | None = None, flight_attitude_gain: float = 0.0) -> None:
        if delta_s <= 0.0:
            raise ConfigError(f"delta_s = {delta_s} s: the control period must be positive")
        if swing_height_m < 0.0:
            raise ConfigError(f"swing_height_m = {swing_height_m} m: give an apex height >= 0")
        self.ik = WholeBodyIk.from_urdf(robot_urdf_path, left_sole_frame, right_sole_frame, torso_frame,
                                        weights=weights, waist_frame=waist_frame)
        self.ik.reference_posture_rad = np.clip(self.ik.posture_vector(initial_posture_rad),
                                                self.ik.lower_rad, self.ik.upper_rad)
        self.delta_s = delta_s
        self.swing_height_m = swing_height_m
        self.clearance = clearance
        self.toe_off_foot_length_m = toe_off_foot_length_m
        self.crouch_lean = crouch_lean
        self.crouch_heel_lift_below_m = crouch_heel_lift_below_m
        self.arm_swing = arm_swing
        self.stabiliser = stabiliser
        if heading_time_constant_s is not None and not heading_time_constant_s > 0.0:
            raise ConfigError(f"heading_time_constant_s = {heading_time_constant_s} s: give a positive "
                              "time constant, or None for no heading correction")
        self.heading_time_constant_s = heading_time_constant_s
        if not 0.0 <= flight_attitude_gain <= 1.0:
            raise ConfigError(f"flight_attitude_gain = {flight_attitude_gain}: give a gain in [0, 1] (0: off)")
        self.flight_attitude_gain = flight_attitude_gain
        self._arm_joints = () if arm_swing is None else tuple(
            self.ik.joint_names.index(n) for n in (arm_swing.left_joint, arm_swing.right_joint))
        self.iterations_per_tick = iterations_per_tick
        self.tolerance_m = tolerance_m
        self.state: ControllerState | None = None
        self._native = None   # the C++ core, from a reset with use_native_core

    @classmethod
    def from_robot(cls, spec, swing_height_m: float, delta_s: float | None = None,
                   terrain: Terrain | None = None, **kwargs) -> KinematicController:
        """Controller for an ``ismpc.robots.RobotSpec`` (delta_s defaults to its MPC period); the
        waist (the spec's base link) is kept upright beside the torso unless waist_frame=None
        is given. With the terrain, swing feet pass risers above the higher tread, and the rear
        foot lifts its heel before a step down."""
        delta_s = float(spec.mpc["delta_s"]) if delta_s is None else delta_s
        kwargs.setdefault("waist_frame", spec.base_link)
        if spec.crouch:
            kwargs.setdefault("crouch_lean", CrouchLean(spec.crouch["lean_start_m"], spec.crouch["lean_full_m"],
                                                        math.radians(spec.crouch["lean_max_deg"])))
            kwargs.setdefault("crouch_heel_lift_below_m", spec.crouch["heel_lift_below_m"])
        if spec.arm_swing is not None:
            kwargs.setdefault("arm_swing", ArmSwing(**spec.arm_swing))
        if spec.run_stabiliser is not None:
            kwargs.setdefault("stabiliser", RunStabiliser(**spec.run_stabiliser))
        if spec.heading_time_constant_s is not None:
            kwargs.setdefault("heading_time_constant_s", spec.heading_time_constant_s)
        if terrain is not None:
            kwargs.setdefault("clearance", SoleClearance(terrain, spec.foot_length_m, spec.foot_width_m))
            kwargs.setdefault("toe_off_foot_length_m", spec.foot_length_m)
        return cls(str(spec.urdf_path), spec.left_sole_frame, spec.right_sole_frame, spec.torso_link,
                   spec.initial_posture_rad, delta_s, swing_height_m, **kwargs)

    # reset ---------------------------------------------------------------------------
    def standing_feet(self, posture_rad: Mapping[str, float] | None = None) -> tuple[FootPose, FootPose]:
        """Sole poses of a posture standing on flat ground at z = 0, feet midpoint at the origin."""
        joints = self.ik.reference_posture_rad if posture_rad is None else self.ik.posture_vector(posture_rad)
        kin = self.ik.kinematics(self.ik.configuration(joints), jacobians=False)
        mid = 0.5 * (kin.left_sole.translation + kin.right_sole.translation)
        shift = pin.SE3(np.eye(3), -np.array([mid[0], mid[1], 0.0]))
        left, right = (_flat_pose(shift * sole) for sole in (kin.left_sole, kin.right_sole))
        return replace(left, z_m=0.0), replace(right, z_m=0.0)

    def reset(self, left_sole: FootPose | None = None, right_sole: FootPose | None = None,
              joint_positions_rad: Mapping[str, float] | None = None, base_in_world: pin.SE3 | None = None,
              com_position_m: np.ndarray | None = None, t_s: float = 0.0,
              max_iterations: int = 100) -> ControllerOutput:
        """Start standing on both feet at the given sole poses (default: ``standing_feet``).

        With base_in_world and joint_positions_rad (a measured state) the IK starts there;
        otherwise the posture is placed over the feet. The IK then converges on the feet,
        the upright torso and com_position_m (default: the posture's CoM, horizontally at
        the feet midpoint).
        """
        if self.use_native_core:
            return self._reset_native(left_sole, right_sole, joint_positions_rad, base_in_world, com_position_m,
                                      t_s, max_iterations)
        self._native = None
        joints = (self.ik.reference_posture_rad if joint_positions_rad is None
                  else self.ik.posture_vector(joint_positions_rad))
        if base_in_world is None:
            default_left, default_right = self.standing_feet(joint_positions_rad)
        else:
            kin = self.ik.kinematics(self.ik.configuration(joints, base_in_world), jacobians=False)
            default_left, default_right = (_flat_pose(kin.left_sole), _flat_pose(kin.right_sole))
        left_sole = default_left if left_sole is None else left_sole
        right_sole = default_right if right_sole is None else right_sole
        if base_in_world is None:
            kin = self.ik.kinematics(self.ik.configuration(joints), jacobians=False)
            mid_model = 0.5 * (kin.left_sole.translation + kin.right_sole.translation)
            mid_world = 0.5 * (np.array([left_sole.x_m, left_sole.y_m, left_sole.z_m])
                               + np.array([right_sole.x_m, right_sole.y_m, right_sole.z_m]))
            yaw = _mean_angle(left_sole.yaw_rad, right_sole.yaw_rad)
            rotation = sole_rotation(yaw, 0.0)
            base_in_world = pin.SE3(rotation, mid_world - rotation @ mid_model)
        q = self.ik.configuration(joints, base_in_world)
        if com_position_m is None:
            kin = self.ik.kinematics(q, jacobians=False)
            mid = 0.5 * (np.array([left_sole.x_m, left_sole.y_m]) + np.array([right_sole.x_m, right_sole.y_m]))
            com_position_m = np.array([mid[0], mid[1], kin.com_m[2]])
        self.state = ControllerState(t_s=t_s, q=q, feet={
            "left": FootState(True, left_sole), "right": FootState(True, right_sole)})
        targets = self._targets(np.asarray(com_position_m, dtype=float), left_sole, right_sole)
        result = self.ik.solve(q, targets, max_iterations=max_iterations, tolerance_m=RESET_TOLERANCE,
                               tolerance_rad=RESET_TOLERANCE)
        self.state.q = result.q
        zero = np.zeros(6)
        return self._output(result, self.ik.velocities(result.kinematics, np.zeros(3), zero, zero),
                            left_sole, right_sole, True)

    # step ----------------------------------------------------------------------------
    def step(self, t_s: float, com_ref_position_m: np.ndarray, com_ref_velocity_mps: np.ndarray, plan: Plan,
             next_footstep: FootPose | tuple | None = None, phase: PhaseInfo | None = None,
             feedback: SupportFeedback | None = None) -> ControllerOutput:
        """Joint targets at t_s for the CoM reference (m, m/s) and the plan.

        next_footstep: the MPC's adapted landing footstep (x, y, z, yaw, slope) of the step
        after the current one; None uses the plan's. feedback: the plant's measurement at the
        previous tick, for the running stabiliser (ignored without one, in flights and in plans
        that do not run), the heading correction and, in flights, the attitude feedback.
        """
        if self._native is not None:
            from ismpc.fmus.kinematics import native_core
            from ismpc.fmus.planner._convert import plan_in

            result = self._native.step(float(t_s), np.asarray(com_ref_position_m, dtype=float),
                                       np.asarray(com_ref_velocity_mps, dtype=float), plan_in(plan),
                                       native_core.pose_in(next_footstep), native_core.phase_in(phase),
                                       native_core.feedback_in(feedback))
            return native_core.output_out(result, self.ik.joint_names)
        if self.state is None:
            raise ConfigError("KinematicController.step called before reset(): reset it on the robot's feet")
        if t_s < self.state.t_s - 1e-9:
            raise PlanError(f"step at t = {t_s:.4f} s after a tick at {self.state.t_s:.4f} s: time must not "
                            "go backwards (reset the controller to start over)")
        schedule = gait_schedule(plan, t_s)
        if next_footstep is not None and not isinstance(next_footstep, FootPose):
            next_footstep = FootPose(*(float(v) for v in next_footstep))
        # a plan that runs, or ran: the stop after a run too, also from a window of the plan
        # that starts past its running footsteps (the kinematics FMU's)
        self.state.ran = self.state.ran or any(step.mode == "run" and step.start_s <= t_s + 1e-9
                                               for step in plan.footsteps)
        plan_runs = self.state.ran or any(step.mode == "run" for step in plan.footsteps)
        heading = self._heading(t_s, plan_runs, schedule, feedback, plan)
        com_ref_position_m = heading.point(com_ref_position_m)
        com_ref_velocity_mps = heading.vector(com_ref_velocity_mps)
        poses, twists, weights = {}, {}, {"left": 1.0, "right": 1.0}
        for side in ("left", "right"):
            foot = self.state.feet[side]
            wanted = schedule.foot(side)
            if wanted.in_air:
                target = self._target_pose(plan, wanted.target_index, schedule.step_index, next_footstep, foot,
                                           heading)
                if foot.on_ground:
                    # lift off at the plan's instant if it lies within the last tick, else now
                    # (a foot at rest cannot already be part-way along its swing)
                    liftoff_s = wanted.liftoff_s if t_s - wanted.liftoff_s <= self.delta_s else t_s
                    liftoff_s = min(liftoff_s, t_s)
                    start = foot.pose if foot.lifted is None else foot.lifted
                    # a running take-off (the flight begins): the foot leaves the ground with the body,
                    # and lands, after the next flight, falling as the body then does (a flight
                    # that ends as high as it began: its vertical velocity mirrored)
                    rise_mps = max(0.0, float(com_ref_velocity_mps[2])) if schedule.phase == "flight" else 0.0
                    # a running take-off also pitches the rear foot toe-down behind the body
                    toe_down_rad = RUNNING_SWING_TOE_DOWN_RAD if schedule.phase == "flight" else 0.0
                    foot.swing = plan_swing(start, target, liftoff_s, wanted.touchdown_s, self.swing_height_m,
                                            self.clearance, rise_mps, -rise_mps, toe_down_rad)
                    foot.on_ground, foot.lifted = False, None
                elif foot.swing.target != target or abs(foot.swing.touchdown_s - wanted.touchdown_s) > 1e-9:
                    foot.swing = retarget_swing(foot.swing, t_s, target, wanted.touchdown_s)
                sample = foot.swing.sample(t_s)
                poses[side], twists[side] = sample.pose, foot_twist(sample.pose, sample.velocity)
                weights[side] = swing_weight(t_s, foot.swing)
            else:
                if not foot.on_ground:
                    # landing: stay where the swing put the foot (its target once touchdown has come)
                    foot.pose, foot.swing, foot.on_ground = foot.swing.sample(t_s).pose, None, True
                poses[side], twists[side] = foot.pose, np.zeros(6)
                foot.lifted = self._heel_lift(t_s, plan, schedule, side, foot.pose)
                if foot.lifted is not None:
                    poses[side], twists[side] = foot.lifted
                    foot.lifted = poses[side]
        if schedule.phase == "flight":
            poses = self._attitude_corrected(poses, np.asarray(com_ref_position_m, dtype=float), feedback)
        # the chest leans toward the lean of the plan's height at a bounded rate (from upright at reset);
        # a plan that runs keeps the trunk upright (the lean is a walking crouch's)
        lean_target_rad = (0.0 if self.crouch_lean is None or plan_runs
                           else self.crouch_lean.lean_rad(plan_height_m(plan, schedule.step_index, t_s)))
        max_change_rad = LEAN_RATE_RADPS * max(t_s - self.state.t_s, 0.0)
        lean_rad = self.state.lean_rad + min(max(lean_target_rad - self.state.lean_rad, -max_change_rad),
                                             max_change_rad)
        self.state.lean_rad = lean_rad
        com_ref_position_m, com_ref_velocity_mps = self._stabilised(
            t_s, standing_at(plan, schedule.step_index), schedule, np.asarray(com_ref_position_m, dtype=float),
            np.asarray(com_ref_velocity_mps, dtype=float), _turned(feedback, heading))
        targets = self._targets(com_ref_position_m, poses["left"], poses["right"],
                                weights["left"], weights["right"], lean_rad)
        arm_rates = (self._swing_arms(plan, schedule.step_index, poses["left"], poses["right"])
                     if plan_runs else None)
        if arm_rates is not None:
            targets = replace(targets, fixed_joints=self._arm_joints)
        result = self.ik.solve(self.state.q, targets, max_iterations=self.iterations_per_tick,
                               tolerance_m=self.tolerance_m, tolerance_rad=self.tolerance_m)
        self.state.q, self.state.t_s = result.q, t_s
        v = self.ik.velocities(result.kinematics, np.asarray(com_ref_velocity_mps, dtype=float),
                               twists["left"], twists["right"], weights["left"], weights["right"],
                               targets.fixed_joints, arm_rates)
        agrees = phase is None or (
            phase.phase == schedule.phase
            and (phase.support == schedule.support or schedule.support == "none")
            and abs(phase.time_left_s - (schedule.phase_end_s - t_s)) <= self.delta_s + 1e-9)
        return self._output(result, v, poses["left"], poses["right"], agrees)

    def _reset_native(self, left_sole, right_sole, joint_positions_rad, base_in_world, com_position_m, t_s: float,
                      max_iterations: int) -> ControllerOutput:
        """reset() on a new C++ core of this configuration; step() then runs on it."""
        from ismpc.fmus.kinematics import native_core

        self.state, self._native = None, native_core.make_core(self)
        joints = None if joint_positions_rad is None else self.ik.posture_vector(joint_positions_rad)
        rotation, translation = native_core.base_in(base_in_world)
        com = None if com_position_m is None else np.asarray(com_position_m, dtype=float)
        result = self._native.reset(native_core.pose_in(left_sole), native_core.pose_in(right_sole), joints,
                                    rotation, translation, com, float(t_s), int(max_iterations))
        return native_core.output_out(result, self.ik.joint_names)

    def _heading(self, t_s: float, plan_runs: bool, schedule, feedback: SupportFeedback | None,
                 plan: Plan) -> HeadingCorrection:
        """The heading correction at t_s: on the single support of a plan that runs, filtered
        toward the measured yaw of the stance sole against its landed pose; held otherwise
        (the identity without a heading time constant, and for a walking plan)."""
        if self.heading_time_constant_s is None or not plan_runs:
            return HeadingCorrection()
        side = schedule.support
        if (schedule.phase == "single" and side in ("left", "right") and feedback is not None
                and self.state.feet[side].on_ground):
            i = 0 if side == "left" else 1
            measured = float(feedback.sole_yaw_rad[i])
            if math.isfinite(measured):
                foot = self.state.feet[side].pose
                # a stance reached by a flight also anchors the IK's world at the measured sole
                position = np.asarray(feedback.sole_position_m[i], dtype=float)
                anchor = (position if runs_at(plan, schedule.step_index) and np.all(np.isfinite(position))
                          else None)
                self.state.heading = self.state.heading.toward(
                    measured - foot.yaw_rad, np.array([foot.x_m, foot.y_m]), max(t_s - self.state.t_s, 0.0),
                    self.heading_time_constant_s, anchor)
        return self.state.heading

    def _attitude_corrected(self, poses: dict[str, FootPose], com_m: np.ndarray,
                            feedback: SupportFeedback | None) -> dict[str, FootPose]:
        """In a flight, the sole targets turned against the measured base pitch error (attitude.py);
        unchanged without the gain or without a measured pitch."""
        if self.flight_attitude_gain == 0.0 or feedback is None or not math.isfinite(feedback.base_pitch_rad):
            return poses
        error_rad = self.flight_attitude_gain * (feedback.base_pitch_rad - base_pitch_rad(self.state.q[3:7]))
        return {side: turned_against_pitch(pose, com_m, error_rad) for side, pose in poses.items()}

    def _stabilised(self, t_s: float, standing: bool, schedule, com_m: np.ndarray,
                    com_mps: np.ndarray, feedback: SupportFeedback | None
                    ) -> tuple[np.ndarray, np.ndarray]:
        """The CoM reference (m, m/s) shifted by the running stabiliser's offset, which the
        feedback drives on the supports from the plan's first running step on, which decays in
        its flights and which holds while the robot stands (a stance footstep, or past the plan):
        a walking plan, and the standing and walking before a run, leave it at 0."""
        if self.stabiliser is None:
            return com_m, com_mps
        if standing and self.state.ran:
            # standing after a run: the offset it ended with holds. Fed back there, the CoP of two
            # feet under the stiff servos kept the contact chattering (run_flat's last 1.6 s: 0.7
            # of the supported physics steps without force), and let decay, the robot fell
            shift = self.state.com_offset_m
            return com_m + np.array([shift[0], shift[1], 0.0]), com_mps
        # every support from the first running step on (the stop after a run too), never a flight:
        # before the run the robot stands and walks open loop (the feedback made its contact chatter)
        supported = self.state.ran and schedule.phase in ("single", "double")
        used = feedback if supported else None
        dt = max(t_s - self.state.t_s, 0.0)
        before = self.state.com_offset_m
        self.state.com_offset_m = self.stabiliser.step(before, used, dt)
        shift = self.state.com_offset_m
        rate = (self.state.com_offset_m - before) / dt if dt > 0.0 else np.zeros(2)
        return com_m + np.array([shift[0], shift[1], 0.0]), com_mps + np.array([rate[0], rate[1], 0.0])

    def _swing_arms(self, plan: Plan, step_index: int, left: FootPose, right: FootPose) -> np.ndarray | None:
        """While the plan runs, the arm swing owns the shoulder pitch joints: it moves them in the IK
        state toward their swing on a running step (a flight follows its single support), toward
        the stance angles otherwise, and the IK leaves them there. Returns their rates over this
        tick (rad/s); None without an arm swing (the IK moves every joint). step() calls it for
        running plans only: a walking plan leaves the arms to the IK."""
        if self.arm_swing is None:
            return None
        offsets = self.arm_swing.offsets_rad(left, right) if runs_at(plan, step_index) else (0.0, 0.0)
        q, reference = self.state.q, self.ik.reference_posture_rad
        before = q[7 + np.array(self._arm_joints)]
        for joint, offset in zip(self._arm_joints, offsets):
            q[7 + joint] = self.arm_swing.toward(q[7 + joint], reference[joint] + offset, self.delta_s)
        return (q[7 + np.array(self._arm_joints)] - before) / self.delta_s

    def _heel_lift(self, t_s: float, plan: Plan, schedule, side: str, pose: FootPose):
        """(pose, twist) of a rear foot lifting its heel in the double support before the CoM
        steps down onto the front foot or ends it crouched low over the rear tread, once the ZMP
        has passed its toe edge; None when the foot stays flat."""
        j, steps = schedule.step_index, plan.footsteps
        if (self.toe_off_foot_length_m is None or schedule.phase != "double" or j + 1 >= len(steps)
                or steps[j].side != side
                or not (steps_down(pose.z_m, steps[j + 1].z_m)
                        or (self.crouch_heel_lift_below_m is not None
                            and crouched(pose.z_m, steps[j + 1].z_m + steps[j + 1].com_height_m,
                                         self.crouch_heel_lift_below_m)))):
            return None
        front = self.state.feet["right" if side == "left" else "left"].pose   # landed: the ZMP slides there
        start_s = heel_lift_start_s(pose, front.x_m, front.y_m, steps[j].start_s + steps[j].single_support_s,
                                    steps[j].end_s, self.toe_off_foot_length_m)
        if start_s is None:
            return None
        lifted, rate = heel_lift_motion(pose, t_s, start_s, steps[j].end_s, self.toe_off_foot_length_m)
        return lifted, foot_twist(lifted, rate)

    def _target_pose(self, plan: Plan, index: int | None, step_index: int, next_footstep: FootPose | None,
                     foot: FootState, heading: HeadingCorrection) -> FootPose:
        """The landing pose of a swing foot in the IK's world (a plan footstep turned by heading)."""
        if index is None:
            return foot.pose if foot.on_ground else foot.swing.target
        if index == step_index + 1 and next_footstep is not None:
            return heading.pose(next_footstep)
        step = plan.footsteps[index]
        return heading.pose(FootPose(step.x_m, step.y_m, step.z_m, step.yaw_rad, step.slope_rad))

    def _targets(self, com_m: np.ndarray, left: FootPose, right: FootPose, left_weight: float = 1.0,
                 right_weight: float = 1.0, lean_rad: float = 0.0) -> IkTargets:
        waist = sole_rotation(_mean_angle(left.yaw_rad, right.yaw_rad), 0.0)
        torso = waist if lean_rad == 0.0 else waist @ _pitch(lean_rad)
        return IkTargets(com_m, foot_se3(left), foot_se3(right), torso, left_weight=left_weight,
                         right_weight=right_weight, waist_rotation_in_world=waist)

    def _output(self, result, v: np.ndarray, left: FootPose, right: FootPose, agrees: bool) -> ControllerOutput:
        feet = self.state.feet
        return ControllerOutput(
            joint_positions_rad=self.ik.joint_positions(result.q),
            joint_velocities_radps={n: float(x) for n, x in zip(self.ik.joint_names, v[6:])},
            errors=result.errors, q=result.q.copy(), v=v, left_sole=left, right_sole=right,
            left_on_ground=feet["left"].on_ground, right_on_ground=feet["right"].on_ground,
            ik_iterations=result.iterations, phase_agrees=agrees)


def _turned(feedback: SupportFeedback | None, heading: HeadingCorrection) -> SupportFeedback | None:
    """The feedback's horizontal vectors in the IK's world (the stabiliser uses differences only:
    a rotation suffices)."""
    if feedback is None or heading.yaw_rad == 0.0:
        return feedback
    return replace(feedback, **{name: heading.vector(getattr(feedback, name)) for name in
                                ("com_position_m", "cop_m", "zmp_ref_m", "com_ref_position_m")})


def _flat_pose(sole: pin.SE3) -> FootPose:
    """FootPose of a sole placement: its position and heading, flat (slope 0)."""
    yaw = math.atan2(sole.rotation[1, 0], sole.rotation[0, 0])
    x, y, z = (float(v) for v in sole.translation)
    return FootPose(x, y, z, yaw, 0.0)


def _pitch(angle_rad: float) -> np.ndarray:
    """Rotation about the y axis by angle_rad (positive: leaning forward, +x toward -z)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _mean_angle(a_rad: float, b_rad: float) -> float:
    return math.atan2(math.sin(a_rad) + math.sin(b_rad), math.cos(a_rad) + math.cos(b_rad))

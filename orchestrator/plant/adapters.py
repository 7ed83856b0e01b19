"""The two plants behind one small interface: the point-mass VH-IP model and PyBullet.

A plant takes the chain's outputs for one communication step and reports a PlantState.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import partial

import numpy as np

from ismpc.fmus.estimator import Estimate, SensorReadings, StateEstimator
from ismpc.fmus.kinematics.attitude import base_pitch_rad
from ismpc.fmus.kinematics.controller import KinematicController, PhaseInfo
from ismpc.fmus.kinematics.stabiliser import SupportFeedback
from ismpc.fmus.mpc import MpcOutput, VhipPlant
from ismpc.fmus.mpc.model_plant import FALL_DISTANCE_M
from ismpc.orchestrator.config import RunConfig
from ismpc.orchestrator.plant.mpc_state import is_running_stance
from ismpc.orchestrator.plant.sensors import NOISE_STD, SensorChannel, read_sensors
from ismpc.orchestrator.plant.world import ground_height_m


@dataclass(frozen=True)
class PlantState:
    t_s: float
    com_position_m: np.ndarray
    com_velocity_mps: np.ndarray
    fallen: bool = False
    fall_reason: str = ""
    overhang_contact: bool = False
    left_force_N: float = float("nan")
    right_force_N: float = float("nan")
    zmp_m: np.ndarray | None = None
    base_position_m: np.ndarray | None = None
    base_orientation_quat_xyzw: np.ndarray | None = None
    joint_positions_rad: dict | None = None
    sole_contact: bool | None = None   # a sole touched the ground during the last step; None: not measured


class ModelPlant:
    """The MPC's own point-mass model; pushes are velocity impulses. A CoM more than 1 m away
    from its support footstep counts as a fall."""

    kind = "model"

    def __init__(self, cfg: RunConfig, plan) -> None:
        f0 = plan.footsteps[0]
        self.cfg = cfg
        self.vhip = VhipPlant(np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]), np.zeros(3),
                              cfg.mpc.mass_kg)
        self.t_s = 0.0
        self._fall = ""
        self.joint_targets = None

    def state(self) -> PlantState:
        return PlantState(self.t_s, self.vhip.position_m.copy(), self.vhip.velocity_mps.copy(),
                          bool(self._fall), self._fall)

    def push(self, force_N, duration_s: float) -> None:
        self.vhip.push(np.asarray(force_N, float), duration_s)

    def step(self, out: MpcOutput, chain) -> None:
        self.vhip.apply(out)
        self.t_s = round(self.t_s + self.cfg.mpc.delta_s, 9)
        if not self._fall and self.vhip.fell(out):
            self._fall = (f"CoM more than {FALL_DISTANCE_M:g} m from the support footstep at "
                          f"t = {self.t_s:.3f} s")

    def close(self) -> None:
        pass


def adapted_next_footstep(out: MpcOutput, plan) -> tuple[float, ...] | None:
    """The MPC's adapted next footstep (x, y, z, yaw, and the plan's slope), for the kinematic
    controller; None when the MPC's output does not hold it."""
    rows = {int(i): r for i, r in zip(out.footstep_indices, out.footsteps_m)}
    j = out.next_footstep_index
    if j not in rows or j >= len(plan.footsteps):
        return None
    r = rows[j]
    return (r[0], r[1], r[2], r[3], plan.footsteps[j].slope_rad)


def initial_feet(plan, foot_distance_m: float) -> dict:
    """Sole poses of the robot standing on the plan's first footstep (a stance, side "both", at
    the feet midpoint); a plan starting with a single footstep puts the other foot beside it."""
    from ismpc.fmus.kinematics.swing import FootPose
    from ismpc.fmus.planner.stance import foot_of_centre_m

    f0 = plan.footsteps[0]
    if f0.side == "both":
        centre = (f0.x_m, f0.y_m)
    else:
        off = 0.5 * foot_distance_m * (1.0 if f0.side == "left" else -1.0)
        centre = (f0.x_m + off * np.sin(f0.yaw_rad), f0.y_m - off * np.cos(f0.yaw_rad))
    return {side: FootPose(*foot_of_centre_m(centre[0], centre[1], f0.yaw_rad, side, foot_distance_m),
                           f0.z_m, f0.yaw_rad, f0.slope_rad) for side in ("left", "right")}


class PybulletPhysicsPlant:
    """PyBullet HRP-4 / OP3 with the kinematic controller turning the MPC's CoM and footsteps
    into joint position targets.

    After each step the sensors (plant/sensors.py: encoders, IMU, ankle force/torque, with the
    scenario's noise and delay) feed the state estimator: `estimator`, an object with
    reset(readings, base_position_m) and update(readings) returning an Estimate (the chain's:
    estimator.fmu through FmuChain.estimator; None: the in-process StateEstimator of
    state_estimator(cfg), the same core). Its `estimate` is what the controllers read (the MPC's
    CoM state, the kinematics' feedback); state() is the ground truth, for the log and the
    criteria."""

    kind = "pybullet"

    def __init__(self, cfg: RunConfig, plan, estimator=None) -> None:
        from ismpc.orchestrator.plant.plant import PybulletPlant

        self.cfg = cfg
        robot = cfg.robot
        self.kin = KinematicController.from_robot(robot, cfg.swing_height_m, cfg.mpc.delta_s,
                                                  terrain=cfg.scenario.terrain,
                                                  flight_attitude_gain=cfg.plant.flight_attitude_gain)
        f0 = plan.footsteps[0]
        poses = initial_feet(plan, cfg.planner.foot_distance_m)
        start = self.kin.reset(left_sole=poses["left"], right_sole=poses["right"],
                               com_position_m=np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]))
        posture = dict(start.joint_positions_rad)
        spec = replace(robot, initial_posture_rad=posture)
        base = start.q[:7]     # the IK's base pose: its soles lie exactly on the ground
        p = cfg.plant
        self.sim = PybulletPlant(spec, cfg.scenario.terrain, physics_rate_hz=p.physics_rate_hz,
                                 gui=p.gui, friction=p.friction, solver_iterations=p.solver_iterations,
                                 start_x_m=f0.x_m, start_y_m=f0.y_m, start_yaw_rad=f0.yaw_rad,
                                 start_base_pose=(base[:3], base[3:]),
                                 mass_scale=p.mass_scale, trunk_com_offset_m=p.trunk_com_offset_m)
        self.joint_targets = posture
        self.kin_out = start
        self._last = self.sim.measure()
        self.t_s = 0.0
        self._grf_error_sq_N2: list[float] = []
        self.sensors = SensorChannel(p.sensor_noise, p.sensor_delay_ticks, cfg.scenario.seed)
        self.estimator = state_estimator(cfg) if estimator is None else estimator
        self._base_velocity_mps = None
        self.estimate: Estimate = self.estimator.reset(self._read_sensors(), base[:3])
        self._estimate_errors: list[tuple[float, float]] = []   # |CoM error| m, |CoM velocity error| m/s

    def state(self) -> PlantState:
        m = self._last
        return PlantState(m.t_s, np.array(m.com_position_m), np.array(m.com_velocity_mps), m.fallen,
                          m.fall_reason, m.overhang_contact, m.left_force_N, m.right_force_N,
                          np.array(m.zmp_m), np.array(m.base_position_m),
                          np.array(m.base_orientation_quat_xyzw), dict(m.joint_positions_rad), m.sole_contact)

    def push(self, force_N, duration_s: float) -> None:
        self.sim.apply_push(np.asarray(force_N, float), duration_s)

    def step(self, out: MpcOutput, chain) -> None:
        t_next = round(out.t_s + self.cfg.mpc.delta_s, 9)
        if "kinematics" in getattr(chain, "fmus", {}):   # co-simulation: kinematics.fmu gives the targets
            self.kin_out = None
            self.joint_targets = chain.joint_targets(out.t_s, out, self._feedback(out))
        else:
            side = out.support_side if out.support_side in ("left", "right", "both") else "both"
            self.kin_out = self.kin.step(t_next, out.com_position_m, out.com_velocity_mps, chain.plan,
                                         adapted_next_footstep(out, chain.plan),
                                         PhaseInfo(out.phase, side, out.phase_time_left_s),
                                         self._feedback(out))
            self.joint_targets = self.kin_out.joint_positions_rad
        self.sim.step(self.cfg.mpc.delta_s, self.joint_targets, planned_contact(out.support_side),
                      is_running_stance(out, chain.plan))
        self._grf_error_sq_N2.append((self.sim.period_force_N - out.f_z_N) ** 2)
        self._last = self.sim.measure()
        self.estimate = self.estimator.update(self._read_sensors())
        self._estimate_errors.append(
            (float(np.linalg.norm(self.estimate.com_position_m - self._last.com_position_m)),
             float(np.linalg.norm(self.estimate.com_velocity_mps - self._last.com_velocity_mps))))
        self.t_s = t_next

    def _read_sensors(self) -> SensorReadings:
        """The sensors after the last measure(), through their noise and delay."""
        clean, self._base_velocity_mps = read_sensors(self.sim, self._last, self._base_velocity_mps,
                                                      self.cfg.mpc.delta_s)
        self.readings = self.sensors(clean)
        return self.readings

    def metrics(self) -> dict:
        """The plant's own run metrics (orchestrator/plant/stats.py), and grf_tracking_rms_N."""
        rms = float(np.sqrt(np.mean(self._grf_error_sq_N2))) if self._grf_error_sq_N2 else None
        errors = np.array(self._estimate_errors).reshape(-1, 2)
        estimator = {} if not len(errors) else {
            "estimator_com_error_rms_m": float(np.sqrt(np.mean(errors[:, 0] ** 2))),
            "estimator_com_error_max_m": float(errors[:, 0].max()),
            "estimator_com_velocity_error_rms_mps": float(np.sqrt(np.mean(errors[:, 1] ** 2))),
            "estimator_com_velocity_error_max_mps": float(errors[:, 1].max())}
        return {**self.sim.stats.metrics(), "grf_tracking_rms_N": rms, **estimator}

    def _feedback(self, out: MpcOutput) -> SupportFeedback:
        """The estimate at out.t_s beside the MPC's CoM and ZMP at that instant (its output CoM is
        the prediction one period later)."""
        e, delta = self.estimate, self.cfg.mpc.delta_s
        return SupportFeedback(np.asarray(e.com_position_m), np.asarray(e.zmp_m), np.asarray(out.zmp_m),
                               out.com_position_m - delta * out.com_velocity_mps,
                               (e.left_sole_yaw_rad, e.right_sole_yaw_rad),
                               (e.left_sole_position_m[:2], e.right_sole_position_m[:2]),
                               base_pitch_rad(e.base_orientation_quat_xyzw))

    def link_frames(self):
        """The URDF link frames in the world after the last step (PybulletPlant.link_frames)."""
        return self.sim.link_frames()

    def close(self) -> None:
        self.sim.close()


def planned_contact(support_side: str) -> tuple[bool, bool]:
    """(left, right) on the ground in the MPC's phase: both in a double support, none in flight."""
    return (support_side in ("left", "both"), support_side in ("right", "both"))


def estimator_force_noise_std_N(cfg: RunConfig) -> float:
    """The force sensors' noise the state estimator assumes: the plant's, when it adds noise."""
    return NOISE_STD["force_N"] if cfg.plant.sensor_noise else 0.0


def state_estimator(cfg: RunConfig) -> StateEstimator:
    """The in-process state estimator of the physics plant of cfg (its robot, control period,
    sensor noise and terrain)."""
    robot = cfg.robot
    return StateEstimator(robot.urdf_path, robot.left_sole_frame, robot.right_sole_frame,
                          robot.joint_names, cfg.mpc.delta_s, robot.foot_length_m,
                          robot.foot_width_m, estimator_force_noise_std_N(cfg),
                          ground_height_m=partial(ground_height_m, cfg.scenario.terrain))


def make_plant(kind: str, cfg: RunConfig, plan, estimator=None):
    """The plant of kind ("model" or "pybullet"); estimator: the physics plant's state estimator
    (None: the in-process one; the point mass has none)."""
    plant = {"model": ModelPlant, "pybullet": PybulletPhysicsPlant}[kind]
    return plant(cfg, plan, estimator) if plant is PybulletPhysicsPlant else plant(cfg, plan)

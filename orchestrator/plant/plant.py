"""PybulletPlant: the physically simulated robot on the scenario's terrain.

One PyBullet client per plant (pybullet_utils.bullet_client), so several
plants can live in one process. Time is an integer count of physics steps.
Joints are position servos limited to their URDF efforts; a push is an
external force at the base's centre of mass during the physics steps that
follow apply_push. A fall (latched) is a link other than a foot touching the
ground, or the base link origin below the robot's fall_base_height_m above
the ground under it.
"""
from __future__ import annotations

import math
import time

import numpy as np
import pybullet
from pybullet_utils import bullet_client

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.terrain import Terrain
from ismpc.fmus.mpc.params import GRAVITY_MPS2
from ismpc.robots import RobotSpec
from ismpc.orchestrator.plant.measurement import (CONTACT_FORCE_MIN_N, Measurement, PeriodContacts, frozen,
                                                 scan_contacts, summarize_contacts)
from ismpc.orchestrator.plant.sensors import FootWrenches
from ismpc.orchestrator.plant.stats import PlantStats
from ismpc.orchestrator.plant.robot import RobotBody, base_pose, load_body, place_at_base_pose, place_standing, whole_body_com
from ismpc.orchestrator.plant.world import World, build_world, ground_height_m

DEFAULT_SOLVER_ITERATIONS = 20
DEFAULT_POSITION_GAIN = 0.1      # PyBullet POSITION_CONTROL gains: stable standing at 20 iterations
DEFAULT_VELOCITY_GAIN = 1.0


class PybulletPlant:
    """The robot of spec standing on terrain; step() advances the physics, measure() reads it."""

    def __init__(self, robot: RobotSpec, terrain: Terrain | None = None, physics_rate_hz: float = 1000.0,
                 gui: bool = False, friction: float = 1.0,
                 solver_iterations: int = DEFAULT_SOLVER_ITERATIONS,
                 position_gain: float = DEFAULT_POSITION_GAIN,
                 velocity_gain: float = DEFAULT_VELOCITY_GAIN,
                 start_x_m: float = 0.0, start_y_m: float = 0.0, start_yaw_rad: float = 0.0,
                 start_base_pose: tuple | None = None, interpolate_targets: bool = True,
                 mass_scale: float = 1.0, trunk_com_offset_m: float = 0.0) -> None:
        if not physics_rate_hz > 0:
            raise ConfigError(f"plant.physics_rate_hz must be positive, got {physics_rate_hz!r}")
        if friction < 0:
            raise ConfigError(f"plant.friction must be >= 0, got {friction!r}")
        if solver_iterations < 1:
            raise ConfigError(f"plant.solver_iterations must be >= 1, got {solver_iterations!r}")
        self.spec = robot
        self.terrain = terrain if terrain is not None else Terrain()
        self.physics_rate_hz = float(physics_rate_hz)
        self.gui = gui
        self.friction = float(friction)
        self.solver_iterations = int(solver_iterations)
        self.position_gain, self.velocity_gain = float(position_gain), float(velocity_gain)
        self.start = (float(start_x_m), float(start_y_m), float(start_yaw_rad))
        self.start_base_pose = start_base_pose
        self.interpolate_targets = bool(interpolate_targets)
        self.model_error = {"mass_scale": float(mass_scale), "trunk_com_offset_m": float(trunk_com_offset_m)}
        mode = pybullet.GUI if gui else pybullet.DIRECT
        self.client = bullet_client.BulletClient(connection_mode=mode)
        self.world: World | None = None
        self.body: RobotBody | None = None
        self.reset()

    # -- lifecycle -------------------------------------------------------------------------
    def reset(self, x_m: float | None = None, y_m: float | None = None, yaw_rad: float | None = None,
              lift_m: float = 0.0) -> None:
        """Rebuild the world and stand the robot in its initial posture, at rest, time 0.

        (x_m, y_m) is the midpoint of the soles and yaw_rad the heading (default: the start pose
        given to the constructor); the soles are lift_m above the ground there (0: on it).
        With start_base_pose (URDF base frame position m, quaternion xyzw) given to the
        constructor and no pose given here, the base is put exactly there instead (a pose
        from the whole-body IK, whose soles are on the ground)."""
        x = self.start[0] if x_m is None else x_m
        y = self.start[1] if y_m is None else y_m
        yaw = self.start[2] if yaw_rad is None else yaw_rad
        ground_z = ground_height_m(self.terrain, x, y)
        if ground_z is None:
            raise ConfigError(f"start position ({x}, {y}) is not on any terrain patch or ramp: "
                              f"move it onto the ground")
        c = self.client
        c.resetSimulation()
        c.setGravity(0, 0, -GRAVITY_MPS2)
        c.setPhysicsEngineParameter(fixedTimeStep=1.0 / self.physics_rate_hz,
                                    numSolverIterations=self.solver_iterations, numSubSteps=0)
        self.world = build_world(c, self.terrain, self.friction)
        self.body = load_body(c, self.spec, **self.model_error)
        if self.start_base_pose is not None and x_m is None and y_m is None and yaw_rad is None:
            place_at_base_pose(c, self.body, self.spec, *self.start_base_pose)
        else:
            place_standing(c, self.body, self.spec, x, y, yaw, ground_z, lift_m)
        self._tick = 0
        self._pushes: list[list] = []      # [force_N, physics steps left]
        self._fall_reason, self._fall_time_s = "", None
        self._overhang = False
        self._sole_contact = False
        self._wall_start = time.perf_counter()
        self._targets = dict(self.spec.initial_posture_rad)
        self._moving = False
        self._forces_Nm = np.array(self.body.efforts_Nm, float)   # servo force limits, N m
        n_joints = len(self.spec.joint_names)
        self._gains = ([self.position_gain] * n_joints, [self.velocity_gain] * n_joints)
        n = len(self.spec.joint_names)
        self._joint_v, self._joint_tau = np.zeros(n), np.zeros(n)   # after the last physics step
        self.stats = PlantStats(self.spec.joint_names, self.body.actuators, self.body.efforts_Nm)
        self.period_force_N = 0.0   # normal ground force averaged over the last step() call
        self._period: PeriodContacts | None = None   # the contacts of the last step() call
        self.foot_wrenches: FootWrenches | None = None   # per foot, the last step() call's (sensors.py)
        self._send_targets()

    def close(self) -> None:
        """Disconnect the PyBullet client (the plant is unusable afterwards)."""
        if self.client is not None:
            self.client.disconnect()
            self.client = None

    def __enter__(self) -> "PybulletPlant":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- inputs ----------------------------------------------------------------------------
    @property
    def t_s(self) -> float:
        return self._tick / self.physics_rate_hz

    def _send_targets(self, positions_rad=None, velocities_radps=None) -> None:
        names = self.spec.joint_names
        n = len(names)
        positions = [self._targets[j] for j in names] if positions_rad is None else positions_rad.tolist()
        velocities = [0.0] * n if velocities_radps is None else velocities_radps.tolist()
        self.client.setJointMotorControlArray(
            self.body.body_id, self.body.indices, pybullet.POSITION_CONTROL,
            targetPositions=positions, targetVelocities=velocities,
            forces=self._forces_Nm.tolist(), positionGains=self._gains[0], velocityGains=self._gains[1])

    def apply_push(self, force_N, duration_s: float) -> None:
        """Apply force_N (world frame, N) at the base's CoM during the next duration_s of physics."""
        force = [float(v) for v in force_N]
        if len(force) != 3:
            raise ConfigError(f"a push force must be a 3-vector in N, got {force_N!r}")
        steps = self._steps(duration_s, "push duration_s")
        self._pushes.append([force, steps])

    def _steps(self, duration_s: float, what: str) -> int:
        steps = round(duration_s * self.physics_rate_hz)
        if duration_s < 0 or abs(steps - duration_s * self.physics_rate_hz) > 1e-6:
            raise ConfigError(f"{what} = {duration_s} s is not a non-negative multiple of the physics "
                              f"step {1.0 / self.physics_rate_hz} s; change it or plant.physics_rate_hz")
        return steps

    def step(self, duration_s: float, joint_targets_rad: dict[str, float] | None = None,
             planned_contact: tuple[bool, bool] | None = None, running_support: bool = False) -> None:
        """Move the joint position targets (rad; joints not named keep theirs) to joint_targets_rad
        over duration_s and hold them.

        With interpolate_targets (constructor) the targets ramp linearly from the previous ones
        over the physics steps of duration_s, the servo velocity target being the ramp's slope
        (rad/s): a controller updating at a lower rate than the physics then drives the joints
        smoothly instead of in jumps at each update. Without it they jump at once. A step()
        without targets holds the last ones at zero velocity. planned_contact: the plan's (left,
        right) on the ground over the step, running_support: that support is a running step's
        (both for the contact statistics only).
        """
        n_steps = self._steps(duration_s, "step duration_s")
        ramp = None
        if joint_targets_rad:
            unknown = sorted(set(joint_targets_rad) - set(self._targets))
            if unknown:
                raise ConfigError(f"unknown joint(s) {unknown}; valid: {', '.join(self.spec.joint_names)}")
            names = self.spec.joint_names
            before = np.array([self._targets[j] for j in names])
            self._targets.update({k: float(v) for k, v in joint_targets_rad.items()})
            after = np.array([self._targets[j] for j in names])
            if self.interpolate_targets and n_steps > 1:
                ramp = (before, after - before, (after - before) / duration_s)
            else:
                self._send_targets()
        elif self._moving:        # targets held: stop the previous ramp's velocity target
            self._send_targets()
        self._moving = ramp is not None
        c, body = self.client, self.body
        step_simulation, contact_points = c.stepSimulation, c.getContactPoints   # bound once: hot loop
        drives, indices, stats = body.actuators, body.indices, self.stats
        period = PeriodContacts()
        wrenches = FootWrenches(body.foot_links)
        feet, world = wrenches.feet, self.world
        for i in range(n_steps):
            if drives is not None:   # the torque-speed envelope for this physics step
                self._forces_Nm = drives.force_limits_Nm(self._joint_v, self._joint_tau)
            if ramp is not None:
                self._send_targets(ramp[0] + ramp[1] * ((i + 1) / n_steps), ramp[2])
            elif drives is not None:   # targets held, new force limits
                self._send_targets()
            if self._pushes:
                com = c.getBasePositionAndOrientation(body.body_id)[0]
                for push in self._pushes:
                    c.applyExternalForce(body.body_id, -1, push[0], com, pybullet.WORLD_FRAME)
                    push[1] -= 1
                self._pushes = [p for p in self._pushes if p[1] > 0]
            step_simulation()
            self._tick += 1
            states = c.getJointStates(body.body_id, indices)
            self._joint_v = np.array([st[1] for st in states])
            self._joint_tau = np.array([st[3] for st in states])
            stats.joint(self._joint_v, self._joint_tau)
            f_left, f_right, weighted, link, overhang, sole = scan_contacts(
                contact_points(bodyA=body.body_id), feet, world, wrenches.sums)
            wrenches.steps += 1
            stats.contact(f_left, f_right, planned_contact, running_support)
            period.add(f_left, f_right, weighted)
            self._overhang |= overhang
            self._sole_contact |= sole
            if link is not None:
                self._fall(f"link {body.link_names[link]} touched the ground")
        self._period = period if period.steps else None
        self.period_force_N = sum(period.means()[:2]) if period.steps else 0.0
        self.foot_wrenches = wrenches if wrenches.steps else None
        self._check_base_height()
        if self.gui:     # pace a GUI run at real time
            time.sleep(max(0.0, self.t_s - (time.perf_counter() - self._wall_start)))

    # -- state -----------------------------------------------------------------------------
    def _fall(self, reason: str) -> None:
        if not self._fall_reason:
            self._fall_reason, self._fall_time_s = f"{reason} at t = {self.t_s:.3f} s", self.t_s

    def _check_base_height(self) -> None:
        pos, _ = base_pose(self.client, self.body)
        ground = ground_height_m(self.terrain, pos[0], pos[1])
        ground = self.world.floor_z_m if ground is None else ground
        height = pos[2] - ground
        if height < self.spec.fall_base_height_m:
            self._fall(f"base {height:.3f} m above the ground, below {self.spec.fall_base_height_m} m")

    def measure(self) -> Measurement:
        """The current state; overhang_contact and sole_contact cover the physics steps since the last
        measure()."""
        c, body = self.client, self.body
        com, com_vel = whole_body_com(c, body)
        pos, quat = base_pose(c, body)
        com_b = np.array(c.getBasePositionAndOrientation(body.body_id)[0])
        v_com_b, omega = (np.array(v) for v in c.getBaseVelocity(body.body_id))
        states = c.getJointStates(body.body_id, body.indices)
        names = self.spec.joint_names
        contacts = summarize_contacts(c.getContactPoints(bodyA=body.body_id), body, self.world)
        overhang = self._overhang or contacts.overhang
        # the feet's forces and the CoP averaged over the last step() (the force sensors' filter);
        # before any step, the instant's
        left_N, right_N, zmp = ((contacts.left_force_N, contacts.right_force_N, contacts.zmp_m)
                                if self._period is None else self._period.means())
        on_ground_N = left_N + right_N
        left_contact, right_contact = (force_N > CONTACT_FORCE_MIN_N for force_N in (left_N, right_N))
        sole_contact = self._sole_contact or on_ground_N > CONTACT_FORCE_MIN_N
        self._overhang = self._sole_contact = False
        return Measurement(
            t_s=self.t_s, com_position_m=frozen(com), com_velocity_mps=frozen(com_vel),
            base_position_m=frozen(pos), base_orientation_quat_xyzw=frozen(quat),
            base_linear_velocity_mps=frozen(v_com_b + np.cross(omega, pos - com_b)),
            base_angular_velocity_radps=frozen(omega),
            joint_positions_rad={n: s[0] for n, s in zip(names, states)},
            joint_velocities_radps={n: s[1] for n, s in zip(names, states)},
            left_force_N=left_N, right_force_N=right_N,
            left_contact=left_contact, right_contact=right_contact,
            zmp_m=frozen(zmp), fallen=bool(self._fall_reason),
            fall_reason=self._fall_reason, fall_time_s=self._fall_time_s, overhang_contact=overhang,
            sole_contact=sole_contact,
            left_sole_yaw_rad=self._sole_yaw_rad("left") if left_contact else math.nan,
            right_sole_yaw_rad=self._sole_yaw_rad("right") if right_contact else math.nan,
            left_sole_position_m=self._sole_position_m("left") if left_contact else (math.nan,) * 3,
            right_sole_position_m=self._sole_position_m("right") if right_contact else (math.nan,) * 3)

    def _sole_yaw_rad(self, side: str) -> float:
        """Heading of a foot link about world z: the angle of its x axis projected on the ground."""
        quat = self.client.getLinkState(self.body.body_id, self.body.foot_links[side])[5]
        x_axis = np.array(self.client.getMatrixFromQuaternion(quat)).reshape(3, 3)[:, 0]
        return math.atan2(x_axis[1], x_axis[0])

    def _sole_position_m(self, side: str) -> tuple[float, float, float]:
        """Origin of a sole frame (the URDF's sole link) in the world, m."""
        frame = self.spec.left_sole_frame if side == "left" else self.spec.right_sole_frame
        position = self.client.getLinkState(self.body.body_id, self.body.link_index[frame])[4]
        return tuple(float(v) for v in position)

    def link_frames(self) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
        """(link names, positions (n, 3) m, quaternions xyzw (n, 4)) of every URDF link frame in the
        world, the base link first, in the current state."""
        c, body = self.client, self.body
        n = len(body.masses_kg) - 1
        base_pos, base_quat = base_pose(c, body)
        states = c.getLinkStates(body.body_id, list(range(n)), computeForwardKinematics=1)
        positions = np.array([base_pos] + [st[4] for st in states])
        quats = np.array([base_quat] + [st[5] for st in states])
        return (body.link_names[-1], *(body.link_names[i] for i in range(n))), positions, quats

    def real_time_factor(self) -> float:
        """Simulated time over wall time since the last reset (> 1: faster than real time)."""
        wall = time.perf_counter() - self._wall_start
        return self.t_s / wall if wall > 0 else math.inf

"""Whole-body differential inverse kinematics on a floating-base Pinocchio model.

Tasks (world frame): CoM position (3), left and right sole poses (6 each), torso
orientation (3), optionally the waist (base link) orientation (3), and a posture term (actuated joints toward a reference posture).
Each Gauss-Newton step solves

    min_dq  sum_i w_i |J_i dq - e_i|^2 + w_posture |dq - N p|^2 + lambda |dq|^2
    s.t.    q_min - q_j <= dq_j <= q_max - q_j          (actuated joints; dq_j = 0 for fixed ones)

where e_i are the task errors, p the posture error (zero on the base) and N the
null-space projector of the stacked task Jacobian. Because N p lies in the null
space of the tasks, the fixed point (dq = 0) has zero task error whenever the
targets are reachable: the posture only chooses among the exact solutions, and
w_posture acts as regularisation. lambda = damping + (1/2) sum_i w_i |e_i|^2 is a
Levenberg-Marquardt damping (Sugihara, 2011) that vanishes with the error (full
Gauss-Newton steps near the solution) and keeps the iteration from oscillating
toward unreachable targets. The box is enforced by a warm-started ProxQP
workspace whenever the unconstrained step would leave it, and the resulting
joint angles are clipped to the limits, so the limits always hold.

Errors: positions in m, rotations in rad as |log3(R_target R^T)|; Jacobians in
LOCAL_WORLD_ALIGNED (linear velocity of the frame origin and angular velocity,
both in world axes).
"""
from __future__ import annotations

from typing import Mapping

import numpy as np
import pinocchio as pin
import proxsuite

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.kinematics.ik_types import IkResult, IkTargets, IkWeights, TaskErrors, TaskKinematics

__all__ = ["IkResult", "IkTargets", "IkWeights", "TaskErrors", "TaskKinematics", "WholeBodyIk"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class WholeBodyIk:
    """Differential IK for a floating-base humanoid; holds the model and one QP workspace.

    use_native_core: solve() and velocities() run on the C++ core (ismpc._native.kinematics, the
    same steps), a class attribute; off by default while kinematics.fmu embeds this Python
    implementation, so that an in-process run and a run through the FMU stay the same run.
    """

    use_native_core = False

    def __init__(self, model: pin.Model, left_sole_frame: str, right_sole_frame: str,
                 torso_frame: str, reference_posture_rad: np.ndarray | None = None,
                 weights: IkWeights = IkWeights(), waist_frame: str | None = None) -> None:
        if model.joints[1].shortname() != "JointModelFreeFlyer":
            raise ConfigError("the IK model needs a free-flyer root: build it with "
                              "pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())")
        self.model = model
        self.data = model.createData()
        self.weights = weights
        self._frames = {}
        roles = [("left", left_sole_frame), ("right", right_sole_frame), ("torso", torso_frame)]
        if waist_frame is not None:
            roles.append(("waist", waist_frame))
        for role, name in roles:
            if not model.existFrame(name):
                known = ", ".join(f.name for f in model.frames if f.name.endswith(("sole", "torso")))
                raise ConfigError(f"frame {name!r} ({role}) is not in the model; frames that look "
                                  f"right: {known or 'none'}")
            self._frames[role] = model.getFrameId(name)
        names = []
        for jid in range(2, model.njoints):
            if model.nqs[jid] != 1 or model.nvs[jid] != 1:
                raise ConfigError(f"joint {model.names[jid]!r} has {model.nqs[jid]} coordinates: only "
                                  "revolute/prismatic actuated joints are supported (no continuous joints)")
            names.append(model.names[jid])
        self.joint_names: tuple[str, ...] = tuple(names)
        self.n_joints = len(names)
        self.lower_rad = np.asarray(model.lowerPositionLimit[7:], dtype=float).copy()
        self.upper_rad = np.asarray(model.upperPositionLimit[7:], dtype=float).copy()
        if np.any(self.lower_rad > self.upper_rad):
            raise ConfigError("a joint has lower limit above its upper limit: fix the URDF <limit>")
        posture = np.zeros(self.n_joints) if reference_posture_rad is None else reference_posture_rad
        self.reference_posture_rad = np.clip(np.asarray(posture, dtype=float), self.lower_rad, self.upper_rad)
        self._qp = None
        self._native = None

    @classmethod
    def from_urdf(cls, urdf_path: str, left_sole_frame: str, right_sole_frame: str, torso_frame: str,
                  **kwargs) -> WholeBodyIk:
        """Load the URDF with a free-flyer root joint."""
        try:
            model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
        except (ValueError, RuntimeError) as error:
            raise ConfigError(f"cannot load robot URDF {urdf_path}: {error}") from error
        return cls(model, left_sole_frame, right_sole_frame, torso_frame, **kwargs)

    # configurations ------------------------------------------------------------------
    def posture_vector(self, joint_positions_rad: Mapping[str, float]) -> np.ndarray:
        """Actuated joint vector (solver order) from a name -> rad mapping; missing joints are 0."""
        unknown = set(joint_positions_rad) - set(self.joint_names)
        if unknown:
            raise ConfigError(f"unknown joints {sorted(unknown)}; the model has {list(self.joint_names)}")
        return np.array([float(joint_positions_rad.get(n, 0.0)) for n in self.joint_names])

    def joint_positions(self, q: np.ndarray) -> dict[str, float]:
        """name -> rad of the actuated joints of configuration q."""
        return {name: float(v) for name, v in zip(self.joint_names, q[7:])}

    def configuration(self, joints_rad: np.ndarray, base_in_world: pin.SE3 = pin.SE3.Identity()) -> np.ndarray:
        """Full configuration (nq) from actuated joints and the base pose."""
        return np.concatenate([pin.SE3ToXYZQUAT(base_in_world), np.asarray(joints_rad, dtype=float)])

    # task kinematics -----------------------------------------------------------------
    def kinematics(self, q: np.ndarray, jacobians: bool = True) -> TaskKinematics:
        """CoM, sole and torso placements at q, with their Jacobians when asked."""
        model, data = self.model, self.data
        if jacobians:
            pin.computeJointJacobians(model, data, q)
            com_jac = pin.jacobianCenterOfMass(model, data, False)   # uses the kinematics just computed
            com = data.com[0].copy()
        else:
            com = pin.centerOfMass(model, data, q, False).copy()
            com_jac = None
        pin.updateFramePlacements(model, data)

        def frame(role):
            fid = self._frames[role]
            jac = pin.getFrameJacobian(model, data, fid, _LWA) if jacobians else None
            return data.oMf[fid].copy(), jac

        left, j_left = frame("left")
        right, j_right = frame("right")
        torso, j_torso = frame("torso")
        waist, j_waist = frame("waist") if "waist" in self._frames else (None, None)
        return TaskKinematics(com, com_jac, left, j_left, right, j_right, torso.rotation.copy(),
                              None if j_torso is None else j_torso[3:],
                              None if waist is None else waist.rotation.copy(),
                              None if j_waist is None else j_waist[3:])

    def errors(self, q: np.ndarray, targets: IkTargets, kin: TaskKinematics | None = None) -> TaskErrors:
        kin = self.kinematics(q, jacobians=False) if kin is None else kin
        e = self._residuals(q, kin, targets)
        return TaskErrors(
            com_m=float(np.linalg.norm(e["com"])),
            left_sole_m=float(np.linalg.norm(e["left"][:3])),
            left_sole_rad=float(np.linalg.norm(e["left"][3:])),
            right_sole_m=float(np.linalg.norm(e["right"][:3])),
            right_sole_rad=float(np.linalg.norm(e["right"][3:])),
            torso_rad=float(np.linalg.norm(e["torso"])),
            posture_rad=float(np.linalg.norm(e["posture"])),
            waist_rad=float(np.linalg.norm(e["waist"])) if "waist" in e else 0.0,
        )

    def _residuals(self, q: np.ndarray, kin: TaskKinematics, targets: IkTargets) -> dict[str, np.ndarray]:
        def pose_error(current: pin.SE3, target: pin.SE3) -> np.ndarray:
            rotation = pin.log3(target.rotation @ current.rotation.T)
            return np.concatenate([target.translation - current.translation, rotation])

        posture = self.reference_posture_rad if targets.posture_rad is None else targets.posture_rad
        residuals = {
            "com": np.asarray(targets.com_position_m, dtype=float) - kin.com_m,
            "left": pose_error(kin.left_sole, targets.left_sole_in_world),
            "right": pose_error(kin.right_sole, targets.right_sole_in_world),
            "torso": pin.log3(np.asarray(targets.torso_rotation_in_world) @ kin.torso_rotation.T),
            "posture": np.asarray(posture, dtype=float) - q[7:],
        }
        if kin.waist_rotation is not None:
            waist = targets.torso_rotation_in_world if targets.waist_rotation_in_world is None \
                else targets.waist_rotation_in_world
            residuals["waist"] = pin.log3(np.asarray(waist) @ kin.waist_rotation.T)
        return residuals

    # solving ---------------------------------------------------------------------------
    def step(self, q: np.ndarray, targets: IkTargets, kin: TaskKinematics | None = None) -> np.ndarray:
        """One Gauss-Newton step from q (kin: its kinematics with Jacobians, if at hand).

        Returns the new configuration; its actuated joints are within their limits.
        """
        w = self.weights
        kin = self.kinematics(q) if kin is None or kin.com_jacobian is None else kin
        e = self._residuals(q, kin, targets)
        jac = self._stacked_jacobian(kin)
        err = np.concatenate([e["com"], e["left"], e["right"], e["torso"]] + ([e["waist"]] if "waist" in e else []))
        row_w = self.row_weights(targets.left_weight, targets.right_weight)
        # posture error projected on the null space of the tasks: N p = p - J^+ J p
        posture = np.concatenate([np.zeros(6), e["posture"]])
        jjt = jac @ jac.T + 1e-9 * np.eye(jac.shape[0])
        null_posture = posture - jac.T @ np.linalg.solve(jjt, jac @ posture)
        # Levenberg-Marquardt damping that grows with the weighted error: fast near the solution,
        # no oscillation when the targets cannot be reached
        damping = w.damping + w.error_damping * 0.5 * float(err @ (row_w * err))
        hessian = jac.T @ (row_w[:, None] * jac)
        hessian[np.diag_indices_from(hessian)] += w.posture + damping
        gradient = -(jac.T @ (row_w * err)) - w.posture * null_posture
        lower = np.concatenate([np.full(6, -1e20), self.lower_rad - q[7:]])
        upper = np.concatenate([np.full(6, 1e20), self.upper_rad - q[7:]])
        dq = np.zeros(self.model.nv)
        if targets.fixed_joints:     # the fixed joints are out of the step (the box keeps them there)
            fixed = 6 + np.asarray(targets.fixed_joints, dtype=int)
            lower[fixed], upper[fixed] = 0.0, 0.0
            free = np.setdiff1d(np.arange(self.model.nv), fixed)
            dq[free] = np.linalg.solve(hessian[np.ix_(free, free)], -gradient[free])
        else:
            dq = np.linalg.solve(hessian, -gradient)
        if np.any(dq < lower - 1e-12) or np.any(dq > upper + 1e-12):
            dq = self._solve_boxed(hessian, gradient, lower, upper)
        dq = np.clip(dq, lower, upper)
        norm = np.linalg.norm(dq[6:])
        if norm > w.max_step_rad:
            dq *= w.max_step_rad / norm
        q_new = pin.integrate(self.model, q, dq)
        q_new[7:] = np.clip(q_new[7:], self.lower_rad, self.upper_rad)
        return q_new

    def _solve_boxed(self, hessian, gradient, lower, upper) -> np.ndarray:
        n = hessian.shape[0]
        if self._qp is None:
            self._qp = proxsuite.proxqp.dense.QP(n, 0, 0, True)
            self._qp.settings.eps_abs = 1e-10
            self._qp.settings.eps_rel = 0.0
            self._qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            self._qp.init(hessian, gradient, None, None, None, None, None, lower, upper)
        else:
            self._qp.update(H=hessian, g=gradient, l_box=lower, u_box=upper)
        self._qp.solve()
        x = self._qp.results.x
        if self._qp.results.info.status != proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED or not np.all(np.isfinite(x)):
            # fallback: the clamped unconstrained step (still inside the box after clipping)
            x = np.linalg.solve(hessian, -gradient)
        return np.array(x)

    def solve(self, q: np.ndarray, targets: IkTargets, max_iterations: int = 1,
              tolerance_m: float = 1e-6, tolerance_rad: float = 1e-6) -> IkResult:
        """Up to max_iterations steps; stops once the position and rotation errors are within tolerance.

        The result carries the kinematics (with Jacobians) at the returned configuration.
        """
        if self.use_native_core:
            return self._solve_native(q, targets, max_iterations, tolerance_m, tolerance_rad)
        q = np.array(q, dtype=float)
        kin = self.kinematics(q)
        errors = self.errors(q, targets, kin)
        iterations = 0
        while iterations < max_iterations and not self._within(errors, tolerance_m, tolerance_rad):
            q = self.step(q, targets, kin)
            kin = self.kinematics(q)
            errors = self.errors(q, targets, kin)
            iterations += 1
        return IkResult(q, errors, iterations, self._within(errors, tolerance_m, tolerance_rad), kin)

    def _native_core(self):
        """The C++ WholeBodyIk of this model and these weights (made again when the weights change)."""
        if self._native is None or self._native[1] != self.weights:   # built with these weights
            from dataclasses import asdict

            from ismpc._native import kinematics as core
            from ismpc.fmus.estimator.model_data import model_description

            joints, frames = model_description(self.model)
            names = {role: self.model.frames[fid].name for role, fid in self._frames.items()}
            self._native = (core.WholeBodyIk(joints, frames, names["left"], names["right"], names["torso"],
                                             self.lower_rad, self.upper_rad, self.reference_posture_rad,
                                             asdict(self.weights), names.get("waist")), self.weights)
        return self._native[0]

    def _solve_native(self, q, targets: IkTargets, max_iterations: int, tolerance_m: float,
                      tolerance_rad: float) -> IkResult:
        native = self._native_core()
        native.reference_posture_rad = self.reference_posture_rad   # callers may have changed it
        left, right = targets.left_sole_in_world, targets.right_sole_in_world
        posture = None if targets.posture_rad is None else np.asarray(targets.posture_rad, dtype=float)
        waist = None if targets.waist_rotation_in_world is None else np.asarray(targets.waist_rotation_in_world, dtype=float)
        q_out, e, iterations, converged, k = native.solve(
            np.asarray(q, dtype=float), np.asarray(targets.com_position_m, dtype=float), left.rotation,
            left.translation, right.rotation, right.translation,
            np.asarray(targets.torso_rotation_in_world, dtype=float), posture, waist,
            float(targets.left_weight), float(targets.right_weight), [int(j) for j in targets.fixed_joints],
            int(max_iterations), float(tolerance_m), float(tolerance_rad))
        kin = TaskKinematics(k[0], k[1], pin.SE3(k[2], k[3]), k[4], pin.SE3(k[5], k[6]), k[7], k[8], k[9],
                             k[10], k[11])
        return IkResult(q_out, TaskErrors(*e), iterations, converged, kin)

    def velocities(self, kin: TaskKinematics, com_velocity_mps: np.ndarray, left_sole_twist: np.ndarray,
                   right_sole_twist: np.ndarray, left_weight: float = 1.0, right_weight: float = 1.0,
                   fixed_joints: tuple[int, ...] = (), fixed_rates_radps: np.ndarray | None = None) -> np.ndarray:
        """Generalised velocity (nv) realising the task velocities (torso and waist angular velocity zero).

        Twists are (linear m/s, angular rad/s) in world axes; weighted damped least squares with
        the IK weights, no limits (a feed-forward for joint servos). fixed_joints (actuated joints,
        solver order) move at fixed_rates_radps (rad/s, zero if None); the others make up for them.
        """
        if self.use_native_core:
            return self._velocities_native(kin, com_velocity_mps, left_sole_twist, right_sole_twist, left_weight,
                                           right_weight, fixed_joints, fixed_rates_radps)
        w = self.weights
        jac = self._stacked_jacobian(kin)
        rhs = np.concatenate([com_velocity_mps, left_sole_twist, right_sole_twist, np.zeros(3)]
                             + ([np.zeros(3)] if kin.waist_jacobian is not None else []))
        row_w = self.row_weights(left_weight, right_weight)
        v = np.zeros(self.model.nv)
        fixed = 6 + np.asarray(fixed_joints, dtype=int)
        if len(fixed):
            v[fixed] = 0.0 if fixed_rates_radps is None else fixed_rates_radps
            rhs = rhs - jac[:, fixed] @ v[fixed]
        free = np.setdiff1d(np.arange(self.model.nv), fixed)
        jac = jac[:, free]
        hessian = jac.T @ (row_w[:, None] * jac) + w.damping * np.eye(len(free))
        v[free] = np.linalg.solve(hessian, jac.T @ (row_w * rhs))
        return v

    def _velocities_native(self, kin: TaskKinematics, com_velocity_mps, left_sole_twist, right_sole_twist,
                           left_weight: float, right_weight: float, fixed_joints, fixed_rates_radps) -> np.ndarray:
        """velocities() on the C++ core (the same operations)."""
        rates = None if fixed_rates_radps is None else np.asarray(fixed_rates_radps, dtype=float)
        return self._native_core().velocities(
            kin.com_jacobian, kin.left_sole_jacobian, kin.right_sole_jacobian, kin.torso_jacobian, kin.waist_jacobian,
            np.asarray(com_velocity_mps, dtype=float), np.asarray(left_sole_twist, dtype=float),
            np.asarray(right_sole_twist, dtype=float), float(left_weight), float(right_weight),
            [int(j) for j in fixed_joints], rates)

    def row_weights(self, left_scale: float = 1.0, right_scale: float = 1.0) -> np.ndarray:
        """Weight of each task row; the sole rows scaled by left_scale and right_scale."""
        w = self.weights
        foot_w = [w.foot_position] * 3 + [w.foot_rotation] * 3
        waist_w = [w.waist] * 3 if "waist" in self._frames else []
        return np.array([w.com] * 3 + [left_scale * v for v in foot_w] + [right_scale * v for v in foot_w]
                        + [w.torso] * 3 + waist_w)

    @staticmethod
    def _stacked_jacobian(kin: TaskKinematics) -> np.ndarray:
        """Task rows: CoM (3), left sole (6), right sole (6), torso (3), waist (3, if any)."""
        rows = [kin.com_jacobian, kin.left_sole_jacobian, kin.right_sole_jacobian, kin.torso_jacobian]
        if kin.waist_jacobian is not None:
            rows.append(kin.waist_jacobian)
        return np.vstack(rows)

    @staticmethod
    def _within(errors: TaskErrors, tolerance_m: float, tolerance_rad: float) -> bool:
        return errors.max_position_m <= tolerance_m and errors.max_rotation_rad <= tolerance_rad

"""IS-MPC tick: QP-z, then QP-xy with lambda from QP-z, then the first inputs (paper section 5).

With the default solver ("proxqp": exact active sets, ProxQP when they do not settle) the tick is
the C++ core's (ismpc._native.mpc, fmus/native/src/mpc: the same core as mpc.fmu); with any
other qpsolvers solver, the Python implementation below (the reference path of the tests and
the solver comparisons of `ismpc bench`).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ismpc.fmus.common.plan import Plan
from ismpc.fmus.mpc.activeset import factor_hessian, shifted_working_set, solve_active_set
from ismpc.fmus.mpc.boxqp import solve_box_qp
from ismpc.fmus.mpc.horizontal import build_qp_xy, relax_stability
from ismpc.fmus.mpc.params import MpcParams
from ismpc.fmus.mpc.qp import XY_ITERATIONS_PER_TICK, make_backend
from ismpc.fmus.mpc.timeline import FLIGHT, PHASE_NAMES, sample_plan
from ismpc.fmus.mpc.vertical import VerticalModel, build_qp_z, ramp_rise_m, vertical_prediction


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class ComState:
    """CoM state at t_k, world frame."""

    position_m: np.ndarray   # (3,)
    velocity_mps: np.ndarray  # (3,)


@dataclass   # built every tick: a plain dataclass builds 4x faster than a frozen one
class MpcOutput:
    """Everything one tick produces. CoM values are the prediction at t_{k+1} = t_k + delta."""

    t_s: float
    com_position_m: np.ndarray        # (3,) at t_k + delta
    com_velocity_mps: np.ndarray      # (3,) at t_k + delta
    com_acceleration_mps2: np.ndarray  # (3,) over [t_k, t_k + delta)
    zmp_m: np.ndarray                 # (3,) first ZMP sample; NaN in flight
    f_z_N: float
    lambda_1ps2: float
    com_height_ref_m: float           # z_z + h at t_k + delta
    footsteps_m: np.ndarray           # (K, 4) adapted x, y, z, yaw of the plan footsteps from the support on
    footstep_indices: np.ndarray      # (K,) their indices in the plan
    next_footstep_index: int          # first footstep that has not touched the ground
    phase: str                        # "single" | "double" | "flight"
    support_side: str                 # "left" | "right" | "both" | "none"
    phase_time_left_s: float
    qp_z_status: str
    qp_xy_status: str
    fallback: str                     # "" | "relaxed_stability" | "shifted_previous"
    qp_z_ms: float
    qp_xy_ms: float
    tick_ms: float
    zmp_prediction_m: np.ndarray      # (C, 2) ZMP samples over the control horizon (NaN in flight)
    z_prediction_m: np.ndarray        # (C+1,) CoM height prediction


@dataclass
class MpcState:
    """Memory between ticks (for warm starts, increments and the fallback)."""

    f_prev_N: float | None = None
    zmp_prev_xy: np.ndarray | None = None
    last_xy_solution: np.ndarray | None = None
    fallbacks: int = 0
    z_active_lo: np.ndarray | None = None      # QP-z samples at f_min last tick (active-set guess)
    # QP-xy rows held at their lower / upper bound last tick, per problem ("x", "y", "xy")
    xy_working: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    # last adapted position of each footstep the QP could move, by start_s: once a footstep
    # touches the ground this is where it stands
    adapted_xy: dict[float, tuple[float, float]] = field(default_factory=dict)
    # (start_s, x, y, side code, the step from it runs) of the footstep under the robot last tick,
    # and the same but start_s of the one before it (the current swing's lift-off, swing_momentum.py)
    support: tuple[float, float, float, int, bool] | None = None
    previous_support: tuple[float, float, int, bool] | None = None
    ticks: int = 0
    tick_ms: list[float] = field(default_factory=list)


class IsMpc:
    """The two-stage IS-MPC. step() is one tick at t_k; the plan covers at least the preview horizon."""

    # the default solver's tick runs in the C++ core; False: the Python implementation (a
    # reference path for the tests, which set it on a subclass or for the time of a check)
    use_native_core = True

    def __init__(self, params: MpcParams) -> None:
        self.params = params
        self._native = None
        if params.solver == "proxqp" and self.use_native_core:
            from dataclasses import asdict

            from ismpc._native import mpc as core

            self._native = core.IsMpc(asdict(params))
            self.state = MpcState()
            return
        self.vmodel = VerticalModel(params)
        # QP-z has box constraints only; its solution moves too much between ticks for a
        # warm start to help, and 1e-7 in f_z / (m g) is far below a newton
        self._z_backend = make_backend(params.solver, box=True, warm_start=False, eps_abs=1e-7)
        self._xy_backends = {key: make_backend(params.solver) for key in ("x", "y", "xy")}
        self.state = MpcState()

    def reset(self) -> None:
        self.__init__(self.params)

    def _native_step(self, t_s: float, com: ComState, plan: Plan,
                     swing_foot_xy: np.ndarray | None) -> MpcOutput:
        from ismpc.fmus.planner._convert import plan_in

        swing = None if swing_foot_xy is None else (float(swing_foot_xy[0]), float(swing_foot_xy[1]))
        d = self._native.step(float(t_s), [float(x) for x in com.position_m],
                              [float(x) for x in com.velocity_mps], plan_in(plan), swing)
        st = self.state
        st.fallbacks, st.ticks = self._native.fallbacks, self._native.ticks
        st.tick_ms.append(d["tick_ms"])
        arr = np.array
        return MpcOutput(
            t_s=t_s, com_position_m=arr(d["com_position_m"]), com_velocity_mps=arr(d["com_velocity_mps"]),
            com_acceleration_mps2=arr(d["com_acceleration_mps2"]), zmp_m=arr(d["zmp_m"]),
            f_z_N=d["f_z_N"], lambda_1ps2=d["lambda_1ps2"], com_height_ref_m=d["com_height_ref_m"],
            footsteps_m=arr(d["footsteps_m"]).reshape(-1, 4),
            footstep_indices=arr(d["footstep_indices"], dtype=np.int64),
            next_footstep_index=d["next_footstep_index"], phase=d["phase"],
            support_side=d["support_side"], phase_time_left_s=d["phase_time_left_s"],
            qp_z_status=d["qp_z_status"], qp_xy_status=d["qp_xy_status"], fallback=d["fallback"],
            qp_z_ms=d["qp_z_ms"], qp_xy_ms=d["qp_xy_ms"], tick_ms=d["tick_ms"],
            zmp_prediction_m=arr(d["zmp_prediction_m"]).reshape(-1, 2),
            z_prediction_m=arr(d["z_prediction_m"]))

    def step(self, t_s: float, com: ComState, plan: Plan,
             swing_foot_xy: np.ndarray | None = None) -> MpcOutput:
        if self._native is not None:
            return self._native_step(t_s, com, plan, swing_foot_xy)
        t0 = time.perf_counter()
        p, st = self.params, self.state
        C, g, m = p.C, p.gravity_mps2, p.mass_kg
        pos = np.asarray(com.position_m, dtype=float)
        vel = np.asarray(com.velocity_mps, dtype=float)
        tl = sample_plan(plan, t_s, p.delta_s, p.P)

        # stage 1: QP-z
        f_prev = st.f_prev_N if st.f_prev_N is not None else m * g
        # on a tilted support the height reference is h above the ramp under the CoM
        rise = ramp_rise_m(tl, float(pos[0]), float(vel[0])) if tl.tilted else None
        zp = build_qp_z(self.vmodel, tl, pos[2], vel[2], f_prev, rise)
        zsol = None
        if p.solver == "proxqp":   # default path: the exact box solver, ProxQP if it does not converge
            # last tick's lower-active samples, one sample earlier
            zsol, st.z_active_lo = solve_box_qp(zp, st.z_active_lo, shift_guess=True)
        if zsol is None or not zsol.found:
            zsol = self._z_backend.solve(zp)
        if zsol.found:
            w = zsol.x
        else:  # box-constrained and convex: only a numerical failure lands here; clip the
            w = np.clip(np.full(C, f_prev / (m * g)), zp.l, zp.u)  # previous force to the bounds
        vpred = vertical_prediction(self.vmodel, tl, pos[2], vel[2], w)

        # stage 2: QP-xy with lambda from QP-z
        h_end = vpred.z_m[C] - tl.z_mc_m[C]
        j0 = int(tl.step[0])
        start0 = float(tl.window.start[j0])
        if st.support is not None and st.support[0] != start0:
            st.previous_support = st.support[1:]
        hp = build_qp_xy(p, tl, vpred.lambda_1ps2, h_end, [pos[0], vel[0]],
                         [pos[1], vel[1]], t_s, st.zmp_prev_xy, swing_foot_xy, st.adapted_xy,
                         st.previous_support)
        st.support = (start0, float(hp.fvars.xy_m[0, 0]), float(hp.fvars.xy_m[0, 1]), int(tl.window.side[j0]),
                      bool(tl.window.run[j0]))
        x_sol, xy_status, xy_ms, fallback = self._solve_xy(hp)

        # first inputs and the exact one-interval prediction
        n1 = C + p.max_footsteps
        zx, zy = float(x_sol[0]), float(x_sol[n1])
        support0 = tl.phase[0] != FLIGHT
        lam0 = float(vpred.lambda_1ps2[0])
        (p00, p01), (p10, p11) = hp.first_interval[0].tolist()
        b0, b1 = hp.first_interval[1].tolist()
        x, vx, y, vy = float(pos[0]), float(vel[0]), float(pos[1]), float(vel[1])
        com_next = np.array([p00 * x + p01 * vx + b0 * zx,
                             p00 * y + p01 * vy + b0 * zy, vpred.z_m[1]])
        vel_next = np.array([p10 * x + p11 * vx + b1 * zx,
                             p10 * y + p11 * vy + b1 * zy, vpred.zdot_mps[1]])
        acc = np.array([lam0 * (x - zx), lam0 * (y - zy), g * float(w[0]) - g])

        fv = hp.fvars
        steps = tl.footsteps
        win = tl.window
        feet = np.empty((len(fv.indices), 4))
        feet[:, :2] = fv.xy_m
        feet[:, 2] = win.z[fv.indices]
        feet[:, 3] = win.yaw_plan[fv.indices]
        for n_j in np.flatnonzero(fv.var_slot >= 0).tolist():
            slot = int(fv.var_slot[n_j])
            fx, fy = float(x_sol[C + slot]), float(x_sol[n1 + C + slot])
            feet[n_j, 0], feet[n_j, 1] = fx, fy
            st.adapted_xy[steps[int(fv.indices[n_j])].start_s] = (fx, fy)
        if len(st.adapted_xy) > 64:   # forget footsteps long behind
            for key in [k for k in st.adapted_xy if k < t_s - 10.0]:
                del st.adapted_xy[key]
        zmp_pred = np.empty((C, 2))
        zmp_pred[:, 0] = x_sol[:C]
        zmp_pred[:, 1] = x_sol[n1:n1 + C]
        zmp_pred[tl.flight[:C]] = np.nan

        st.f_prev_N = float(w[0] * m * g)
        st.zmp_prev_xy = np.array([zx, zy]) if support0 else None
        st.last_xy_solution = x_sol
        st.ticks += 1
        phase = PHASE_NAMES[int(tl.phase[0])]
        j0 = int(tl.step[0])  # window index
        side = steps[j0].side if phase == "single" else ("none" if phase == "flight" else "both")
        tick_ms = (time.perf_counter() - t0) * 1e3
        st.tick_ms.append(tick_ms)
        return MpcOutput(
            t_s=t_s,
            com_position_m=com_next, com_velocity_mps=vel_next, com_acceleration_mps2=acc,
            zmp_m=np.array([zx, zy, tl.z_mc_m[0]]) if support0 else np.full(3, np.nan),
            f_z_N=float(w[0] * m * g), lambda_1ps2=lam0,
            com_height_ref_m=float(tl.z_mc_m[1] + tl.h_m[1] + (0.0 if rise is None else rise[1])),
            footsteps_m=feet, footstep_indices=fv.indices + tl.first_index,
            next_footstep_index=fv.next_index + tl.first_index,
            phase=phase, support_side=side, phase_time_left_s=tl.time_left_s,
            qp_z_status=zsol.status, qp_xy_status=xy_status, fallback=fallback,
            qp_z_ms=zsol.solve_ms, qp_xy_ms=xy_ms, tick_ms=tick_ms,
            zmp_prediction_m=zmp_pred, z_prediction_m=vpred.z_m,
        )

    def _solve_exact(self, name: str, prob, factor):
        """The active-set solution from last tick's working rows, shifted by one ZMP sample."""
        guess = self.state.xy_working.get(name)
        guess_lo = guess_hi = None
        if guess is not None and guess[0].shape[0] == prob.C.shape[0]:
            guess_lo, guess_hi = shifted_working_set(guess[0], guess[1], prob.l, prob.u,
                                                     self.params.C, name == "xy")
        sol, at_lo, at_hi = solve_active_set(prob, factor, guess_lo, guess_hi)
        if sol.found:
            self.state.xy_working[name] = (at_lo, at_hi)
        return sol

    def _solve_xy(self, hp) -> tuple[np.ndarray, str, float, str]:
        """Solve QP-xy (QP-x and QP-y when uncoupled). An infeasible or failed problem falls back
        to a relaxed stability constraint (a heavily weighted cost term instead of an
        equality), then to the previous solution shifted by one sample."""
        problems = [hp.problem] if hp.coupled else list(hp.axes)
        names = ["xy"] if hp.coupled else ["x", "y"]
        parts, statuses, total_ms, used = [], [], 0.0, []
        budget = XY_ITERATIONS_PER_TICK   # ProxQP outer iterations left this tick
        exact = self.params.solver == "proxqp"
        if exact:   # QP-x and QP-y share their Hessian: one factor for both
            t0 = time.perf_counter()
            factor = factor_hessian(problems[0].H)
            total_ms += (time.perf_counter() - t0) * 1e3
        for name, prob in zip(names, problems):
            sol = None
            if exact and factor is not None:   # default path: exact active sets, ProxQP if needed
                sol = self._solve_exact(name, prob, factor)
                total_ms += sol.solve_ms
            if sol is None or not sol.found:
                sol = self._xy_backends[name].solve(prob, max_iter=budget)
                total_ms += sol.solve_ms
                budget -= sol.iterations
            if not sol.found:
                sol_r = self._xy_backends[name].solve(relax_stability(prob), max_iter=budget)
                total_ms += sol_r.solve_ms
                budget -= sol_r.iterations
                if sol_r.found:
                    used.append("relaxed_stability")
                    sol = sol_r
            statuses.append(f"{name}:{sol.status}" if not sol.found else sol.status)
            parts.append(sol.x)
        status = statuses[0] if len(set(statuses)) == 1 else " ".join(statuses)
        if all(x is not None for x in parts):
            if used:
                self.state.fallbacks += 1
            return np.concatenate(parts), status, total_ms, "relaxed_stability" if used else ""
        self.state.fallbacks += 1
        prev = self.state.last_xy_solution
        C = self.params.C
        if prev is None:   # nothing to shift: the unconstrained minimiser of the cost
            prev = np.concatenate([np.linalg.lstsq(q.H, -q.g, rcond=None)[0] for q in problems])
        x = prev.copy()
        for off in (0, C + self.params.max_footsteps):
            x[off:off + C - 1] = prev[off + 1:off + C]
        return x, status, total_ms, "shifted_previous"

"""The benchmark's running gait: a velocity-planner plan fast enough to run, per robot.

A step runs when L = v T > L_max (paper section 6). HRP-4 uses the paper's
1.15 m/s of section 7.3 (T = 0.43 s, L = 0.49 m > 0.35 m). For OP3
(T_bar 0.6 s, L_bar 0.07 m, L_max 0.15 m, alpha 0.4) running needs
v > 0.375 m/s; 0.5 m/s gives T = 0.35 s (0.25 s single support, 0.10 s
flight), L = 0.175 m. One plan from standing covers the whole benchmark, so
every solver gets the same QPs: a stance, one walking step, then running steps.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Plan
from ismpc.fmus.mpc import MpcParams, VhipPlant
from ismpc.fmus.planner import (CommandSchedule, StartFeet, VelocityPlanner, hrp4_planner_params,
                                op3_planner_params)
from ismpc.robots import ROBOT_NAMES, load_robot

RUN_SPEED_MPS = {"hrp4": 1.15, "op3": 0.5}
_PLANNER_PARAMS = {"hrp4": hrp4_planner_params, "op3": op3_planner_params}
_PLAN_MARGIN_S = 1.0


@dataclass(frozen=True)
class RunningCase:
    """One robot's benchmark gait: MPC parameters, the plan, which ticks are measured."""

    robot: str
    speed_mps: float
    params: MpcParams            # the robot's defaults (solver "proxqp")
    plan: Plan                   # covers every tick plus the preview horizon
    first_run_tick: int          # first tick of the first running step (after stance + walk step)
    warmup_ticks: int            # ticks run before the measured ones
    measured_ticks: int

    @property
    def total_ticks(self) -> int:
        return self.warmup_ticks + self.measured_ticks

    @property
    def delta_ms(self) -> float:
        return self.params.delta_s * 1e3

    def plant(self) -> VhipPlant:
        """The point mass at rest over the stance footstep, at its reference height."""
        f = self.plan.footsteps[0]
        return VhipPlant(np.array([f.x_m, f.y_m, f.z_m + f.com_height_m]), np.zeros(3),
                         self.params.mass_kg)


def timed_step(mpc, t_s: float, state, plan):
    """One IsMpc.step with its wall time (perf_counter) and process CPU time, both in ms."""
    c0, t0 = time.process_time(), time.perf_counter()
    out = mpc.step(t_s, state, plan)
    return out, (time.perf_counter() - t0) * 1e3, (time.process_time() - c0) * 1e3


def _plan(robot: str, speed_mps: float, cover_s: float) -> tuple[Plan, float]:
    planner = VelocityPlanner(_PLANNER_PARAMS[robot](preview_horizon_s=cover_s))
    plan = planner.plan_from_standing(0.0, StartFeet(), CommandSchedule.constant(speed_mps))
    runs = [f for f in plan.footsteps if f.mode == "run"]
    if not runs:
        raise ConfigError(
            f"{robot}: the planner walks at {speed_mps} m/s (L = v T <= L_max = "
            f"{planner.params.L_max_m} m): command a faster speed to benchmark a running plan")
    return plan, runs[0].start_s


def running_case(robot: str, measured_ticks: int, warmup_ticks: int | None = None,
                 speed_mps: float | None = None) -> RunningCase:
    """The running benchmark of `robot`: warmup_ticks unmeasured ticks, then measured_ticks.

    warmup_ticks None: up to the first running step (the stance and the walking step that
    precede it are not the running gait). speed_mps: forward command (m/s), default
    RUN_SPEED_MPS[robot]; ConfigError when the planner would walk at that speed.
    """
    if robot not in ROBOT_NAMES:
        raise ConfigError(f"unknown robot {robot!r}; valid robots: {', '.join(ROBOT_NAMES)}")
    if measured_ticks < 1:
        raise ConfigError(f"the benchmark needs at least one measured tick, got {measured_ticks}")
    if warmup_ticks is not None and warmup_ticks < 0:
        raise ConfigError(f"warm-up ticks must be >= 0, got {warmup_ticks}")
    params = load_robot(robot).mpc_params()
    speed = RUN_SPEED_MPS[robot] if speed_mps is None else float(speed_mps)
    _, run_start_s = _plan(robot, speed, params.preview_horizon_s)
    first_run_tick = int(math.ceil(run_start_s / params.delta_s - 1e-9))
    warmup = first_run_tick if warmup_ticks is None else int(warmup_ticks)
    cover_s = (warmup + measured_ticks) * params.delta_s + params.preview_horizon_s + _PLAN_MARGIN_S
    plan, _ = _plan(robot, speed, cover_s)
    return RunningCase(robot, speed, params, plan, first_run_tick, warmup, int(measured_ticks))


def percentile_ms(values_ms, q: float) -> float:
    """The q-th percentile (linear interpolation) of a list of times in ms; NaN when empty."""
    a = np.asarray(values_ms, dtype=float)
    return float(np.percentile(a, q)) if a.size else float("nan")


def time_stats(prefix: str, values_ms) -> dict[str, float]:
    """{prefix}median_ms, {prefix}p95_ms, {prefix}mean_ms, {prefix}max_ms, rounded to 1 ns."""
    a = np.asarray(values_ms, dtype=float)
    stats = {"median_ms": percentile_ms(a, 50), "p95_ms": percentile_ms(a, 95),
             "mean_ms": float(a.mean()) if a.size else float("nan"),
             "max_ms": float(a.max()) if a.size else float("nan")}
    return {f"{prefix}{k}": round(v, 6) for k, v in stats.items()}


def delta_ratios(row: dict, delta_ms: float) -> dict[str, float]:
    """How far under the sampling period: median / delta, p95 / delta, delta / median."""
    med, p95 = row["median_ms"], row["p95_ms"]
    # six significant digits: a tick far under its period (the native MPC's) keeps its precision
    return {"median_over_delta": float(f"{med / delta_ms:.6g}"), "p95_over_delta": float(f"{p95 / delta_ms:.6g}"),
            "times_under_delta": round(delta_ms / med, 3) if med > 0 else float("inf")}

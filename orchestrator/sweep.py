"""Top running speed: HRP-4 on flat ground commanded to ever faster speeds, 10 m each.

Each speed is one scenario (built as YAML text and checked by the scenario loader like any
file), run once per ground friction (`plant.friction` set as a `--set` override would set it).
The robot walks at WALK_MPS for WALK_S, then the command steps to RUN_START_MPS and rises from
there in piecewise-constant steps of accel * STEP_S every STEP_S (never above the ramp
RUN_START_MPS + accel (t - WALK_S)) to the speed under test; the velocity-driven planner (paper
section 6) runs once L = v T exceeds L_max. Four choices make this a test of running rather
than of the start:

- the planner's nominal step duration is T_bar_s (0.7 s, the paper's value for its running over
  ramps, section 9.1) instead of HRP-4's walking 0.9 s, whose timing law gives 0.47 s steps of
  0.47 m at 1 m/s, strides the robot falls from after 4-5 s;
- the command is acceleration-limited above RUN_START_MPS: a step from 0.3 m/s straight to
  1.4 m/s or more makes the first running steps fall, while the same speeds reached in steps
  are run for 10 m;
- the rise starts at RUN_START_MPS = 0.9 m/s, above the walk-to-run threshold (L = v T exceeds
  L_max = 0.35 m from 0.64 m/s with T_bar 0.7 s, from 0.74 m/s with 0.6 s): a command rising
  from 0.3 m/s through the threshold makes gait steps barely longer than L_max with short
  flights, and HRP-4 fell in the first flights (at 5.1-5.2 s at each friction in PyBullet,
  T_bar 0.6 s), while a step to 0.9 m/s starts the running cleanly;
- the MPC's vertical CoM state is pulled to the measured one in flights (the plant's
  flight_com_z_gain, FLIGHT_COM_Z_GAIN = 0.3; orchestrator/plant/mpc_state.py), beside the default
  pull of its vertical velocity on running stances (running_stance_vz_gain 0.6): with the MPC
  open loop the robot lands 70-80 ms late in every stance at 1.6 m/s (its take-off is faster
  upward than the MPC's, its apex higher); with both the landings come within 10-20 ms of the
  plan. Before the heading correction's anchor that made the speed: 0.96 of the command with
  both, 0.87 with neither; since the anchor the robot runs at the command with or without them
  (1.60 m/s at 1.6, tests/test_physics_fast_run.py). `--set plant.flight_com_z_gain=0` sweeps
  without it.

A speed passes when every one of its runs covers DISTANCE_M without a fall (runs are chaotic:
a 1 % friction change can flip one run). The robot may run slower than commanded, so each run
also reports its steady speed: the mean CoM x speed over the last STEADY_WINDOW_S of the run, when
the command is already at the speed. The top speed is the highest commanded speed that passes
with every slower speed of the sweep passing too, reported with the steady speed measured there
(the minimum over the frictions).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DISTANCE_M = 10.0
WALK_S = 2.0            # walking at WALK_MPS before the command rises
WALK_MPS = 0.3
RUN_START_MPS = 0.9     # the command at WALK_S: above the walk-to-run threshold, see above
STEP_S = 0.4            # the command rises every STEP_S, by accel * STEP_S
# Time allowed beyond the command reaching the speed plus DISTANCE_M / v: a robot running 25 %
# slower than commanded (the steady speeds measured in PyBullet are 0.75-0.8 of the command)
# needs DISTANCE_M / (0.75 v) = DISTANCE_M / v + 3.33 m / v, covered by 3.5 s down to 0.95 m/s
# without counting the walk and the ramp (tests check the whole profile).
MARGIN_S = 3.5
STEADY_WINDOW_S = 4.0   # steady speed: mean CoM x speed over the last 4 s of a run
DEFAULT_SPEEDS_MPS = (0.8, 1.0, 1.15, 1.25, 1.4, 1.6, 1.8, 2.0)
DEFAULT_T_BAR_S = 0.7
DEFAULT_ACCEL_MPS2 = 0.25
DEFAULT_FRICTIONS = (0.97, 1.0, 1.03)
FLIGHT_COM_Z_GAIN = 0.3  # plant.flight_com_z_gain of the sweep's scenarios, see above


def command_profile(speed_mps: float, accel_mps2: float = DEFAULT_ACCEL_MPS2) -> list[tuple[float, float]]:
    """(t_s, vx_mps) entries of the piecewise-constant command: WALK_MPS from 0, RUN_START_MPS
    (or the speed, if lower) at WALK_S, then a rise of accel_mps2 * STEP_S every STEP_S up to
    speed_mps (the last rise clipped)."""
    if not speed_mps > 0.0 or not accel_mps2 > 0.0:
        raise ValueError(f"speed and acceleration must be positive, got {speed_mps}, {accel_mps2}")
    entries = [(0.0, min(WALK_MPS, speed_mps))]
    if speed_mps > WALK_MPS:
        entries.append((WALK_S, min(RUN_START_MPS, speed_mps)))
    k = 1
    while entries[-1][1] < speed_mps:
        entries.append((round(WALK_S + k * STEP_S, 9),
                        min(speed_mps, round(RUN_START_MPS + accel_mps2 * k * STEP_S, 9))))
        k += 1
    return entries


def run_duration_s(speed_mps: float, accel_mps2: float = DEFAULT_ACCEL_MPS2) -> float:
    """Time the command reaches the speed + DISTANCE_M / speed + MARGIN_S."""
    return command_profile(speed_mps, accel_mps2)[-1][0] + DISTANCE_M / speed_mps + MARGIN_S


def sweep_scenario_yaml(speed_mps: float, robot: str = "hrp4", t_bar_s: float = DEFAULT_T_BAR_S,
                        accel_mps2: float = DEFAULT_ACCEL_MPS2) -> str:
    """The scenario of one sweep speed: flat ground, walk then run at speed_mps."""
    if not t_bar_s > 0.0:
        raise ValueError(f"T_bar must be positive, got {t_bar_s}")
    command = "".join(f"  - {{t_s: {t:.4g}, vx_mps: {v:.4g}}}\n"
                      for t, v in command_profile(speed_mps, accel_mps2))
    return (f"name: top_speed_{speed_mps:.2f}mps\n"
            f"robot: {robot}\n"
            f"duration_s: {run_duration_s(speed_mps, accel_mps2):.2f}\n"
            "com_height_m: 0.70\n"
            "command:\n" + command +
            "planner:\n"
            f"  T_bar_s: {t_bar_s:g}\n"
            "plant:\n"
            f"  flight_com_z_gain: {FLIGHT_COM_Z_GAIN:g}\n"
            "criteria:\n"
            "  no_fall: true\n"
            f"  min_progress_m: {DISTANCE_M}\n")


def friction_overrides(speed_mps: float, friction: float) -> list[str]:
    """The `--set` overrides of one friction's run: the ground friction and a distinct name."""
    if not friction > 0.0:
        raise ValueError(f"friction must be positive, got {friction}")
    return [f"plant.friction={friction:g}", f"name=top_speed_{speed_mps:.2f}mps_mu{friction:g}"]


def steady_speed_mps(t_s, x_m, window_s: float = STEADY_WINDOW_S) -> float | None:
    """Mean CoM x speed over the last window_s of the samples (x at the end minus x window_s
    before, over the time between); None when the samples span less than window_s."""
    t, x = np.asarray(t_s, dtype=float), np.asarray(x_m, dtype=float)
    if len(t) < 2 or t[-1] - t[0] < window_s - 1e-9:
        return None
    i = int(np.searchsorted(t, t[-1] - window_s - 1e-9))   # first sample in the window
    return float((x[-1] - x[i]) / (t[-1] - t[i]))


def run_steady_speed_mps(run_dir: str | None, ended_early: bool) -> float | None:
    """Steady speed of one run from its log's plant CoM; None when the run ended early (a fall
    or an interruption: it did not reach the window where the command is at the speed) or
    without a readable log."""
    if ended_early or run_dir is None:
        return None
    from ismpc.orchestrator.log.mcap_log import LogError, read_log, series

    try:
        data = read_log(f"{run_dir}/log.mcap", topics=["/plant/state"])
    except LogError:
        return None
    t, x = series(data, "/plant/state", "com_position_m", 0)
    return steady_speed_mps(t, x)


@dataclass(frozen=True)
class SweepResult:
    rows: list[dict]                 # one per speed: speed_mps, passed, runs (one per friction), ...
    top_speed_mps: float | None      # None: the slowest speed already failed
    top_steady_speed_mps: float | None   # the steady speed measured at the top speed (min over runs)


def _run_row(friction: float, summary: dict, steady_mps: float | None) -> dict:
    m = summary.get("metrics", {})
    return {"friction": friction, "passed": bool(summary.get("passed")),
            "progress_m": m.get("progress_m"), "steady_speed_mps": steady_mps,
            "max_speed_mps": m.get("max_speed_mps"), "fell_at_s": m.get("fell_at_s"),
            "flights": m.get("flights"), "flights_airborne": m.get("flights_airborne"),
            "status": summary.get("status"), "reason": summary.get("reason", ""),
            "run_dir": summary.get("run_dir")}


def _lowest(values):
    values = [v for v in values if v is not None]
    return min(values) if values else None


def _sum(values):
    return None if any(v is None for v in values) else sum(values)


def sweep_result(speeds_mps: list[float], frictions: list[float], summaries: list[dict],
                 steady_mps: list[float | None]) -> SweepResult:
    """Rows of the sweep and its top speed. summaries and steady_mps hold one entry per (speed,
    friction), speed-major in the order of speeds_mps and frictions. A speed passes when all its
    runs pass; its steady speed, progress and fall time are the worst over its runs."""
    n = len(frictions)
    if len(summaries) != len(speeds_mps) * n or len(steady_mps) != len(summaries):
        raise ValueError(f"{len(summaries)} summaries and {len(steady_mps)} steady speeds for "
                         f"{len(speeds_mps)} speeds x {n} frictions")
    rows = []
    for i, v in enumerate(speeds_mps):
        runs = [_run_row(mu, s, w) for mu, s, w in
                zip(frictions, summaries[i * n:(i + 1) * n], steady_mps[i * n:(i + 1) * n])]
        passed = all(r["passed"] for r in runs)
        rows.append({"speed_mps": v, "passed": passed, "runs_passed": sum(r["passed"] for r in runs),
                     "runs": runs,
                     "steady_speed_mps": _lowest([r["steady_speed_mps"] for r in runs])
                     if passed else None,
                     "progress_m": _lowest([r["progress_m"] for r in runs]),
                     "fell_at_s": _lowest([r["fell_at_s"] for r in runs]),
                     "flights": _sum([r["flights"] for r in runs]),
                     "flights_airborne": _sum([r["flights_airborne"] for r in runs])})
    rows.sort(key=lambda r: r["speed_mps"])
    top, top_steady = None, None
    for r in rows:
        if not r["passed"]:
            break
        top, top_steady = r["speed_mps"], r["steady_speed_mps"]
    return SweepResult(rows, top, top_steady)


def sweep_json(result: SweepResult) -> dict:
    return {"top_speed_mps": result.top_speed_mps,
            "top_steady_speed_mps": result.top_steady_speed_mps, "rows": result.rows}


def format_sweep(result: SweepResult) -> str:
    head = ("command m/s", "friction", "result", "steady m/s", "progress m", "fell at s", "airborne")
    widths = (11, 8, 6, 10, 10, 9, 9)
    line = lambda cells: "  ".join(f"{c:>{w}s}" for c, w in zip(cells, widths))
    lines = [line(head)]
    for r in result.rows:
        for run in r["runs"]:
            lines.append(line((f"{r['speed_mps']:.2f}", f"{run['friction']:g}",
                               "pass" if run["passed"] else "fail", _num(run["steady_speed_mps"]),
                               _num(run["progress_m"]), _num(run["fell_at_s"]),
                               _flights(run["flights_airborne"], run["flights"]))))
        lines.append(line((f"{r['speed_mps']:.2f}", "all", "PASS" if r["passed"] else "FAIL",
                           _num(r["steady_speed_mps"]), _num(r["progress_m"]), _num(r["fell_at_s"]),
                           _flights(r["flights_airborne"], r["flights"]))))
    top = result.top_speed_mps
    if top is None:
        lines.append(f"top speed over {DISTANCE_M:g} m without a fall: none of the speeds tried")
    else:
        lines.append(f"top speed over {DISTANCE_M:g} m without a fall at every friction: "
                     f"{top:.2f} m/s commanded, {_num(result.top_steady_speed_mps)} m/s measured "
                     f"(steady speed over the last {STEADY_WINDOW_S:g} s, lowest of the runs)")
    return "\n".join(lines)


def _num(v) -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.2f}"


def _flights(airborne, flights) -> str:
    return "-" if flights is None else f"{'-' if airborne is None else airborne}/{flights}"

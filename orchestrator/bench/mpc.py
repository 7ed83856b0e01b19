"""MPC tick benchmark: IsMpc.step over a running plan, closed on the VH-IP point mass.

"proxqp" is the C++ core (ismpc._native.mpc, as in mpc.fmu); "proxqp-python" the same solver in
the MPC's Python implementation, the core before the port, measured beside it; every other
solver runs in the Python implementation through qpsolvers.

For each robot and QP solver the loop is the paper's own (the plant integrates
the model exactly with the MPC's first inputs, ismpc.fmus.mpc.VhipPlant); the
wall time of each step() (sampling the plan, building and solving QP-z and
QP-xy, the prediction) is taken with time.perf_counter around the call. The
first warm-up ticks are not measured. Every solver solves the same QPs, so
its CoM trajectory is compared with the default solver's (proxqp): the
"max_com_diff_m" column is the largest difference over every tick.
"""
from __future__ import annotations

import gc
import warnings
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.mpc import IsMpc
from ismpc.fmus.mpc.timeline import PHASE_NAMES

from ismpc.orchestrator.bench.case import RunningCase, delta_ratios, running_case, time_stats, timed_step

DEFAULT_SOLVER = "proxqp"
REFERENCE_SOLVER = "proxqp"
# the default solver in the MPC's Python implementation: the core before its C++ port, measured
# beside it in the same run
PYTHON_DEFAULT = "proxqp-python"


class _PythonIsMpc(IsMpc):
    use_native_core = False


def available_solvers() -> list[str]:
    """"proxqp" (the C++ core: exact active sets, then its kept ProxQP workspace) first, the same
    in the Python implementation ("proxqp-python"), then every other solver that qpsolvers finds
    installed (the Python implementation), sorted."""
    import qpsolvers

    return [DEFAULT_SOLVER, PYTHON_DEFAULT] + sorted(s for s in qpsolvers.available_solvers
                                                     if s != DEFAULT_SOLVER)


@dataclass(frozen=True)
class MpcLoop:
    """Per-tick records of one closed-loop run (arrays over every tick, warm-up included)."""

    wall_ms: np.ndarray       # perf_counter around IsMpc.step
    cpu_ms: np.ndarray        # process CPU time (process_time) around it: wall less preemption
    qp_z_ms: np.ndarray       # MpcOutput.qp_z_ms
    qp_xy_ms: np.ndarray      # MpcOutput.qp_xy_ms
    core_tick_ms: np.ndarray  # MpcOutput.tick_ms (the MPC's own clock, inside step)
    com_m: np.ndarray         # (N, 3) CoM after each tick
    phase: list[str]
    fallbacks: int            # QP-xy fallbacks over every tick of the run
    xy_status: list[str]      # MpcOutput.qp_xy_status per tick


def run_mpc_loop(case: RunningCase, solver: str) -> MpcLoop:
    """case.total_ticks ticks of IsMpc (with `solver`) driving the point mass over case.plan."""
    with warnings.catch_warnings():
        # qpsolvers advises sparse matrices for sparse solvers (clarabel): the MPC's QPs are
        # dense by design, and the advice on every run says nothing about the benchmark
        warnings.filterwarnings("ignore", message=".*to scipy.sparse.csc_matrix.*")
        return _run_mpc_loop(case, solver)


def _run_mpc_loop(case: RunningCase, solver: str) -> MpcLoop:
    cls = _PythonIsMpc if solver == PYTHON_DEFAULT else IsMpc
    params = case.params.with_overrides({"solver": DEFAULT_SOLVER if solver == PYTHON_DEFAULT else solver})
    mpc, plant, plan = cls(params), case.plant(), case.plan
    n, delta_s = case.total_ticks, params.delta_s
    wall, cpu, qz, qxy, core = (np.empty(n) for _ in range(5))
    com = np.empty((n, 3))
    phase: list[str] = []
    xy_status: list[str] = []
    gc.collect()
    for k in range(n):
        out, wall[k], cpu[k] = timed_step(mpc, k * delta_s, plant.state(), plan)
        plant.apply(out)
        qz[k], qxy[k], core[k] = out.qp_z_ms, out.qp_xy_ms, out.tick_ms
        com[k] = out.com_position_m
        phase.append(out.phase)
        xy_status.append(out.qp_xy_status)
    return MpcLoop(wall, cpu, qz, qxy, core, com, phase, mpc.state.fallbacks, xy_status)


def mpc_row(case: RunningCase, solver: str, loop: MpcLoop, reference: MpcLoop | None) -> dict:
    """The benchmark row of one run: timings over the measured ticks, agreement with reference."""
    m = slice(case.warmup_ticks, case.total_ticks)
    row: dict = {"robot": case.robot, "solver": solver, "ticks": case.measured_ticks}
    row.update(time_stats("", loop.wall_ms[m]))
    row.update({
        "cpu_median_ms": round(float(np.median(loop.cpu_ms[m])), 6),
        "cpu_p95_ms": round(float(np.percentile(loop.cpu_ms[m], 95)), 6),
        "qp_z_median_ms": round(float(np.median(loop.qp_z_ms[m])), 6),
        "qp_xy_median_ms": round(float(np.median(loop.qp_xy_ms[m])), 6),
        # sampling the plan, building both QPs, the prediction: the tick less the two solves
        "build_median_ms": round(float(np.median(loop.core_tick_ms[m] - loop.qp_z_ms[m]
                                                 - loop.qp_xy_ms[m])), 6),
        "fallbacks": int(loop.fallbacks),
        # default path: ticks whose QP-xy the active-set solver left to ProxQP
        "xy_proxqp_ticks": (sum("PROXQP" in st for st in loop.xy_status[m])
                            if solver in (DEFAULT_SOLVER, PYTHON_DEFAULT) else None),
        "delta_ms": case.delta_ms,
    })
    row.update(delta_ratios(row, case.delta_ms))
    row["over_delta_ticks"] = int(np.sum(loop.wall_ms[m] > case.delta_ms))   # missed deadlines
    if reference is not None:
        diff = np.max(np.abs(loop.com_m - reference.com_m), axis=1)
        row["max_com_diff_m"] = float(diff.max())        # vs proxqp, over every tick
        row["final_com_diff_m"] = float(diff[-1])
    else:
        row["max_com_diff_m"] = row["final_com_diff_m"] = None
    measured_phases = loop.phase[m]
    row.update({
        "warmup_ticks": case.warmup_ticks,
        "speed_mps": case.speed_mps,
        "phase_ticks": {name: measured_phases.count(name) for name in PHASE_NAMES},
        "com_advance_m": round(float(loop.com_m[-1, 0] - loop.com_m[case.warmup_ticks, 0]), 6),
    })
    return row


def check_solvers(solvers: Sequence[str]) -> list[str]:
    """The solver names, checked against the installed ones (ConfigError listing them)."""
    valid = available_solvers()
    unknown = [s for s in solvers if s not in valid]
    if unknown:
        raise ConfigError(f"QP solver(s) {unknown} not installed; available: {', '.join(valid)} "
                          f"(more through pip install qpsolvers[<name>])")
    return list(dict.fromkeys(solvers))


def bench_mpc(robots: Sequence[str] = ("hrp4", "op3"), solvers: Sequence[str] | None = None,
              ticks: int = 500, warmup_ticks: int | None = None,
              progress: Callable[[str], None] | None = None) -> list[dict]:
    """One row per (robot, solver): MPC tick wall time over `ticks` measured ticks of a running
    plan (ms: median_ms, p95_ms, ...), the QP-z / QP-xy split, fallbacks, and max_com_diff_m
    against proxqp (a proxqp reference run is made, unmeasured, when proxqp is not listed).
    solvers None: available_solvers(). warmup_ticks None: up to the first running step."""
    solvers = check_solvers(available_solvers() if solvers is None else solvers)
    rows = []
    for robot in robots:
        case = running_case(robot, ticks, warmup_ticks)
        loops: dict[str, MpcLoop] = {}
        order = [REFERENCE_SOLVER] + [s for s in solvers if s != REFERENCE_SOLVER]
        for solver in order:
            if progress is not None:
                progress(f"mpc {robot} {solver}: {case.total_ticks} ticks")
            loops[solver] = run_mpc_loop(case, solver)
        for solver in solvers:
            rows.append(mpc_row(case, solver, loops[solver], loops[REFERENCE_SOLVER]))
    return rows

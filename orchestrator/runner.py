"""One scenario run: controllers against a plant, logged to MCAP, judged by the criteria.

Every run leaves runs/<name>/summary.json and a valid runs/<name>/log.mcap, also when it fails
or is interrupted (SIGINT/SIGTERM): the summary then says why.
"""
from __future__ import annotations

import contextlib
import math
import signal
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ismpc.fmus.common.errors import IsmpcError
from ismpc.orchestrator.blas_threads import single_blas_thread
from ismpc.fmus.mpc import ComState
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.config import resolve
from ismpc.orchestrator.scenario.criteria import RunRecord, evaluate_criteria, record_metrics
from ismpc.orchestrator.plant.mpc_state import WalkingTicks, controller_measurement, is_running_stance, mpc_com_state
from ismpc.orchestrator.log.foxglove import FoxgloveMirror
from ismpc.orchestrator.log.mcap_log import McapLog
from ismpc.orchestrator.log.topics import PHYSICS_TOPIC_SCHEMAS, footstep_payload, terrain_payload
from ismpc.orchestrator.plant.adapters import make_plant
from ismpc.orchestrator.plant.world import terrain_boxes
from ismpc.orchestrator.quiet import native_stdout_to_stderr
from ismpc.orchestrator.scenario.types import Scenario
from ismpc.orchestrator.summary import build_summary, write_summary


@dataclass
class RunResult:
    summary: dict
    run_dir: Path

    @property
    def passed(self) -> bool:
        return bool(self.summary["passed"])


@contextlib.contextmanager
def _stop_requests():
    """SIGINT/SIGTERM during the loop only set a flag, checked once per tick, so that a stop
    never lands inside an FMU call and the run ends
    as "interrupted" with its log and summary."""
    requested: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield requested
        return
    previous = {sig: signal.signal(sig, lambda signum, frame: requested.append(signum))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield requested
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _mpc_payload(out, tick_ms: float) -> dict:
    nxt = {int(i): r for i, r in zip(out.footstep_indices, out.footsteps_m)}.get(out.next_footstep_index)
    return {
        "com_position_m": out.com_position_m, "com_velocity_mps": out.com_velocity_mps,
        "com_acceleration_mps2": out.com_acceleration_mps2, "zmp_m": out.zmp_m,
        "f_z_N": out.f_z_N, "lambda_1ps2": out.lambda_1ps2, "com_height_ref_m": out.com_height_ref_m,
        "phase": out.phase, "support_side": out.support_side, "phase_time_left_s": out.phase_time_left_s,
        "next_footstep_m": nxt[:3] if nxt is not None else None,
        "next_footstep_yaw_rad": float(nxt[3]) if nxt is not None else None,
        "qp_z_status": out.qp_z_status, "qp_xy_status": out.qp_xy_status,
        "fallback": bool(out.fallback), "fallback_kind": out.fallback, "tick_ms": tick_ms,
        "next_footstep_index": out.next_footstep_index,
    }


def _plan_payload(chain, t_s: float) -> dict:
    pl = chain.planner
    cmd = pl.commands.at(t_s) if pl.commands else None
    steps = [f for f in chain.plan.footsteps if f.end_s >= t_s - 1e-9][:12]
    return {"footsteps": [footstep_payload(f) for f in steps],
            "commanded_vx_mps": cmd.vx_mps if cmd else None,
            "commanded_vy_mps": cmd.vy_mps if cmd else None,
            "commanded_yaw_rate_radps": cmd.yaw_rate_radps if cmd else None}


def _plant_payload(ps) -> dict:
    return {"com_position_m": ps.com_position_m, "com_velocity_mps": ps.com_velocity_mps,
            "base_position_m": ps.base_position_m if ps.base_position_m is not None else [None] * 3,
            "base_orientation_quat_xyzw": ps.base_orientation_quat_xyzw
            if ps.base_orientation_quat_xyzw is not None else [None] * 4,
            "left_force_N": ps.left_force_N, "right_force_N": ps.right_force_N,
            "zmp_measured_m": ps.zmp_m if ps.zmp_m is not None and np.all(np.isfinite(ps.zmp_m)) else None,
            "joint_positions_rad": ps.joint_positions_rad or {}}


def _estimator_payload(est, ps) -> dict:
    """The state estimate the controllers read, and its error against the ground truth ps of the
    same tick (with a sensor delay, the estimate is of an earlier instant)."""
    finite = lambda v: [float(x) for x in v] if np.all(np.isfinite(v)) else None
    zmp_error = (np.asarray(est.zmp_m) - ps.zmp_m if ps.zmp_m is not None else np.full(3, np.nan))
    return {"estimate_t_s": est.t_s, "com_position_m": est.com_position_m, "com_velocity_mps": est.com_velocity_mps,
            "com_error_m": est.com_position_m - ps.com_position_m,
            "com_velocity_error_mps": est.com_velocity_mps - ps.com_velocity_mps,
            "com_error_norm_m": float(np.linalg.norm(est.com_position_m - ps.com_position_m)),
            "kinematic_com_m": finite(est.kinematic_com_m), "zmp_m": finite(est.zmp_m),
            "zmp_error_m": finite(zmp_error), "base_position_m": finite(est.base_position_m),
            "base_error_m": finite(est.base_position_m - ps.base_position_m),
            "left_contact": bool(est.left_contact), "right_contact": bool(est.right_contact),
            "stance": list(est.stance)}


def _foxglove_mirror(cfg, plant) -> FoxgloveMirror:
    """The Foxglove 3D panel's channels of a run (log/foxglove.py); with the robot's URDF and link
    transforms when the plant has links (PyBullet)."""
    frames = getattr(plant, "link_frames", None)
    urdf = Path(cfg.robot.urdf_path).read_text() if frames is not None else None
    return FoxgloveMirror(urdf, frames, terrain_boxes(cfg.scenario.terrain),
                          (cfg.robot.foot_length_m, cfg.robot.foot_width_m))


def _note_terrain_stop(log, t_s: float, stop, seen: list[dict]) -> None:
    """Log a terrain stop of the planner once (an event), and keep it for the summary."""
    if stop is None:
        return
    # the same stop comes back at each replan, for either foot: one entry per kind and place
    if any(s["kind"] == stop.kind and abs(s["x_m"] - stop.x_m) < 0.1 for s in seen):
        return
    entry = {"t_s": t_s, "kind": stop.kind, "x_m": stop.x_m, "y_m": stop.y_m,
             "value": None if math.isnan(stop.value) else stop.value,
             "limit": None if math.isnan(stop.limit) else stop.limit, "message": stop.message()}
    seen.append(entry)
    log.write("/events", t_s, {"kind": "terrain_stop", "detail": entry["message"], "data": entry})


def make_chain(cfg, controllers: str, plant: str = "model"):
    """The controller chain: the cores in-process, or their FMUs through FMPy (with the
    kinematics FMU for the physics plant only)."""
    if controllers == "fmu":
        from ismpc.orchestrator.cosim.fmu_chain import FmuChain

        return FmuChain(cfg, kinematics=(plant == "pybullet"))
    return InProcessChain(cfg)


def run_scenario(scenario: Scenario, runs_dir: str | Path = "runs", plant: str = "pybullet",
                 gui: bool | None = None, on_progress=None, controllers: str = "inprocess") -> RunResult:
    """Run one scenario; always writes summary.json and log.mcap under runs_dir/<name>.
    The controllers' matrices are small: the run uses one BLAS thread (see blas_threads)."""
    with single_blas_thread():
        return _run_scenario(scenario, runs_dir, plant, gui, on_progress, controllers)


def _run_scenario(scenario: Scenario, runs_dir: str | Path, plant: str, gui: bool | None,
                  on_progress, controllers: str) -> RunResult:
    run_dir = Path(runs_dir) / scenario.name
    run_dir.mkdir(parents=True, exist_ok=True)
    log_path = run_dir / "log.mcap"
    wall0 = time.perf_counter()
    ts, coms, zrefs, vxs, overhang, phases, soles = [], [], [], [], [], [], []
    fell_at, fall_reason, status, reason = None, None, "completed", ""
    terrain_stops: list[dict] = []
    plant_metrics: dict = {}
    tick_ms: list[float] = []
    chain = None
    with McapLog(log_path) as log:
        try:
            cfg = resolve(scenario, gui)
            with native_stdout_to_stderr():   # PyBullet and the FMUs print at start-up
                chain = make_chain(cfg, controllers, plant)
                try:
                    # the FMU chain brings the physics plant its estimator (estimator.fmu)
                    given = {} if chain.estimator is None else {"estimator": chain.estimator}
                    the_plant = make_plant(plant, cfg, chain.plan, **given)
                except BaseException:
                    chain.close()
                    raise
            delta = cfg.mpc.delta_s
            log.observe(_foxglove_mirror(cfg, the_plant))
            if getattr(the_plant, "estimate", None) is not None:
                log.register_topic("/estimator/state", PHYSICS_TOPIC_SCHEMAS["/estimator/state"])
            log.write("/run/info", 0.0, {"robot": scenario.robot, "name": scenario.name, "plant": plant,
                                         "foot_length_m": cfg.robot.foot_length_m,
                                         "foot_width_m": cfg.robot.foot_width_m,
                                         "f_min_N": cfg.mpc.f_min_N, "delta_s": delta,
                                         "terrain": terrain_payload(cfg.scenario.terrain)})
            log.write("/planner/plan", 0.0, _plan_payload(chain, 0.0))
            pushes = sorted(cfg.plant.shifted_pushes(scenario.pushes), key=lambda p: p.t_s)
            pred = None
            phase = None
            running_stance = False
            walking_ticks = WalkingTicks(cfg.mpc.preview_horizon_s)   # no running step near
            n_ticks = int(round(scenario.duration_s / delta))
            try:
                with _stop_requests() as stop:
                    for k in range(n_ticks):
                        if stop:
                            name = signal.Signals(stop[0]).name
                            status, reason = "interrupted", f"interrupted by {name} at t = {k * delta:.2f} s"
                            log.write("/events", k * delta, {"kind": "error", "detail": reason})
                            break
                        t = round(k * delta, 9)
                        while pushes and pushes[0].t_s <= t + 1e-9:
                            p = pushes.pop(0)
                            the_plant.push(p.force_N, p.duration_s)
                            log.write("/events", t, {"kind": "push", "detail": f"{list(p.force_N)} N for {p.duration_s} s",
                                                     "data": {"force_N": list(p.force_N), "duration_s": p.duration_s}})
                        ps = the_plant.state()   # after the pushes: a point-mass push acts at once
                        if the_plant.kind == "model" or pred is None:
                            com = ComState(ps.com_position_m, ps.com_velocity_mps)
                        else:   # the MPC integrates its own model, pulled toward the measurement
                            walking = walking_ticks.walking(chain.plan, t)
                            com = mpc_com_state(pred, controller_measurement(the_plant, ps), cfg.plant,
                                                phase == "flight", running_stance, walking)
                        t0 = time.perf_counter()
                        out, replanned = chain.tick(t, com)
                        _note_terrain_stop(log, t, chain.terrain_stop, terrain_stops)
                        tick_ms.append((time.perf_counter() - t0) * 1e3)
                        log.write("/mpc/output", t, _mpc_payload(out, tick_ms[-1]))
                        if replanned:
                            log.write("/planner/plan", t, _plan_payload(chain, t))
                        if out.fallback:
                            log.write("/events", t, {"kind": "qp_fallback", "detail": f"{out.fallback}: {out.qp_xy_status}"})
                        if out.phase != phase:
                            log.write("/events", t, {"kind": "phase_change", "detail": out.phase})
                            phase = out.phase
                        the_plant.step(out, chain)
                        pred = (out.com_position_m, out.com_velocity_mps)
                        running_stance = is_running_stance(out, chain.plan)
                        ps = the_plant.state()
                        log.write("/plant/state", the_plant.t_s, _plant_payload(ps))
                        if getattr(the_plant, "estimate", None) is not None:
                            log.write("/estimator/state", the_plant.t_s, _estimator_payload(the_plant.estimate, ps))
                        if the_plant.joint_targets is not None:
                            e = getattr(getattr(the_plant, "kin_out", None), "errors", None)
                            log.write("/kinematics/command", the_plant.t_s, {
                                "joint_targets_rad": dict(the_plant.joint_targets),
                                "com_error_m": float(np.linalg.norm(e.com_m)) if hasattr(e, "com_m") else None,
                                "foot_error_m": None})
                        ts.append(the_plant.t_s)
                        coms.append(np.array(ps.com_position_m))
                        zrefs.append(out.com_height_ref_m)
                        vxs.append(chain.planner.commanded_vx_mps(t))
                        overhang.append(bool(ps.overhang_contact))
                        phases.append(out.phase)
                        soles.append(ps.sole_contact)
                        if on_progress is not None and k % 50 == 0:
                            on_progress(the_plant.t_s, scenario.duration_s)
                        if ps.fallen:
                            fell_at, fall_reason = the_plant.t_s, ps.fall_reason
                            log.write("/events", the_plant.t_s, {"kind": "fall", "detail": ps.fall_reason})
                            status, reason = "fell", ps.fall_reason
                            break
            finally:
                plant_metrics.update(getattr(the_plant, "metrics", dict)())
                try:
                    the_plant.close()
                finally:
                    chain.close()
        except KeyboardInterrupt as exc:
            status, reason = "interrupted", f"interrupted by {type(exc).__name__}"
            log.write("/events", ts[-1] if ts else 0.0, {"kind": "error", "detail": reason})
        except IsmpcError as exc:
            status, reason = "error", str(exc)
            log.write("/events", ts[-1] if ts else 0.0, {"kind": "error", "detail": reason})
        log.write("/events", ts[-1] if ts else 0.0, {"kind": "run_end", "detail": status})
    wall = time.perf_counter() - wall0
    record = RunRecord(np.array(ts, float), np.array(coms, float).reshape(-1, 3), np.array(zrefs, float),
                       np.array(vxs, float), fell_at, fall_reason, np.array(overhang, bool),
                       np.array(phases, dtype=object).reshape(-1),
                       None if None in soles else np.array(soles, bool).reshape(-1))
    results = evaluate_criteria(scenario.criteria, record) if len(ts) else {}
    metrics = record_metrics(record) if len(ts) else {"sim_time_s": 0.0}
    metrics.update(plant_metrics)
    metrics.update({"wall_time_s": wall,
                    "real_time_factor": (metrics.get("sim_time_s") or 0.0) / wall if wall > 0 else None,
                    "mpc_tick_ms_median": float(np.median(tick_ms)) if tick_ms else None,
                    "qp_failures": chain.mpc.state.fallbacks if chain is not None else None,
                    "replans": chain.planner.replans if chain is not None else None})
    summary = build_summary(scenario.name, results, metrics)
    if status in ("interrupted", "error") or not len(ts):
        summary["passed"] = False
    summary["status"] = status
    summary["reason"] = reason
    summary["plant"] = plant
    summary["controllers"] = controllers
    summary["terrain_stops"] = terrain_stops
    if terrain_stops and not reason:
        reason = terrain_stops[0]["message"]
        summary["reason"] = reason
    write_summary(run_dir, summary)
    return RunResult(summary, run_dir)

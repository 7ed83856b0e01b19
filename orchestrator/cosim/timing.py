"""Wall time per communication step of the controller chain: FmuChain against InProcessChain.

Both chains run the same closed loop on the VH-IP point mass (the MPC's own
model) for the same scenario; a step is FmuChain.tick (planner and MPC FMUs:
setting inputs, fmi2DoStep, getting outputs) or InProcessChain.tick (the cores).
With kinematics, each step also computes the joint targets: kinematics.fmu
through FmuChain.joint_targets, or KinematicController.step in-process. The
rows give the MPC core's own tick time (MpcOutput.tick_ms, for the FMU its
tick_ms output) and the rest of the step outside it: the planner and, for the
FMUs, the FMI calls and the host-side wiring.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ismpc.fmus.kinematics import PhaseInfo
from ismpc.fmus.kinematics.swing import FootPose
from ismpc.fmus.mpc import VhipPlant
from ismpc.orchestrator.cosim.inprocess_chain import InProcessChain
from ismpc.orchestrator.config import RunConfig
from ismpc.orchestrator.cosim.fmu_chain import FmuChain


def _stats(prefix: str, ms: np.ndarray) -> dict[str, float]:
    return {f"{prefix}median_ms": round(float(np.median(ms)), 4),
            f"{prefix}p95_ms": round(float(np.percentile(ms, 95)), 4),
            f"{prefix}mean_ms": round(float(np.mean(ms)), 4)}


def _loop(chain, cfg: RunConfig, ticks: int, joints) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    f0 = chain.plan.footsteps[0]
    plant = VhipPlant(np.array([f0.x_m, f0.y_m, f0.z_m + f0.com_height_m]), np.zeros(3), cfg.mpc.mass_kg)
    step_ms, inner_ms, joint_ms = np.empty(ticks), np.empty(ticks), np.zeros(ticks)
    for k in range(ticks):
        t = round(k * cfg.mpc.delta_s, 9)
        t0 = time.perf_counter()
        out, _ = chain.tick(t, plant.state())
        t1 = time.perf_counter()
        if joints is not None:
            joints(t, out)
        joint_ms[k] = (time.perf_counter() - t1) * 1e3
        step_ms[k], inner_ms[k] = (t1 - t0) * 1e3, out.tick_ms
        plant.apply(out)
    return step_ms, inner_ms, joint_ms


def chain_step_times(cfg: RunConfig, seconds: float = 6.0, kinematics: bool = True,
                     fmu_dir: str | Path | None = None, warmup_ticks: int = 20) -> list[dict]:
    """Two rows, kind "in_process" and "fmu": step (planner + MPC) and joint-target times in ms."""
    ticks = int(round(seconds / cfg.mpc.delta_s))
    m = slice(min(warmup_ticks, ticks - 1), ticks)
    rows = []
    inproc = InProcessChain(cfg)
    ctrl = None
    if kinematics:   # the controller the kinematics FMU builds, reset where the FMU resets it
        from ismpc.fmus.fmi.kinematics_io import make_controller, start_com, start_soles
        from ismpc.orchestrator.cosim.params import kinematics_parameters

        params = kinematics_parameters(cfg, inproc.plan)
        ctrl = make_controller(params)
        ctrl.reset(*start_soles(ctrl, params), com_position_m=start_com(params))

    def core_joints(t, out):
        j = min(out.next_footstep_index, len(inproc.plan.footsteps) - 1)
        row = dict(zip(out.footstep_indices, out.footsteps_m)).get(j)
        nxt = None if row is None else FootPose(*row, inproc.plan.footsteps[j].slope_rad)
        ctrl.step(t + cfg.mpc.delta_s, out.com_position_m, out.com_velocity_mps, inproc.plan, nxt,
                  PhaseInfo(out.phase, out.support_side if out.support_side != "none" else "both",
                            out.phase_time_left_s))

    step, inner, joint = _loop(inproc, cfg, ticks, core_joints if kinematics else None)
    rows.append({"kind": "in_process", "ticks": ticks - m.start, **_stats("step_", step[m]),
                 **_stats("mpc_tick_", inner[m]), **(_stats("joints_", joint[m]) if kinematics else {}),
                 "outside_mpc_tick_median_ms": round(float(np.median(step[m] - inner[m])), 4)})
    with FmuChain(cfg, fmu_dir, kinematics=kinematics) as chain:
        step, inner, joint = _loop(chain, cfg, ticks, chain.joint_targets if kinematics else None)
    row = {"kind": "fmu", "ticks": ticks - m.start, **_stats("step_", step[m]),
           **_stats("mpc_tick_", inner[m]),
           **(_stats("joints_", joint[m]) if kinematics else {})}
    row["outside_mpc_tick_median_ms"] = round(float(np.median(step[m] - inner[m])), 4)
    rows.append(row)
    return rows

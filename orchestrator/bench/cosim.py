"""Co-simulation cost: one communication step of mpc.fmu through FMPy against IsMpc in-process.

Both sides run the same closed loop over the same running plan: at each tick
the planner's window of the plan (ismpc.fmus.planner.window over the MPC's
preview horizon) and the point mass's CoM go in, the predicted CoM comes back
and becomes the point mass's state. In-process, the time is that of
IsMpc.step. Through the FMU, it is what a master pays per communication step:
setting every input (the CoM and the whole plan window, as a master sets every
connected input), fmi2DoStep, and getting every output. The FMU reports its
own tick time too (output tick_ms), so the FMI overhead shows.
"""
from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ismpc.orchestrator.cosim.slave import CosimError
from ismpc.fmus.fmi.plan_codec import encode_plan, plan_variables
from ismpc.fmus.mpc import ComState, IsMpc
from ismpc.fmus.planner import window

from ismpc.orchestrator.bench.case import RunningCase, delta_ratios, running_case, time_stats, timed_step

_COM_OUT = ("com_ref_x_m", "com_ref_y_m", "com_ref_z_m",
            "com_ref_vx_mps", "com_ref_vy_mps", "com_ref_vz_mps")
_COM_IN = ("com_x_m", "com_y_m", "com_z_m", "com_vx_mps", "com_vy_mps", "com_vz_mps")
_TYPES = ("Real", "Integer", "Boolean")


class FmuSlave:
    """One co-simulation FMU instance through FMPy's FMI 2.0 API, variables set and got by name
    in one call per type; the FMU's log messages are kept (and not printed)."""

    def __init__(self, fmu_path: Path, parameters: Mapping[str, Any], instance: str = "bench") -> None:
        from fmpy import calloc, extract, free, read_model_description
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE,
                               fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                               fmi2CallbackLoggerTYPE)

        self.name = Path(fmu_path).name
        md = read_model_description(str(fmu_path))
        self.vars = {v.name: v for v in md.modelVariables}
        self.messages: list[str] = []

        def logger(env, name, status, category, message):
            self.messages.append(message.decode("utf-8", "replace"))

        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(logger)     # kept alive as long as the instance
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._dir = extract(str(fmu_path))
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self._dir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance)
        self._call("fmi2Instantiate", self.slave.instantiate, callbacks=self._callbacks,
                   loggingOn=True)
        self._call("fmi2SetupExperiment", self.slave.setupExperiment, startTime=0.0)
        self._call("fmi2EnterInitializationMode", self.slave.enterInitializationMode)
        strings = {k: v for k, v in parameters.items() if self.vars[k].type == "String"}
        if strings:
            self.slave.setString([self.vars[k].valueReference for k in strings], list(strings.values()))
        self.set_values({k: v for k, v in parameters.items() if k not in strings})

    def _call(self, what: str, fn, *args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except Exception as exc:
            raise CosimError(f"{self.name}: {what} failed ({exc}); FMU log: "
                             f"{' | '.join(self.messages[-3:]) or 'empty'}") from exc

    def refs(self, names) -> dict[str, list]:
        """FMI type -> [value references, names] of `names` (Real, Integer, Boolean)."""
        out: dict[str, list] = {t: [[], []] for t in _TYPES}
        for n in names:
            v = self.vars[n]
            out[v.type][0].append(v.valueReference)
            out[v.type][1].append(n)
        return out

    def set_values(self, values: Mapping[str, Any]) -> None:
        refs = self.refs(values)
        setters = {"Real": self.slave.setReal, "Integer": self.slave.setInteger,
                   "Boolean": self.slave.setBoolean}
        for typ, (vrs, names) in refs.items():
            if vrs:
                setters[typ](vrs, [values[n] for n in names])

    def initialise(self) -> None:
        self._call("fmi2ExitInitializationMode", self.slave.exitInitializationMode)

    def step(self, t_s: float, h_s: float) -> None:
        self._call(f"fmi2DoStep at t = {t_s:.6f} s", self.slave.doStep,
                   currentCommunicationPoint=t_s, communicationStepSize=h_s)

    def close(self) -> None:
        try:
            self.slave.terminate()
            self.slave.freeInstance()
        finally:
            shutil.rmtree(self._dir, ignore_errors=True)


def _windows(case: RunningCase) -> list:
    horizon_s = case.params.P * case.params.delta_s
    return [window(case.plan, k * case.params.delta_s, horizon_s) for k in range(case.total_ticks)]


def run_in_process(case: RunningCase, solver: str = "proxqp"):
    """Wall and process CPU time (ms) of IsMpc.step per tick, and the CoM after each tick (N, 3)."""
    mpc = IsMpc(case.params.with_overrides({"solver": solver}))
    plant, delta_s = case.plant(), case.params.delta_s
    wall, cpu = np.empty(case.total_ticks), np.empty(case.total_ticks)
    com = np.empty((case.total_ticks, 3))
    for k, plan in enumerate(_windows(case)):
        out, wall[k], cpu[k] = timed_step(mpc, k * delta_s, plant.state(), plan)
        plant.apply(out)
        com[k] = out.com_position_m
    return wall, cpu, com


def run_fmu(case: RunningCase, fmu_path: Path, solver: str = "proxqp"):
    """Wall and process CPU time (ms) per communication step through the FMU (set inputs,
    fmi2DoStep, get outputs), the FMU's own tick_ms output, and the CoM after each step (N, 3)."""
    delta_s = case.params.delta_s
    fmu = FmuSlave(fmu_path, {"robot": case.robot, "solver": solver, "delta_s": delta_s})
    try:
        plant = case.plant()
        fmu.set_values({"use_measured_state": True, **_com_inputs(plant.state())})
        fmu.initialise()
        in_names = [v.name for v in plan_variables("input")] + list(_COM_IN)
        in_refs = fmu.refs(in_names + ["use_measured_state"])
        out_names = [n for n, v in fmu.vars.items() if v.causality == "output" and v.type in _TYPES]
        out_refs = fmu.refs(out_names)
        com_idx = [out_refs["Real"][1].index(n) for n in _COM_OUT]
        tick_idx = out_refs["Real"][1].index("tick_ms")
        s = fmu.slave
        setters = {"Real": s.setReal, "Integer": s.setInteger, "Boolean": s.setBoolean}
        getters = {"Real": s.getReal, "Integer": s.getInteger, "Boolean": s.getBoolean}
        wall, cpu, inner = (np.empty(case.total_ticks) for _ in range(3))
        com = np.empty((case.total_ticks, 3))
        for k, plan in enumerate(_windows(case)):
            values = {**encode_plan(plan), **_com_inputs(plant.state()), "use_measured_state": True}
            columns = {t: [values[n] for n in in_refs[t][1]] for t in _TYPES}   # host-side data
            c0, t0 = time.process_time(), time.perf_counter()
            for typ, (vrs, _) in in_refs.items():
                setters[typ](vrs, columns[typ])
            fmu.step(k * delta_s, delta_s)
            got = {typ: getters[typ](vrs) for typ, (vrs, _) in out_refs.items() if vrs}
            wall[k] = (time.perf_counter() - t0) * 1e3
            cpu[k] = (time.process_time() - c0) * 1e3
            c = [got["Real"][i] for i in com_idx]
            plant.position_m, plant.velocity_mps = np.array(c[:3]), np.array(c[3:])
            com[k], inner[k] = c[:3], got["Real"][tick_idx]
    finally:
        fmu.close()
    return wall, cpu, inner, com


def _com_inputs(state: ComState) -> dict[str, float]:
    v = [*state.position_m, *state.velocity_mps]
    return {name: float(x) for name, x in zip(_COM_IN, v)}


def bench_fmu_step(robot: str = "hrp4", ticks: int = 300, warmup_ticks: int | None = None,
                   fmu_path: Path | None = None, solver: str = "proxqp") -> list[dict]:
    """Two rows for the "cosim" section: kind "in_process" (IsMpc.step) and kind "fmu_step"
    (one communication step of mpc.fmu through FMPy), same closed loop, same plan windows.

    fmu_path None: mpc.fmu is built into a temporary folder (ismpc.fmus.fmi.build.build_fmu).
    The fmu_step row adds the FMU's own tick time, the overhead over in-process, and
    max_com_diff_m between the two CoM trajectories (the FMU carries the same core)."""
    case = running_case(robot, ticks, warmup_ticks)
    tmp = None
    if fmu_path is None:
        from ismpc.fmus.fmi.build import build_fmu

        tmp = tempfile.mkdtemp(prefix="ismpc_bench_fmu_")
        fmu_path = build_fmu("mpc", Path(tmp))
    try:
        core_wall, core_cpu, core_com = run_in_process(case, solver)
        fmu_wall, fmu_cpu, fmu_inner, fmu_com = run_fmu(case, Path(fmu_path), solver)
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    m = slice(case.warmup_ticks, case.total_ticks)
    common = {"robot": robot, "solver": solver, "ticks": case.measured_ticks,
              "delta_ms": case.delta_ms, "warmup_ticks": case.warmup_ticks}
    core = {**common, "kind": "in_process", **time_stats("", core_wall[m]),
            "cpu_median_ms": round(float(np.median(core_cpu[m])), 6)}
    fmu = {**common, "kind": "fmu_step", **time_stats("", fmu_wall[m]),
           "cpu_median_ms": round(float(np.median(fmu_cpu[m])), 6),
           "fmu_tick_median_ms": round(float(np.median(fmu_inner[m])), 6)}
    fmu["overhead_median_ms"] = round(fmu["median_ms"] - core["median_ms"], 6)
    fmu["fmi_overhead_median_ms"] = round(float(np.median(fmu_wall[m] - fmu_inner[m])), 6)
    fmu["max_com_diff_m"] = float(np.max(np.abs(fmu_com - core_com)))
    for row in (core, fmu):
        row.update(delta_ratios(row, case.delta_ms))
    return [core, fmu]

"""Shared helpers of the FMU tests: one build per test session, a walking plan, FMPy and libcosim drivers.

(No tests here: the FMU test modules import these helpers.)
"""
from __future__ import annotations

import ctypes
from pathlib import Path
from typing import Any, Iterable, Mapping

import numpy as np

from ismpc.fmus.common.plan import Footstep, Plan

_BUILT: dict[str, Path] = {}


def built_fmus(tmp_path_factory) -> Path:
    """Folder holding planner.fmu, mpc.fmu and kinematics.fmu, built once per test session."""
    from ismpc.fmus.fmi.build import build_fmus

    key = str(tmp_path_factory.getbasetemp())
    if key not in _BUILT:
        out = tmp_path_factory.mktemp("fmus")
        build_fmus(out)
        _BUILT[key] = out
    return _BUILT[key]


def walking_plan(foot_y_m: float = 0.09, h_m: float = 0.70) -> Plan:
    """8 footsteps: a 1 s standing double support, six 0.15 m walking steps (0.5 s single,
    0.2 s double support, right foot first), then a long stand on the last foot."""
    steps = [Footstep(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, "walk", h_m, "both")]
    t = 1.0
    for n in range(6):
        side = "right" if n % 2 == 0 else "left"
        y = -foot_y_m if side == "right" else foot_y_m
        steps.append(Footstep(0.15 * n, y, 0.0, 0.0, t, 0.5, 0.2, "walk", h_m, side))
        t += 0.7
    steps.append(Footstep(0.75, foot_y_m, 0.0, 0.0, t, 4.0, 0.0, "walk", h_m, "left"))
    return Plan(tuple(steps))


class FmpySlave:
    """One FMU instance driven through FMPy's low-level FMI 2.0 API; log messages are kept."""

    def __init__(self, fmu: Path, instance: str = "fmu", values: Mapping[str, Any] | None = None,
                 start_s: float = 0.0) -> None:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
        from fmpy import calloc, free
        from fmpy.logging import addLoggerProxy

        self.md = read_model_description(str(fmu))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.messages: list[tuple[int, str]] = []

        def logger(env, name, status, category, message):
            self.messages.append((int(status), message.decode("utf-8", "replace")))

        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(logger)
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(self._callbacks))
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(str(fmu)),
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName=instance)
        self.slave.instantiate(callbacks=self._callbacks, loggingOn=True)
        self.slave.setupExperiment(startTime=start_s)
        self.slave.enterInitializationMode()
        self.set(values or {})

    def initialise(self) -> None:
        self.slave.exitInitializationMode()

    def set(self, values: Mapping[str, Any]) -> None:
        s = self.slave
        for name, value in values.items():
            v = self.vars[name]
            setter = {"Real": s.setReal, "Integer": s.setInteger, "Boolean": s.setBoolean,
                      "String": s.setString}[v.type]
            setter([v.valueReference], [value])

    def get(self, names: Iterable[str]) -> list:
        s, out = self.slave, []
        for name in names:
            v = self.vars[name]
            getter = {"Real": s.getReal, "Integer": s.getInteger, "Boolean": s.getBoolean,
                      "String": s.getString}[v.type]
            value = getter([v.valueReference])[0]
            out.append(bool(value) if v.type == "Boolean" else value)
        return out

    def step(self, t_s: float, h_s: float) -> None:
        self.slave.doStep(currentCommunicationPoint=t_s, communicationStepSize=h_s)

    def close(self) -> None:
        try:
            self.slave.terminate()
        finally:
            self.slave.freeInstance()


def run_fmpy(fmu: Path, values: Mapping[str, Any], names: list[str], steps: int, h_s: float) -> np.ndarray:
    """Outputs `names` after each of `steps` communication steps (rows)."""
    s = FmpySlave(fmu, values=values)
    s.initialise()
    rows = []
    for k in range(steps):
        try:
            s.step(k * h_s, h_s)
        except Exception as exc:
            raise AssertionError(f"step {k} of {fmu}: {s.messages}") from exc
        rows.append(s.get(names))
    s.close()
    return np.array(rows, dtype=float)


def cosim_initial_values(execution, index: int, values: Mapping[str, Any]) -> dict[str, int]:
    """Set start values of one libcosim slave by name; returns name -> value reference."""
    refs = {v.name.decode(): (v.reference, v.type) for v in execution.slave_variables(index)}
    setters = {0: execution.real_initial_value, 1: execution.integer_initial_value,
               2: execution.string_initial_value, 3: execution.boolean_initial_value}
    for name, value in values.items():
        ref, typ = refs[name]
        assert setters[typ](index, ref, value), f"libcosim refused the start value of {name}"
    return {name: ref for name, (ref, _) in refs.items()}

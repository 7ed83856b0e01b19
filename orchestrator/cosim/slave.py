"""One FMI 2.0 co-simulation FMU instance through FMPy, every call's status checked.

FmuInstance loads an FMU (fmpy.fmi2.FMU2Slave), keeps its log messages, and
wraps every FMI call: a status worse than fmi2Warning raises CosimError naming
the FMU, the call, the simulated time and the FMU's last log messages. The
per-step exchange goes through value-reference arrays built once
(IoBlock): one fmi2SetReal / fmi2GetReal (and Integer, Boolean) call per FMU per
step, straight from and into numpy buffers.
"""
from __future__ import annotations

import ctypes
import shutil
from collections import deque
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from ismpc.fmus.common.errors import IsmpcError

EXCHANGED_TYPES = ("Real", "Integer", "Boolean")
_STATUS = ("fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending")
_DTYPES = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}   # fmi2Boolean is an int
_CTYPES = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int}


class CosimError(IsmpcError):
    """An FMU call failed during the co-simulation (the message names the FMU, the call and t)."""


class IoBlock:
    """The variables of one FMI type that move in one call: value references and a numpy buffer
    (values) whose memory the FMI call reads or writes."""

    def __init__(self, typ: str, value_refs: Sequence[int]) -> None:
        self.type = typ
        self.n = len(value_refs)
        self.refs = (ctypes.c_uint * max(self.n, 1))(*value_refs)
        self.values = np.zeros(max(self.n, 1), dtype=_DTYPES[typ])
        self._ptr = self.values.ctypes.data_as(ctypes.POINTER(_CTYPES[typ]))

    @property
    def pointer(self):
        return self._ptr


class FmuInstance:
    """An instantiated FMU; `name` (planner, mpc, kinematics) appears in every error message."""

    def __init__(self, name: str, fmu_path: Path) -> None:
        from fmpy import calloc, extract, free, read_model_description
        from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
        from fmpy.logging import addLoggerProxy

        self.name = name
        self.path = Path(fmu_path)
        if not self.path.is_file():
            raise CosimError(f"{name}: no FMU at {self.path}: build it with `ismpc build-fmus --out "
                             f"{self.path.parent}`")
        self.model_description = read_model_description(str(self.path))
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self.messages: deque[str] = deque(maxlen=20)
        self.t_s = 0.0

        def logger(env, instance, status, category, message):
            label = _STATUS[status] if 0 <= status < len(_STATUS) else str(status)
            self.messages.append(f"[{label}] {message.decode('utf-8', 'replace')}")

        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(logger)   # referenced as long as the instance lives
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(self._callbacks))   # formats the variadic message in C
        self._dir = extract(str(self.path))
        md = self.model_description
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self._dir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.call("fmi2Instantiate", lambda: self.slave.instantiate(callbacks=self._callbacks,
                                                                    loggingOn=True))
        self._component = self.slave.component
        self._set = {"Real": self.slave.fmi2SetReal, "Integer": self.slave.fmi2SetInteger,
                     "Boolean": self.slave.fmi2SetBoolean}
        self._get = {"Real": self.slave.fmi2GetReal, "Integer": self.slave.fmi2GetInteger,
                     "Boolean": self.slave.fmi2GetBoolean}
        self._closed = False

    # -- checked calls ------------------------------------------------------------------------
    def call(self, what: str, fn, *args):
        """fn(*args); an FMI status worse than fmi2Warning (or any failure) raises CosimError."""
        from fmpy.fmi1 import FMICallException

        try:
            return fn(*args)
        except FMICallException as exc:
            status = _STATUS[exc.status] if 0 <= exc.status < len(_STATUS) else str(exc.status)
            raise CosimError(f"{self.name}.fmu: {what} at t = {self.t_s:.6f} s returned {status}; "
                             f"FMU log: {self._log_text()}") from None
        except CosimError:
            raise
        except Exception as exc:
            raise CosimError(f"{self.name}.fmu: {what} at t = {self.t_s:.6f} s failed: {exc}; "
                             f"FMU log: {self._log_text()}") from exc

    def _log_text(self) -> str:
        return " | ".join(list(self.messages)[-3:]) or "(empty)"

    def variable(self, name: str):
        try:
            return self.variables[name]
        except KeyError:
            import difflib

            close = difflib.get_close_matches(name, list(self.variables), n=3)
            raise CosimError(f"{self.name}.fmu has no variable {name!r}"
                             + (f"; close names: {', '.join(close)}" if close else "")) from None

    def set_values(self, values: Mapping[str, Any]) -> None:
        """Set variables by name (parameters, start values), one call per FMI type."""
        groups: dict[str, tuple[list, list]] = {}
        for name, value in values.items():
            v = self.variable(name)
            refs, vals = groups.setdefault(v.type, ([], []))
            refs.append(v.valueReference)
            vals.append(value)
        setters = {"Real": self.slave.setReal, "Integer": self.slave.setInteger,
                   "Boolean": self.slave.setBoolean, "String": self.slave.setString}
        for typ, (refs, vals) in groups.items():
            if typ == "String":
                vals = [str(x) for x in vals]   # FMPy encodes them as UTF-8
            self.call(f"fmi2Set{typ}", setters[typ], refs, vals)

    def setup(self, start_s: float) -> None:
        self.t_s = start_s
        self.call("fmi2SetupExperiment", lambda: self.slave.setupExperiment(startTime=start_s))

    def enter_initialization(self) -> None:
        self.call("fmi2EnterInitializationMode", self.slave.enterInitializationMode)

    def exit_initialization(self) -> None:
        self.call("fmi2ExitInitializationMode", self.slave.exitInitializationMode)
        # an FMU that logs a parameter error but returns fmi2OK from the exit: caught here too
        errors = [m for m in self.messages if m.startswith(("[fmi2Error]", "[fmi2Fatal]"))]
        if errors:
            raise CosimError(f"{self.name}.fmu: fmi2ExitInitializationMode at t = {self.t_s:.6f} s "
                             f"logged an error: {errors[-1]}")

    def block(self, typ: str, names: Sequence[str]) -> IoBlock:
        return IoBlock(typ, [self.variable(n).valueReference for n in names])

    def write(self, block: IoBlock) -> None:
        if block.n:
            self.call(f"fmi2Set{block.type}", self._set[block.type], self._component, block.refs,
                      block.n, block.pointer)

    def read(self, block: IoBlock) -> None:
        if block.n:
            self.call(f"fmi2Get{block.type}", self._get[block.type], self._component, block.refs,
                      block.n, block.pointer)

    def do_step(self, t_s: float, h_s: float) -> None:
        self.t_s = t_s
        self.call("fmi2DoStep", self.slave.fmi2DoStep, self._component, t_s, h_s, 1)

    def close(self) -> None:
        """Terminate and free the instance (the shared library stays loaded for the process's
        other instances)."""
        if self._closed:
            return
        self._closed = True
        try:
            self.slave.terminate()
            self.slave.freeInstance()
        except Exception:
            pass
        finally:
            shutil.rmtree(self._dir, ignore_errors=True)

"""FMI 2.0 co-simulation slave of the state estimator (pythonfmu): a thin adapter.

The inputs are one control period's sensor readings, the outputs the estimate
(variables: ismpc.fmus.fmi.estimator_io). The initialisation builds the
estimator of the parameters and resets it on the readings set during the
initialisation mode (the robot standing still on both feet, its base link at
start_base_*): the outputs after it are the estimate at the start time.
do_step(t, h) updates it with the readings set before the step, those of the
control period [t, t + h] (their time readings_t_s is its end), so the outputs
are the estimate at t + h. The communication step must equal the control
period delta_s. No Python exception crosses FMI: a failing step is logged and
do_step returns False (fmi2Discard); an invalid parameter is logged with
fmi2Error status at the initialisation, and every step then fails with that
message. The FMU carries the Python modules of the estimator, not the extension module of its
C++ core: its estimate is the Python implementation's (StateEstimator.use_native_core off).
"""
from __future__ import annotations

import traceback

from pythonfmu import DefaultExperiment, Fmi2Slave
from pythonfmu.enums import Fmi2Status

from ismpc.fmus.estimator.estimator import StateEstimator
from ismpc.fmus.fmi.estimator_io import (VARIABLES, make_estimator, output_values, readings_from_values,
                                         start_base)
from ismpc.fmus.fmi.resources import bind_resources
from ismpc.fmus.fmi.variables import initial_values, register_variables

StateEstimator.use_native_core = False   # (this FMU's own copy of the class)


class IsmpcEstimator(Fmi2Slave):
    """State estimator: leg kinematics and a CoM Kalman filter over the sensors -> the estimate."""

    author = "ismpc"
    description = ("State estimator: joint encoders, waist IMU and ankle force/torque sensors in; "
                   "CoM position and velocity, ZMP, base pose and the feet on the ground out")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=2.0, step_size=0.01)

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.values = initial_values(VARIABLES)
        register_variables(self, VARIABLES, self.values)
        self._estimator = None
        self._error = "do_step before the initialisation"
        self._robot = ""

    def exit_initialization_mode(self) -> None:
        # never raise here (pythonfmu would report fmi2Fatal, then crash in fmi2FreeInstance):
        # log the error, and let every step fail with it
        self._estimator, self._error = None, ""
        try:
            bind_resources(self.resources)
            estimator = make_estimator(self.values)
            self._robot = str(self.values["robot"])
        except Exception as exc:
            self._error = f"invalid parameters: {exc}"
            self.log(f"{self.instance_name}: {self._error}", Fmi2Status.error)
            return
        try:
            estimate = estimator.reset(readings_from_values(self.values, self._robot), start_base(self.values))
            self.values.update(output_values(estimate))
            self._estimator = estimator
        except Exception as exc:
            self._error = f"the reset on the start readings failed: {exc}"
            self.log(f"{self.instance_name}: {self._error}", Fmi2Status.error)

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            self._step(step_size)
            return True
        except Exception as exc:
            self.log(f"{self.instance_name}: estimator at t = {current_time:.6f} s failed: {exc}\n"
                     + traceback.format_exc(limit=4), Fmi2Status.error)
            return False

    def _step(self, step_size: float) -> None:
        if self._estimator is None:
            raise RuntimeError(self._error)
        delta = self._estimator.period_s
        if abs(step_size - delta) > 1e-9 * delta:
            raise ValueError(f"the communication step {step_size} s must equal the control period "
                             f"delta_s = {delta} s")
        estimate = self._estimator.update(readings_from_values(self.values, self._robot))
        self.values.update(output_values(estimate))

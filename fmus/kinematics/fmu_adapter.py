"""FMI 2.0 co-simulation slave of the kinematic controller (pythonfmu): a thin adapter.

The initialisation resets the controller standing on the start sole poses
(use_start_pose: the plant's start, ismpc.orchestrator.plant.adapters.initial_feet) or on
the posture's own standing feet at start_x_m, start_y_m, start_yaw_rad, and
outputs that posture. do_step(t, h) computes the joint targets for t + h, the time of the
MPC's CoM prediction (com_ref_* inputs), from the plan window and the MPC's
adapted next footstep; with no plan connected (plan_count 0) it holds the targets it has
(standing, after the initialisation). The communication step must equal the control period.
Variables: ismpc.fmus.fmi.kinematics_io. No Python exception crosses FMI: a
failing step is logged and do_step returns False (fmi2Discard); an invalid
parameter is logged with fmi2Error status at the initialisation, and every step
then fails with that message.
"""
from __future__ import annotations

import traceback

from pythonfmu import DefaultExperiment, Fmi2Slave
from pythonfmu.enums import Fmi2Status

from ismpc.fmus.fmi.kinematics_io import (VARIABLES, com_reference, make_controller, next_footstep,
                                          output_values, phase_info, start_com, start_soles,
                                          support_feedback)
from ismpc.fmus.fmi.plan_codec import decode_plan
from ismpc.fmus.fmi.resources import bind_resources
from ismpc.fmus.fmi.variables import initial_values, register_variables

_PLAN_PREFIX = ("plan[", "plan_count")


class IsmpcKinematics(Fmi2Slave):
    """Kinematic controller: swing foot trajectories and whole-body IK (Pinocchio) -> joint targets."""

    author = "ismpc"
    description = ("Kinematic controller: swing feet toward the adapted footsteps, whole-body IK "
                   "on CoM, soles and torso; outputs joint position targets q[i]")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=2.0, step_size=0.01)

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.values = initial_values(VARIABLES)
        register_variables(self, VARIABLES, self.values)
        self._ctrl = None
        self._error = "do_step before the initialisation"
        self._robot = ""
        self._start_s = 0.0
        self._plan = None
        self._plan_key = None

    def setup_experiment(self, start_time: float, *args) -> None:
        self._start_s = float(start_time)

    def exit_initialization_mode(self) -> None:
        # never raise here (pythonfmu would report fmi2Fatal, then crash in fmi2FreeInstance):
        # log the error, and let every step fail with it
        self._ctrl, self._error = None, ""
        try:
            bind_resources(self.resources)
            ctrl = make_controller(self.values)
            self._robot = str(self.values["robot"])
            left, right = start_soles(ctrl, self.values)
            out = ctrl.reset(left, right, com_position_m=start_com(self.values), t_s=self._start_s)
            self.values.update(output_values(out, self._robot))
            self._ctrl = ctrl
        except Exception as exc:
            self._error = f"invalid parameters: {exc}"
            self.log(f"{self.instance_name}: {self._error}", Fmi2Status.error)

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            self._step(current_time, step_size)
            return True
        except Exception as exc:
            self.log(f"{self.instance_name}: kinematics at t = {current_time:.6f} s failed: {exc}\n"
                     + traceback.format_exc(limit=4), Fmi2Status.error)
            return False

    def _step(self, current_time: float, step_size: float) -> None:
        if self._ctrl is None:
            raise RuntimeError(self._error)
        delta = self._ctrl.delta_s
        if abs(step_size - delta) > 1e-9 * delta:
            raise ValueError(f"the communication step {step_size} s must equal the control period "
                             f"delta_s = {delta} s")
        v = self.values
        if int(v["plan_count"]) == 0:   # no plan connected: hold the posture (standing, after the reset)
            return
        key = tuple(value for name, value in v.items() if name.startswith(_PLAN_PREFIX))
        if key != self._plan_key:
            self._plan, self._plan_key = decode_plan(v), key
        com_m, com_mps = com_reference(v)
        # the time the in-process plant gives the controller, round(t + delta, 9), to the bit:
        # k delta alone differs from it in the last bit at some k (35 * 0.01 s)
        t_s = round((round(current_time / delta) + 1) * delta, 9)
        out = self._ctrl.step(t_s, com_m, com_mps, self._plan, next_footstep(v), phase_info(v),
                              support_feedback(v, delta))
        v.update(output_values(out, self._robot))

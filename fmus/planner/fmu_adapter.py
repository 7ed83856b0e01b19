"""FMI 2.0 co-simulation slave of the footstep planner (pythonfmu): a thin adapter.

Velocity mode (footsteps parameter empty): at the start the robot stands at
start_*; each do_step(t, h) replans from the footsteps on the ground at t (at
their measured positions when use_measured_feet), after the
planner_overhang_margin_steps footsteps walked before them, with the commands
received so far (ismpc.fmus.planner.online), and outputs the plan window
from the support at t covering [t, t + window_horizon_s + h]. Explicit mode:
the listed footsteps are planned once, the support footsteps moved to the
measured feet as they land, and windowed the same way. The window at the start
time is output in initialisation mode already. Variables:
ismpc.fmus.fmi.planner_io. No Python exception crosses FMI: a failing step is
logged and do_step returns False (fmi2Discard); an invalid parameter is logged
with fmi2Error status at the initialisation, and every step then fails with
that message.
"""
from __future__ import annotations

import traceback

from pythonfmu import DefaultExperiment, Fmi2Slave
from pythonfmu.enums import Fmi2Status

from ismpc.fmus.fmi.planner_io import (VARIABLES, command, landed, output_values, planner_params,
                                       start_feet)
from ismpc.fmus.planner.online import OnlinePlanner, with_support_moved
from ismpc.fmus.fmi.terrain_codec import footsteps_from_text, terrain_from_text
from ismpc.fmus.fmi.resources import bind_resources
from ismpc.fmus.fmi.variables import initial_values, register_variables
from ismpc.fmus.planner import VelocityPlanner, explicit_plan, window


class IsmpcPlanner(Fmi2Slave):
    """Velocity-driven footstep planner (paper section 6) over the terrain: the plan window."""

    author = "ismpc"
    description = ("Footstep planner: step timing from the velocity command, walk/run, ground "
                   "patches, CoM height under overhangs; outputs the plan window plan[i]")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=2.0, step_size=0.01)

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.values = initial_values(VARIABLES)
        register_variables(self, VARIABLES, self.values)
        self._start_s = 0.0
        self._planner = None
        self._error = "do_step before the initialisation"
        self._explicit = None
        self._ready = False

    def setup_experiment(self, start_time: float, *args) -> None:
        self._start_s = float(start_time)

    def enter_initialization_mode(self) -> None:
        # outputs readable in initialisation mode (for masters that read them there); errors
        # are reported at the exit, parameters may still be set in initialisation mode
        self._initialise(report=False)

    def exit_initialization_mode(self) -> None:
        self._initialise(report=True)

    def _initialise(self, report: bool) -> None:
        # never raise here (pythonfmu would report fmi2Fatal, then crash in fmi2FreeInstance):
        # log the error, and let every step fail with it
        v = self.values
        self._planner, self._explicit, self._ready, self._error = None, None, False, ""
        try:
            bind_resources(self.resources)
            params = planner_params(v)
            terrain = terrain_from_text(str(v["terrain"]))
            specs = footsteps_from_text(str(v["footsteps"]))
            if specs:
                self._explicit = explicit_plan(specs, start_feet(v), terrain, params, self._start_s)
            else:
                self._planner = OnlinePlanner(VelocityPlanner(params, terrain), self._start_s,
                                              start_feet(v), command(v, self._start_s))
            self._ready = True
            self._update(self._start_s, 0.0)
        except Exception as exc:
            self._planner, self._explicit, self._ready = None, None, False
            self._error = f"invalid parameters: {exc}"
            if report:
                self.log(f"{self.instance_name}: {self._error}", Fmi2Status.error)

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            self._update(current_time, step_size)
            return True
        except Exception as exc:
            self.log(f"{self.instance_name}: planning at t = {current_time:.6f} s failed: {exc}\n"
                     + traceback.format_exc(limit=4), Fmi2Status.error)
            return False

    def _update(self, t_s: float, step_size: float) -> None:
        if not self._ready:
            raise RuntimeError(self._error)
        v = self.values
        horizon_s = float(v["window_horizon_s"]) + step_size
        if self._explicit is not None:
            self._explicit = with_support_moved(self._explicit, t_s, lambda support: landed(support, v))
            v.update(output_values(window(self._explicit, t_s, horizon_s)))
            return
        self._planner.commands.receive(command(v, t_s))
        plan = self._planner.replan(t_s, lambda support: landed(support, v))
        v.update(output_values(window(plan, t_s, horizon_s), self._planner.terrain_stop))

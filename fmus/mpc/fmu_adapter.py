"""FMI 2.0 co-simulation slave of the IS-MPC (pythonfmu): a thin adapter over IsMpc.

One do_step(t, delta) is one MPC tick at t (tick count round(t / delta)); the
outputs are that tick's results, the CoM ones predicted for t + delta. Before
the first tick the CoM outputs hold the measured CoM inputs. The communication
step must equal the MPC sampling time delta_s. Variables: ismpc.fmus.fmi.mpc_io.
No Python exception crosses FMI: a failing tick is logged and do_step returns
False (pythonfmu reports fmi2Discard); an invalid parameter is logged with
fmi2Error status at the initialisation, and every step then fails with that
message. An infeasible QP applies the MPC's own fallback, reported on the
fallback_* outputs. With no plan connected (plan_count 0) the MPC stands in place
(mpc_io.standing_plan), and with no measured CoM (a height not above 0) it starts
from the robot standing.
"""
from __future__ import annotations

import traceback

from ismpc.fmus.fmi.jit_cache import restore_source_stamps

restore_source_stamps()   # before the MPC modules are imported: their compiled kernels stay valid

from pythonfmu import DefaultExperiment, Fmi2Slave
from pythonfmu.enums import Fmi2Status

from ismpc.fmus.fmi.mpc_io import (VARIABLES, initial_outputs, measured_com, mpc_params,
                                   output_values, predicted_com, standing_plan, swing_foot_xy)
from ismpc.fmus.fmi.plan_codec import decode_plan, encode_plan
from ismpc.fmus.fmi.resources import bind_resources
from ismpc.fmus.fmi.variables import initial_values, register_variables
from ismpc.fmus.mpc.controller import IsMpc

_PLAN_PREFIX = ("plan[", "plan_count")


class IsmpcMpc(Fmi2Slave):
    """IS-MPC gait generator (Smaldone et al. 2022): CoM, ZMP, f_z and adapted footsteps."""

    author = "ismpc"
    description = ("Intrinsically Stable MPC for walking and running (two-stage VH-IP: QP-z on "
                   "the vertical force, QP-xy on ZMP and footsteps); one tick per step")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=2.0, step_size=0.01)

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.values = initial_values(VARIABLES)
        register_variables(self, VARIABLES, self.values)
        self._mpc: IsMpc | None = None
        self._error = "do_step before the initialisation"
        self._com = None
        self._plan = None
        self._plan_key = None

    def enter_initialization_mode(self) -> None:
        self.values.update(initial_outputs(self.values))

    def exit_initialization_mode(self) -> None:
        # an exception here would reach pythonfmu, which reports fmi2Fatal and then crashes in
        # fmi2FreeInstance: log the error instead, and let every step fail with it
        self._mpc, self._com, self._error = None, None, ""
        self.values.update(initial_outputs(self.values))
        try:
            bind_resources(self.resources)
            self._mpc = IsMpc(mpc_params(self.values))
        except Exception as exc:
            self._error = f"invalid parameters: {exc}"
            self.log(f"{self.instance_name}: {self._error}", Fmi2Status.error)

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            return self._step(current_time, step_size)
        except Exception as exc:
            self.log(f"{self.instance_name}: MPC tick at t = {current_time:.6f} s failed: {exc}\n"
                     + traceback.format_exc(limit=4), Fmi2Status.error)
            return False

    def _step(self, current_time: float, step_size: float) -> bool:
        if self._mpc is None:
            raise RuntimeError(self._error)
        delta = self._mpc.params.delta_s
        if abs(step_size - delta) > 1e-9 * delta:
            raise ValueError(f"the communication step {step_size} s must equal the MPC sampling "
                             f"time delta_s = {delta} s")
        tick = round(current_time / delta)
        v = self.values
        if v["use_measured_state"] or self._com is None:
            self._com = measured_com(v)
        t_s = round(tick * delta, 9)
        plan_values = v
        if int(v["plan_count"]) == 0:   # no plan connected: stand in place
            self._plan = standing_plan(self._com, t_s, self._mpc.params.preview_horizon_s)
            self._plan_key, plan_values = None, {**v, **encode_plan(self._plan)}
        else:
            key = tuple(value for name, value in v.items() if name.startswith(_PLAN_PREFIX))
            if key != self._plan_key:
                self._plan, self._plan_key = decode_plan(v), key
        # the runner's tick time round(k delta, 9) to the bit: k delta alone differs from it in
        # the last bit at some k (35 * 0.01 s), which a physics plant grows into another run
        out = self._mpc.step(t_s, self._com, self._plan, swing_foot_xy(v))
        self._com = predicted_com(out)
        v.update(output_values(out, plan_values, self._mpc.state.fallbacks, self._mpc.state.ticks))
        return True

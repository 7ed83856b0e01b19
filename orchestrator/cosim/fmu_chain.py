"""The controller chain through its FMUs, FMPy: planner.fmu -> mpc.fmu (-> kinematics.fmu), and
estimator.fmu for the physics plant.

FmuChain has the interface of ismpc.orchestrator.cosim.inprocess_chain.InProcessChain, so the
runner and the plants take either: tick(t_s, com, swing_foot_xy=None) ->
(MpcOutput, replanned), .plan, .planner (.commands, .commanded_vx_mps(t),
.replans) and .mpc.state.fallbacks. It co-simulates with a fixed communication
step delta = the MPC sampling time, in Gauss-Seidel order: at each
communication point t the planner steps first (its window at t), then the MPC
(its tick at t, the CoM predicted for t + delta), then, when the physics plant
asks through joint_targets(t, out), the kinematics (joint targets for t + delta).
Values move between them by the wiring table (ismpc.orchestrator.cosim.wiring,
checked before the first step), one fmi2Set / fmi2Get call per FMI type per
FMU per step. Every FMI status is checked: CosimError names the FMU, the call
and the simulated time. How the planner's inputs reproduce the in-process
replanning: ismpc.orchestrator.cosim.plan.

With the physics plant the chain also has estimator.fmu, the state estimator:
`estimator` (FmuEstimator) is the plant's estimator, whose reset(readings,
base) initialises the FMU on the plant's start readings and whose
update(readings) steps it with each control period's sensor readings; its
outputs are the Estimate the plant exposes, which feeds the MPC's CoM state and
the kinematics' measured_* inputs (both through the host: the MPC's state
blends the estimate with its own prediction, ismpc.orchestrator.plant.mpc_state).
Its Estimate is the in-process StateEstimator's to the bit (the same core and
the same doubles).

fmu_dir None: the FMUs are built once per process into a temporary folder.

Agreement with InProcessChain (same scenario, same plant): the CoM trajectory,
ZMP, forces, phases, footsteps and the previewed part of the plan are the same
to rounding (over the whole of every scenario file on the point mass: CoM within
5e-10 m, 1e-11 m but for run_ramps; tests check 1e-9 on the first 4 s of each,
longer where a push, a command change or an overhang comes later). Both plan
online alike (ismpc.fmus.planner.online): with the commands received so far,
replanning from the feet on the ground after the overhang_margin_steps
footsteps walked before them; in-process at each touchdown and each command
change, here at every step, which gives the same plan. Only the footstep after
the previewed steps may differ: in-process it may be missing, or carry the CoM
height of an older plan whose end lay near it; the MPC does not reach it. The
`replanned` flag of a touchdown comes one tick after InProcessChain's (the
window changes at the tick after a touchdown; in-process the plan for that tick
is made at the touchdown tick); a command change is flagged at its tick by both.
The kinematics FMU starts on the plant's start feet (plants.initial_feet of the
first window, CoM at its reference height) over the terrain, as the physics
plant's in-process KinematicController; given the same CoM states its joint
targets are the in-process ones (1e-14 rad on flat ground). Every planner and
MPC setting has its FMI parameter; a value that would not reach the FMUs
unchanged is refused with a ConfigError (cosim_params).
"""
from __future__ import annotations

import atexit
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.common.plan import Plan
from ismpc.fmus.estimator import Estimate, SensorReadings
from ismpc.fmus.kinematics.stabiliser import SupportFeedback
from ismpc.fmus.mpc import ComState, MpcOutput
from ismpc.fmus.planner.reach import TerrainStop
from ismpc.orchestrator.cosim.inprocess_chain import command_schedule
from ismpc.orchestrator.config import RunConfig
from ismpc.orchestrator.cosim.bus import Bus
from ismpc.orchestrator.cosim.params import (check_fmu_parameters, kinematics_parameters, mpc_parameters,
                           planner_parameters)
from ismpc.orchestrator.cosim.plan import LandedFeet, mpc_output, plan_changed
from ismpc.orchestrator.cosim.slave import CosimError, FmuInstance
from ismpc.orchestrator.cosim.wiring import chain_wiring, check_wiring

__all__ = ["CosimError", "FmuChain", "built_fmu_dir"]

KINDS = ("planner", "mpc", "kinematics", "estimator")
_BUILT: dict[str, Path] = {}
_EPS_S = 1e-9


def built_fmu_dir() -> Path:
    """A folder with planner.fmu, mpc.fmu, kinematics.fmu and estimator.fmu built from this ismpc,
    once per process (removed at exit)."""
    if "dir" not in _BUILT:
        from ismpc.fmus.fmi.build import build_fmus

        out = Path(tempfile.mkdtemp(prefix="ismpc_cosim_fmus_"))
        atexit.register(shutil.rmtree, out, True)
        build_fmus(out)
        _BUILT["dir"] = out
    return _BUILT["dir"]


class PlannerView:
    """What the runner reads of the planner: the command schedule, replans, the command."""

    def __init__(self, cfg: RunConfig) -> None:
        self.commands = command_schedule(cfg)
        self.replans = 0

    def commanded_vx_mps(self, t_s: float) -> float:
        return float(self.commands.at(t_s).vx_mps) if self.commands else float("nan")


@dataclass
class MpcCounters:
    fallbacks: int = 0   # QP-xy fallbacks since the start (the MPC FMU's fallback_count)
    ticks: int = 0


@dataclass
class MpcView:
    state: MpcCounters


class FmuEstimator:
    """The physics plant's state estimator through estimator.fmu: StateEstimator's reset() and
    update(), each returning the Estimate of the FMU's outputs."""

    def __init__(self, chain: "FmuChain") -> None:
        self._chain = chain
        self._t_s = 0.0
        self.estimate: Estimate | None = None

    def reset(self, readings: SensorReadings, base_position_m) -> Estimate:
        """Initialise the FMU on the start readings, its base link origin at base_position_m."""
        from ismpc.orchestrator.cosim.params import estimator_parameters

        chain, fmu = self._chain, self._chain.fmus["estimator"]
        fmu.set_values(estimator_parameters(chain.cfg, base_position_m))
        fmu.setup(0.0)
        fmu.enter_initialization()
        self._write(readings)
        fmu.exit_initialization()
        return self._read()

    def update(self, readings: SensorReadings) -> Estimate:
        """Step the FMU over the control period the readings end."""
        if self.estimate is None:
            raise CosimError("FmuEstimator.update before reset(): reset it on the robot's feet")
        self._write(readings)
        self._chain.fmus["estimator"].do_step(self._t_s, self._chain.delta_s)
        self._t_s = round(self._t_s + self._chain.delta_s, 9)
        return self._read()

    def _write(self, readings: SensorReadings) -> None:
        from ismpc.fmus.fmi.estimator_io import readings_values

        self._chain.bus.set_host(readings_values(readings))
        self._chain.bus.write_inputs("estimator")

    def _read(self) -> Estimate:
        from ismpc.fmus.fmi.estimator_io import estimate_from_values

        self._chain.bus.read_outputs("estimator")
        self.estimate = estimate_from_values(self._chain.bus.values("estimator"))
        return self.estimate


class FmuChain:
    """The planner, MPC and (with kinematics=True) kinematics and estimator FMUs, co-simulated.

    cfg: the resolved run (its settings must fit the FMUs' parameters, else ConfigError);
    fmu_dir: folder with the FMUs (None: built once per process); kinematics: load
    kinematics.fmu for joint_targets() and estimator.fmu for `estimator` (the physics plant);
    False for the point-mass plant (`estimator` is None). The planner, MPC and kinematics FMUs
    are instantiated, parameterised and initialised here, the estimator FMU on the plant's start
    readings (FmuEstimator.reset); close() frees them (or use the chain as a context manager).
    """

    def __init__(self, cfg: RunConfig, fmu_dir: str | Path | None = None,
                 kinematics: bool = True) -> None:
        check_fmu_parameters(cfg)
        self.cfg = cfg
        self.delta_s = float(cfg.mpc.delta_s)
        folder = built_fmu_dir() if fmu_dir is None else Path(fmu_dir)
        kinds = KINDS if kinematics else KINDS[:2]
        self.estimator = FmuEstimator(self) if kinematics else None
        self.planner = PlannerView(cfg)
        self.mpc = MpcView(MpcCounters())
        self.landed = LandedFeet()
        self.kinematics_outputs: dict[str, Any] = {}
        self.fmus: dict[str, FmuInstance] = {}
        try:
            for kind in kinds:
                self.fmus[kind] = FmuInstance(kind, folder / f"{kind}.fmu")
            table = chain_wiring(kinematics, estimator=kinematics)
            wiring = check_wiring(table, {k: f.model_description for k, f in self.fmus.items()})
            self.bus = Bus(wiring, self.fmus, table.host_ports)
            self._initialise(wiring)
        except BaseException:
            self.close()
            raise
        self._t_next_s = 0.0
        self._t_last_s: float | None = None
        self._plan = self._read_plan()

    # -- set-up --------------------------------------------------------------------------------
    def _initialise(self, wiring) -> None:
        parameters = {"planner": planner_parameters(self.cfg), "mpc": mpc_parameters(self.cfg)}
        self._set_host_command(0.0)
        self.bus.set_host({"use_measured_feet": False, "use_swing_foot": False})
        defaults: dict[str, dict[str, Any]] = {}
        for component, name, _, value in wiring.defaults:
            defaults.setdefault(component, {})[name] = value
        for kind, fmu in self.fmus.items():
            if kind == "estimator":    # initialised on the plant's start readings (FmuEstimator)
                continue
            if kind == "kinematics":   # it starts where the planner's first window starts
                parameters[kind] = kinematics_parameters(self.cfg, self._read_plan())
            fmu.set_values(parameters[kind])
            fmu.setup(0.0)
            fmu.enter_initialization()
            fmu.set_values(defaults.get(kind, {}))
            self.bus.write_inputs(kind)
            fmu.exit_initialization()
            self.bus.read_outputs(kind)
        self.kinematics_outputs = self.bus.values("kinematics") if "kinematics" in self.fmus else {}

    def _set_host_command(self, t_s: float) -> None:
        cmd = self.planner.commands.at(t_s) if self.planner.commands else None
        self.bus.set_host({"vx_mps": cmd.vx_mps if cmd else 0.0, "vy_mps": cmd.vy_mps if cmd else 0.0,
                           "yaw_rate_radps": cmd.yaw_rate_radps if cmd else 0.0,
                           "com_height_m": (cmd.com_height_m or 0.0) if cmd else 0.0})

    def _read_plan(self) -> Plan:
        from ismpc.fmus.fmi.plan_codec import decode_plan

        v = self.bus.values("planner")
        if v["window_truncated"]:
            raise CosimError(f"planner.fmu at t = {self.fmus['planner'].t_s:.6f} s: the plan window "
                             f"needs more footsteps than the FMU carries; the MPC would see a cut plan")
        return decode_plan(v)

    # -- the chain's interface -----------------------------------------------------------------
    @property
    def plan(self) -> Plan:
        """The planner FMU's current window (index 0: the current support), the plan the MPC
        ticked on; MpcOutput footstep indices refer to it."""
        return self._plan

    @property
    def terrain_stop(self) -> TerrainStop | None:
        """The planner FMU's terrain_stop outputs: why its plan stops short of the command."""
        code = self.bus.value("planner", "terrain_stop")   # read every tick: one value, not all
        if code == 0:
            return None
        return TerrainStop.from_code(code, *(self.bus.value("planner", f"terrain_stop_{n}")
                                             for n in ("x_m", "y_m", "value", "limit")))

    def tick(self, t_s: float, com: ComState,
             swing_foot_xy: np.ndarray | None = None) -> tuple[MpcOutput, bool]:
        """Planner then MPC at the communication point t_s (s), from the CoM state at t_s (the
        MPC's use_measured_state input is true). Communication points are 0, delta, 2 delta, ...
        replanned: the planner window changed other than by sliding on (a footstep moved to
        where it landed, a new command), see cosim_plan.plan_changed."""
        if abs(t_s - self._t_next_s) > _EPS_S:
            raise CosimError(f"FmuChain.tick at t = {t_s:.6f} s: the next communication point is "
                             f"{self._t_next_s:.6f} s (fixed step {self.delta_s} s, from 0)")
        bus = self.bus
        self._set_host_command(t_s)
        bus.set_host(self.landed.planner_inputs(self._plan, t_s))
        p, v = np.asarray(com.position_m, float), np.asarray(com.velocity_mps, float)
        bus.set_host({**{f"com_{a}_m": float(p[i]) for i, a in enumerate("xyz")},
                      **{f"com_v{a}_mps": float(v[i]) for i, a in enumerate("xyz")}})
        if swing_foot_xy is None:
            bus.set_host({"use_swing_foot": False})
        else:
            bus.set_host({"use_swing_foot": True, "swing_foot_x_m": float(swing_foot_xy[0]),
                          "swing_foot_y_m": float(swing_foot_xy[1])})
        self._step("planner", t_s)
        previous, self._plan = self._plan, self._read_plan() if bus.changed("planner") else self._plan
        replanned = plan_changed(previous, self._plan)
        self.planner.replans += int(replanned)
        self._step("mpc", t_s)
        mv = bus.values("mpc")
        out = mpc_output(t_s, mv, len(self._plan.footsteps))
        self.landed.update(self._plan, out)
        self.mpc.state.fallbacks, self.mpc.state.ticks = int(mv["fallback_count"]), int(mv["tick"])
        self._t_last_s, self._t_next_s = t_s, t_s + self.delta_s
        return out, replanned

    def _step(self, kind: str, t_s: float) -> None:
        self.bus.write_inputs(kind)
        self.fmus[kind].do_step(t_s, self.delta_s)
        self.bus.read_outputs(kind)

    def joint_targets(self, t_s: float, out: MpcOutput,
                      feedback: SupportFeedback | None = None) -> dict[str, float]:
        """Step kinematics.fmu at t_s, after tick(t_s): the joint position targets (rad, by joint
        name) for t_s + delta, from the plan window and the MPC outputs of that tick (`out`,
        which must be that tick's). The physics plant sends them to its position servos.
        feedback: the plant's measurement at t_s, for the kinematics' running stabiliser (the
        MPC's ZMP of the tick reaches it by the wiring).
        The FMU's other outputs (sole targets, IK errors, contacts) are in kinematics_outputs."""
        if "kinematics" not in self.fmus:
            raise ConfigError("FmuChain(kinematics=False) has no kinematics FMU: create it with "
                              "kinematics=True to get joint targets")
        if self._t_last_s is None or abs(t_s - self._t_last_s) > _EPS_S or abs(out.t_s - t_s) > _EPS_S:
            raise CosimError(f"joint_targets(t = {t_s:.6f} s, out at {out.t_s:.6f} s): call it after "
                             f"tick(t) with that tick's output (last tick: {self._t_last_s})")
        if feedback is None:
            self.bus.set_host({"use_support_feedback": False})
        else:
            com, cop = feedback.com_position_m, feedback.cop_m
            self.bus.set_host({"use_support_feedback": True,
                               **{f"measured_com_{a}_m": float(com[i]) for i, a in enumerate("xy")},
                               **{f"measured_cop_{a}_m": float(cop[i]) for i, a in enumerate("xy")},
                               **{f"measured_{side}_sole_yaw_rad": float(yaw)
                                  for side, yaw in zip(("left", "right"), feedback.sole_yaw_rad)},
                               **{f"measured_{side}_sole_{a}_m": float(position[i])
                                  for side, position in zip(("left", "right"), feedback.sole_position_m)
                                  for i, a in enumerate("xy")},
                               "measured_base_pitch_rad": float(feedback.base_pitch_rad)})
        self._step("kinematics", t_s)
        return self._joints()

    def initial_joint_targets(self) -> dict[str, float]:
        """The kinematics FMU's standing posture after its initialisation (rad, by joint name)."""
        if "kinematics" not in self.fmus:
            raise ConfigError("FmuChain(kinematics=False) has no kinematics FMU")
        return self._joints()

    def _joints(self) -> dict[str, float]:
        from ismpc.fmus.fmi.kinematics_io import JOINT_NAMES

        self.kinematics_outputs = v = self.bus.values("kinematics")
        names = JOINT_NAMES[self.cfg.scenario.robot]
        return {name: float(v[f"q[{i}]"]) for i, name in enumerate(names)}

    def close(self) -> None:
        """Terminate and free the FMU instances."""
        for fmu in self.fmus.values():
            fmu.close()

    def __enter__(self) -> "FmuChain":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

"""Resolved run configuration: robot defaults, then the scenario file, then `--set` overrides."""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.mpc.params import MpcParams
from ismpc.fmus.planner import PlannerParams, hrp4_planner_params, op3_planner_params
from ismpc.robots import RobotSpec, load_robot
from ismpc.orchestrator.scenario.types import Scenario

_PLANNER_DEFAULTS = {"hrp4": hrp4_planner_params, "op3": op3_planner_params}


@dataclass(frozen=True)
class PlantConfig:
    """PyBullet plant settings (scenario key `plant`)."""

    physics_rate_hz: float = 1000.0
    friction: float = 1.0
    gui: bool = False
    solver_iterations: int = 20
    com_filter_gain: float = 0.0   # MPC state = prediction + gain (measured - prediction), per tick
    flight_com_z_gain: float = 0.0  # in a flight no sole touches: the MPC's z, vz pulled to the measured by this gain
    running_stance_vz_gain: float = 0.6  # single support of a running step: the MPC's vz pulled to the measured
    flight_com_vx_gain: float = 0.0  # in a flight no sole touches: the MPC's vx pulled to the measured by this gain
    flight_com_vy_gain: float = 1.0  # the same for vy (on: a push in a flight reaches the MPC)
    flight_attitude_gain: float = 1.0  # in a flight: the kinematics' sole targets turned against the measured base pitch
    walking_com_velocity_gain: float = 0.3  # no running step in the MPC's window: the MPC's vx, vy pulled to the measured
    walking_velocity_band_mps: float = 0.05  # ... by what of the error exceeds this band (the estimate's noise)
    mass_scale: float = 1.0          # every link's mass and inertia in PyBullet times this (the controllers keep the URDF's)
    trunk_com_offset_m: float = 0.0  # the trunk's CoM moved along its x axis in PyBullet (m)
    push_time_shift_s: float = 0.0   # added to every push's t_s (s)
    sensor_noise: bool = False       # white noise on the sensors (plant/sensors.py NOISE_STD), seeded by the scenario's seed
    sensor_delay_ticks: int = 0      # the sensor readings reach the estimator this many control periods late

    def shifted_pushes(self, pushes) -> list:
        """The scenario's pushes with push_time_shift_s added to their t_s (not before 0 s)."""
        if self.push_time_shift_s == 0:
            return list(pushes)
        return [replace(p, t_s=max(0.0, p.t_s + self.push_time_shift_s)) for p in pushes]


@dataclass(frozen=True)
class RunConfig:
    scenario: Scenario
    robot: RobotSpec
    mpc: MpcParams
    planner: PlannerParams
    plant: PlantConfig
    swing_height_m: float
    extra: dict[str, Any] = field(default_factory=dict)


def resolve(scenario: Scenario, gui: bool | None = None) -> RunConfig:
    robot = load_robot(scenario.robot)
    mpc = robot.mpc_params().with_overrides(dict(scenario.mpc))
    planner_over = dict(robot.planner)
    planner_over.update({k: v for k, v in scenario.planner.items() if k != "swing_height_m"})
    if scenario.com_height_m is not None:
        planner_over["com_height_m"] = scenario.com_height_m
    planner_over["foot_length_m"] = robot.foot_length_m
    planner_over["foot_width_m"] = robot.foot_width_m
    planner_over.setdefault("time_quantum_s", mpc.delta_s)
    # the planner stops before terrain the MPC's bounds exclude (fmus/planner/reach.py)
    planner_over.setdefault("max_step_height_m", mpc.kin_max_step_height_m)
    planner_over.setdefault("friction_coefficient", mpc.friction_coefficient)
    # the plan is extended at each touchdown: it must reach one step past the MPC's preview
    planner_over.setdefault("preview_horizon_s", mpc.preview_horizon_s + 1.5)
    planner = _PLANNER_DEFAULTS[scenario.robot]().with_overrides(planner_over)
    # the kinematic box of eq. (15) is centred on the planner's lateral foot distance
    mpc = mpc.with_overrides({"lateral_displacement_m": planner.foot_distance_m}) \
        if "lateral_displacement_m" not in scenario.mpc else mpc
    plant_over = dict(scenario.plant)
    if gui is not None:
        plant_over["gui"] = gui
    try:
        plant = PlantConfig(**plant_over)
    except TypeError as exc:
        raise ConfigError(f"plant: {exc}") from exc
    swing = float(scenario.planner.get("swing_height_m", 0.06 if scenario.robot == "hrp4" else 0.03))
    return RunConfig(scenario, robot, mpc, planner, plant, swing)

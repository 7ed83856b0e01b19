"""Fast running in PyBullet: HRP-4 commanded to 1.6 m/s on flat ground (the sweep-speed scenario).

Through run_scenario(..., plant="pybullet", controllers="inprocess"), friction 1. With the MPC
open loop (plant.flight_com_z_gain and plant.running_stance_vz_gain 0) the robot's take-off is
faster upward than the MPC's, its apex higher, and every landing comes 70-80 ms after the plan's:
it runs at about 0.87 of the command (0.78 before the heading correction, when it also ran off
its line). With the sweep's flight re-sync (0.3) and the default vertical velocity feedback on
running stances (0.6) the MPC plans each stance and flight from the vertical motion the robot
really has, and the robot runs at about 0.96 of the command.
"""
from __future__ import annotations

from ismpc.orchestrator.runner import run_scenario
from ismpc.orchestrator.scenario import parse_scenario
from ismpc.orchestrator.sweep import DISTANCE_M, run_steady_speed_mps, sweep_scenario_yaml

SPEED_MPS = 1.6


def _run(tmp_path, *overrides):
    scenario = parse_scenario(sweep_scenario_yaml(SPEED_MPS), "<sweep>", list(overrides))
    result = run_scenario(scenario, runs_dir=tmp_path, plant="pybullet", controllers="inprocess")
    m = result.summary["metrics"]
    return m, run_steady_speed_mps(str(result.run_dir), m["fell_at_s"] is not None)


def test_vertical_feedback_keeps_a_fast_run_near_its_command(tmp_path):
    on, steady_on = _run(tmp_path / "on")
    assert on["fell_at_s"] is None and on["progress_m"] >= DISTANCE_M
    assert steady_on >= 0.93 * SPEED_MPS, steady_on             # measured 1.54 m/s
    assert on["flights_airborne"] + on["flights_landed_early"] >= 0.95 * on["flights"], on
    off, steady_off = _run(tmp_path / "off", "plant.flight_com_z_gain=0", "plant.running_stance_vz_gain=0")
    assert off["fell_at_s"] is None
    assert steady_off <= 0.9 * SPEED_MPS, steady_off            # measured 1.39 m/s

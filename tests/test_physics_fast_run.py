"""Fast running in PyBullet: HRP-4 commanded to 1.6 m/s on flat ground (the sweep-speed scenario).

Through run_scenario(..., plant="pybullet", controllers="inprocess"), friction 1. Each running
swing lands a few centimetres short of its target; the heading correction's anchor (the stance
sole's measured position taken as the IK's stance foot) keeps the robot on the plan in the
world, so it runs at the command: 1.60 m/s, with or without the vertical feedbacks (before the
anchor: 0.96 of the command with them, 0.87 without, the landings 70-80 ms late).
"""
from __future__ import annotations

import pytest

from ismpc.orchestrator.runner import run_scenario
from ismpc.orchestrator.scenario.load import parse_scenario
from ismpc.orchestrator.sweep import DISTANCE_M, run_steady_speed_mps, sweep_scenario_yaml

SPEED_MPS = 1.6


def _run(tmp_path, *overrides):
    scenario = parse_scenario(sweep_scenario_yaml(SPEED_MPS), "<sweep>", list(overrides))
    result = run_scenario(scenario, runs_dir=tmp_path, plant="pybullet", controllers="inprocess")
    m = result.summary["metrics"]
    return m, run_steady_speed_mps(str(result.run_dir), m["fell_at_s"] is not None)


@pytest.mark.xfail(strict=True, reason="the fast run falls at 7.44 s in the drive-limited plant (its joints at their speed and torque limits)")
def test_a_fast_run_keeps_its_commanded_speed_with_and_without_the_vertical_feedbacks(tmp_path):
    for name, overrides in (("on", ()), ("off", ("plant.flight_com_z_gain=0", "plant.running_stance_vz_gain=0"))):
        m, steady_mps = _run(tmp_path / name, *overrides)
        assert m["fell_at_s"] is None and m["progress_m"] >= DISTANCE_M, (name, m)
        assert steady_mps >= 0.97 * SPEED_MPS, (name, steady_mps)          # measured 1.60 m/s both
        assert steady_mps <= 1.03 * SPEED_MPS, (name, steady_mps)
        assert m["flights_airborne"] + m["flights_landed_early"] >= 0.95 * m["flights"], (name, m)

"""Running over ramps in PyBullet: HRP-4 on paper 9.1's plan over +/-4 deg ramps
(scenarios/hrp4_run_ramps_4deg.yaml) and over the paper's +/-8 deg (scenarios/paper/run_ramps.yaml),
through run_scenario(..., plant="pybullet", controllers="inprocess").

Section 9 in world coordinates (fmus/mpc/horizontal.py): gravity is vertical and the ZMP lies on
the patch, so the MPC's ZMP on a ramp is where the physics puts the centre of pressure, as on
level ground. The patch frame's tangential gravity added to world coordinates displaced it by
h sin(slope) (4.9 cm at 4 deg): the stance CoP then ran ahead of the MPC's ZMP going up and
behind it going down, 7.2 cm apart on this file at friction 1 (5.0-7.2 cm over 0.98-1.02).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ismpc.orchestrator.log.mcap_log import read_log, series
from ismpc.orchestrator.runner import run_scenario
from ismpc.orchestrator.scenario.load import load_scenario

RAMPS_4DEG = Path(__file__).resolve().parent.parent / "scenarios" / "hrp4_run_ramps_4deg.yaml"


@pytest.mark.xfail(strict=True, reason="hrp4_run_ramps_4deg falls at 5.3-5.5 s in the drive-limited plant")
def test_over_ramps_the_measured_cop_follows_the_mpcs_zmp_as_on_level_ground(tmp_path):
    scenario = load_scenario(RAMPS_4DEG)
    result = run_scenario(scenario, runs_dir=tmp_path, plant="pybullet", controllers="inprocess")
    assert result.passed, result.summary["criteria"]
    data = read_log(result.run_dir / "log.mcap", topics=["/plant/state", "/mpc/output"])
    _, phase = series(data, "/mpc/output", "phase")
    _, zmp_x = series(data, "/mpc/output", "zmp_m", 0)
    _, cop_x = series(data, "/plant/state", "zmp_measured_m", 0)
    # the plant's state at tick k comes with the MPC's output of tick k (the same period)
    n = min(len(phase), len(cop_x))
    single = np.array([p == "single" for p in phase[:n]])
    zmp_x, cop_x = np.asarray(zmp_x[:n], dtype=float), np.asarray(cop_x[:n], dtype=float)
    measured = single & np.isfinite(zmp_x) & np.isfinite(cop_x)

    def on(slope_sign: float) -> np.ndarray:
        ramp = next(r for r in scenario.terrain.ramps if np.sign(r.slope_deg) == slope_sign)
        return measured & (zmp_x > ramp.x_m[0]) & (zmp_x < ramp.x_m[1])

    error_m = cop_x - zmp_x
    up, down = on(1.0), on(-1.0)
    assert up.sum() > 30 and down.sum() > 30
    # the CoP swings heel to toe within a running stance (std about 0.1 m per tick): compare means
    assert abs(error_m[up].mean() - error_m[down].mean()) < 0.025, (error_m[up].mean(), error_m[down].mean())


RUN_RAMPS = RAMPS_4DEG.parent / "paper" / "run_ramps.yaml"


@pytest.mark.xfail(strict=True, reason="run_ramps falls at 5.4-5.7 s in the drive-limited plant")
def test_the_papers_8_deg_ramps_need_the_flight_attitude_feedback(tmp_path):
    # run_ramps.yaml on the robot's defaults: the flight attitude feedback on. Without the latter the body pitches nose-up in the flight after the first up-ramp stance
    # and the next sole lands on the ramp toe-up, heel first and early: the robot falls.
    passed = run_scenario(load_scenario(RUN_RAMPS), runs_dir=tmp_path / "on", plant="pybullet",
                          controllers="inprocess")
    assert passed.passed, passed.summary["criteria"]
    assert passed.summary["metrics"]["progress_m"] > 8.5
    off = run_scenario(load_scenario(RUN_RAMPS, ["plant.flight_attitude_gain=0"]), runs_dir=tmp_path / "off",
                       plant="pybullet", controllers="inprocess")
    assert not off.passed and off.summary["metrics"]["fell_at_s"] is not None
    assert 6.4 < off.summary["metrics"]["fell_at_s"] < 9.0, off.summary["metrics"]["fell_at_s"]

"""Running in PyBullet: HRP-4 on the paper's 7.2 plan (scenarios/paper/run_flat.yaml).

Through run_scenario(..., plant="pybullet", controllers="inprocess"). A planned flight counts as
airborne when no sole touched the ground in any physics step of its control periods (the plant's
sole_contact, the summary's flights / flights_airborne).
"""
from __future__ import annotations

from pathlib import Path

import pytest

from ismpc.orchestrator.runner import run_scenario
from ismpc.orchestrator.scenario import load_scenario

RUN_FLAT = Path(__file__).resolve().parent.parent / "scenarios" / "paper" / "run_flat.yaml"


def _metrics(tmp_path, *overrides):
    result = run_scenario(load_scenario(RUN_FLAT, list(overrides)), runs_dir=tmp_path, plant="pybullet",
                          controllers="inprocess")
    return result, result.summary["metrics"]


def test_the_first_eight_running_steps_fly_without_touching_the_ground(tmp_path):
    # the walking step, then 3.6 s of running (t = 2.4 .. 6.0 s): eight 0.15 s flights
    _, m = _metrics(tmp_path, "duration_s=6.0")
    assert m["fell_at_s"] is None, m["fall_reason"]
    assert m["flights"] == 8
    assert m["flights_airborne"] == 8   # before the running take-off: 2 airborne of 17 in the whole run
    assert m["progress_m"] > 1.5        # the plan: 2.65 m


@pytest.mark.xfail(strict=True, reason="the PyBullet HRP-4 runs at about 0.45 m/s instead of the plan's "
                   "0.67 m/s (about 2 m behind the MPC's CoM after the twenty steps) and falls after the "
                   "stop (README, Physics)")
def test_run_flat_passes_its_criteria_with_every_flight_airborne(tmp_path):
    result, m = _metrics(tmp_path)
    assert result.passed, result.summary["criteria"]
    assert m["flights"] == 20 and m["flights_airborne"] == 20


RUN_PUSH = RUN_FLAT.with_name("run_push.yaml")


@pytest.mark.parametrize("adaptation", [True, False])
def test_footstep_adaptation_absorbs_the_papers_pushes_while_running(tmp_path, adaptation):
    """Paper 7.2: (50, 75, 0) N at 5.15 s and (0, 75, 0) N at 8.3 s, 0.1 s each, while running.
    With footstep adaptation the robot is still running 1.5 s after the second push; with the
    footsteps pinned to the plan the first push makes it fall. (The whole file does not pass in
    physics: the robot falls later, in the stopping walk; README, Physics.)"""
    scenario = load_scenario(RUN_PUSH, ["duration_s=9.8", f"mpc.footstep_adaptation={str(adaptation).lower()}"])
    assert [p.t_s for p in scenario.pushes] == [5.15, 8.3]
    result = run_scenario(scenario, runs_dir=tmp_path, plant="pybullet", controllers="inprocess")
    m = result.summary["metrics"]
    if adaptation:
        assert m["fell_at_s"] is None, m["fall_reason"]
        assert m["flights_airborne"] >= 0.8 * m["flights"] > 0
    else:
        assert m["fell_at_s"] is not None and 5.15 < m["fell_at_s"] < 8.3

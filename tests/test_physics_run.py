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


@pytest.mark.parametrize("friction", [0.99, 1.0, 1.01])
def test_the_first_eight_running_steps_fly_without_a_fall(tmp_path, friction):
    """The walking step, then 3.6 s of running (t = 2.4 .. 6.0 s): eight 0.15 s flights, at
    three ground frictions (the gait is chaotic: the whole run's outcome changes with a 1 %
    friction change or a 1e-12 m change of the MPC's outputs, its first eight steps do not).
    A running swing lands with the body's falling velocity and takes off with its rising one;
    before the take-off fix 2 flights of 17 were airborne in the whole run."""
    _, m = _metrics(tmp_path, "duration_s=6.0", f"plant.friction={friction}")
    assert m["fell_at_s"] is None, m["fall_reason"]
    assert m["flights"] == 8
    assert m["flights_airborne"] >= 7
    assert m["progress_m"] > 1.8        # the plan: 2.65 m


@pytest.mark.xfail(strict=True, reason="the PyBullet HRP-4 runs at about 0.5 m/s instead of the plan's "
                   "0.67 m/s, short of the 6.0 m asked, and falls after the stop (or, at a friction "
                   "1-2 % off, while running; README, Physics)")
def test_run_flat_passes_its_criteria_with_every_flight_airborne(tmp_path):
    result, m = _metrics(tmp_path)
    assert result.passed, result.summary["criteria"]
    assert m["flights"] == 20 and m["flights_airborne"] == 20


RUN_PUSH = RUN_FLAT.with_name("run_push.yaml")
FRICTIONS = (0.98, 0.99, 1.0, 1.01, 1.02)


def test_footstep_adaptation_absorbs_the_papers_pushes_while_running(tmp_path):
    """Paper 7.2: (50, 75, 0) N at 5.15 s and (0, 75, 0) N at 8.3 s, 0.1 s each, while running.
    The gait is chaotic (a friction changed by 1 % changes the outcome), so each case runs at
    five ground frictions: with the footsteps pinned to the plan every run falls after the first
    push; with footstep adaptation some runs are still running 1.5 s after the second push.
    (The whole file does not pass in physics: README, Physics.)"""
    falls = {}
    for adaptation in (True, False):
        for mu in FRICTIONS:
            scenario = load_scenario(RUN_PUSH, ["duration_s=9.8", f"plant.friction={mu}",
                                                f"mpc.footstep_adaptation={str(adaptation).lower()}"])
            assert [p.t_s for p in scenario.pushes] == [5.15, 8.3]
            result = run_scenario(scenario, runs_dir=tmp_path / f"{adaptation}_{mu}", plant="pybullet",
                                  controllers="inprocess")
            falls[adaptation, mu] = result.summary["metrics"]["fell_at_s"]
    pinned = [falls[False, mu] for mu in FRICTIONS]
    assert all(t is not None and t > 5.15 for t in pinned), pinned
    adapted = [falls[True, mu] for mu in FRICTIONS]
    assert sum(t is None for t in adapted) >= 2, adapted

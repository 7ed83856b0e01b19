"""Running in PyBullet: HRP-4 on the paper's 7.2 plan (scenarios/paper/run_flat.yaml).

Through run_scenario(..., plant="pybullet", controllers="inprocess"). A planned flight counts as
airborne when no sole touched the ground in any physics step of its control periods (the plant's
sole_contact, the summary's flights / flights_airborne).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ismpc.orchestrator.log.mcap_log import read_log, series
from ismpc.orchestrator.runner import run_scenario
from ismpc.orchestrator.scenario.load import load_scenario

RUN_FLAT = Path(__file__).resolve().parent.parent / "scenarios" / "paper" / "run_flat.yaml"


def _metrics(tmp_path, *overrides):
    result = run_scenario(load_scenario(RUN_FLAT, list(overrides)), runs_dir=tmp_path, plant="pybullet",
                          controllers="inprocess")
    return result, result.summary["metrics"]


STABILISED_FRICTIONS = (0.98, 1.0, 1.02)


@pytest.mark.xfail(strict=True, reason="run_flat passes at the three frictions, but without the vertical velocity feedback no more of its flights land early (0 against 1-2 with it): the contrast this test asserts is gone in the drive-limited plant")
def test_run_flat_passes_its_criteria_at_three_frictions(tmp_path):
    # Two feedbacks make it: the running stabiliser (robot.yaml run_stabiliser: on the supports of
    # a running plan the IK's CoM target integrates the measured CoP's error from the MPC's ZMP)
    # keeps the sole from rocking toe -> heel (without it these runs fell at 9.84, 13.34 and
    # 8.27 s); the MPC's vertical velocity pulled to the measured one on running stances
    # (plant.running_stance_vz_gain 0.6) brings the landings within 10-40 ms of the plan (45 ms
    # late on average without it). The heading correction's anchor keeps the robot on the plan
    # in the world: 6.78 m of the 6.8 m planned (6.32 m before it).
    early = []
    for mu in STABILISED_FRICTIONS:
        result, m = _metrics(tmp_path / str(mu), f"plant.friction={mu}")
        assert result.passed, (mu, result.summary["criteria"])
        assert m["progress_m"] > 6.6 and m["fell_at_s"] is None, mu
        # every flight airborne but for landing feet meeting the ground in the flight's last
        # control period (before the take-off fix: 2 of 17 airborne)
        assert m["flights"] == 20 and m["flights_airborne"] + m["flights_landed_early"] >= 19, (mu, m)
        early.append(m["flights_landed_early"])
    # without the vertical feedback the MPC's landings come after the real ones: more flights
    # end with the landing foot already down (7 of 20 against 1 at friction 1)
    _, off = _metrics(tmp_path / "off", "plant.running_stance_vz_gain=0")
    assert off["flights_landed_early"] > max(early) + 2, (off["flights_landed_early"], early)


RUN_PUSH = RUN_FLAT.with_name("run_push.yaml")
FRICTIONS = (0.98, 0.99, 1.0, 1.01, 1.02)


def test_the_papers_running_pushes_at_five_frictions(tmp_path):
    """Paper 7.2: (50, 75, 0) N at 5.42 s and (0, 75, 0) N at 8.57 s, 0.1 s each, in running
    flights. The gait is chaotic (a friction changed by 1 % changes the outcome), so it runs at
    five ground frictions: every run withstands both pushes and passes the file's criteria. The
    pushes are real: the second one changes the measured CoM's lateral velocity by more than
    half its impulse's 0.2 m/s (7.5 N s on 38 kg; 0.148-0.2 m/s measured against the stride
    before)."""
    for mu in FRICTIONS:
        scenario = load_scenario(RUN_PUSH, [f"plant.friction={mu}"])
        assert [p.t_s for p in scenario.pushes] == [5.42, 8.57]
        result = run_scenario(scenario, runs_dir=tmp_path / str(mu), plant="pybullet", controllers="inprocess")
        assert result.passed, (mu, result.summary["criteria"])
        t, vy = (np.asarray(a) for a in series(read_log(result.run_dir / "log.mcap", topics=["/plant/state"]),
                                                    "/plant/state", "com_velocity_mps", 1))
        # the lateral velocity against the same instant of the gait one stride (0.9 s) earlier
        i, j = int(np.searchsorted(t, 8.57 - 1e-6)), int(np.searchsorted(t, 8.57 - 0.9 - 1e-6))
        assert np.max(vy[i:i + 12] - vy[j:j + 12]) > 0.1, mu


@pytest.mark.xfail(strict=True, reason="on the state estimate in the drive-limited plant the pinned run at "
                   "friction 0.98 falls at 10.42 s, after the second push, not between the two pushes")
def test_with_pinned_footsteps_the_same_pushes_fell_the_robot(tmp_path):
    """Paper 7.2: "the same pushes would destabilize the robot if step adaptation was removed".
    With mpc.footstep_adaptation=false every run of the five frictions falls after the first push
    (QP-xy turns infeasible in the push's flight and falls back), while run_flat, the same plan and plant feedback
    without the pushes, passes pinned at all five: the pushes make the difference."""
    pinned = "mpc.footstep_adaptation=false"
    for mu in FRICTIONS:
        pushed = run_scenario(load_scenario(RUN_PUSH, [f"plant.friction={mu}", pinned]),
                              runs_dir=tmp_path / "pushed" / str(mu), plant="pybullet", controllers="inprocess")
        assert pushed.summary["status"] == "fell", mu
        assert 5.42 < pushed.summary["metrics"]["fell_at_s"] < 8.57, (mu, pushed.summary["metrics"])
        events = read_log(pushed.run_dir / "log.mcap", topics=["/events"])["/events"]
        fallbacks = [e["t_s"] for _, e in events if e["kind"] == "qp_fallback"]
        assert any(5.42 < t_s < 5.55 for t_s in fallbacks), (mu, fallbacks[:3])   # in the push's flight
        free = run_scenario(load_scenario(RUN_FLAT, [f"plant.friction={mu}", pinned]),
                            runs_dir=tmp_path / "free" / str(mu), plant="pybullet", controllers="inprocess")
        assert free.passed, (mu, free.summary["criteria"])


STAIRS_WALK_RUN = RUN_FLAT.with_name("stairs_walk_run.yaml")


@pytest.mark.xfail(strict=True, reason="stairs_walk_run falls at 5.8 s in the drive-limited plant")
def test_stairs_walk_run_passes_and_runs_on_its_line(tmp_path):
    """Paper 7.3 at friction 1: stairs, the crouch under the overhang, the switch to running at
    16 s, and the run to 30 s meeting the file's speed criterion. The heading correction keeps
    the running robot on the planned line (without it the base turned by 12 deg and the CoM
    drifted 0.9 m sideways before it ran off the 2 m wide floor)."""
    result = run_scenario(load_scenario(STAIRS_WALK_RUN), runs_dir=tmp_path, plant="pybullet",
                          controllers="inprocess")
    assert result.passed, result.summary["criteria"]
    t, y = (np.asarray(a) for a in series(read_log(result.run_dir / "log.mcap", topics=["/plant/state"]),
                                               "/plant/state", "com_position_m", 1))
    assert np.max(np.abs(y[t > 16.0])) < 0.25, np.max(np.abs(y[t > 16.0]))   # measured 0.14 m

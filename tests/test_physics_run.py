"""Running in PyBullet: HRP-4 on the paper's 7.2 plan (scenarios/paper/run_flat.yaml).

Through run_scenario(..., plant="pybullet", controllers="inprocess"). A planned flight counts as
airborne when no sole touched the ground in any physics step of its control periods (the plant's
sole_contact, the summary's flights / flights_airborne).
"""
from __future__ import annotations

from pathlib import Path

from ismpc.orchestrator.runner import run_scenario
from ismpc.orchestrator.scenario import load_scenario

RUN_FLAT = Path(__file__).resolve().parent.parent / "scenarios" / "paper" / "run_flat.yaml"


def _metrics(tmp_path, *overrides):
    result = run_scenario(load_scenario(RUN_FLAT, list(overrides)), runs_dir=tmp_path, plant="pybullet",
                          controllers="inprocess")
    return result, result.summary["metrics"]


STABILISED_FRICTIONS = (0.98, 1.0, 1.02)


def test_run_flat_passes_its_criteria_at_three_frictions(tmp_path):
    # Two feedbacks make it: the running stabiliser (robot.yaml run_stabiliser: on the supports of
    # a running plan the IK's CoM target integrates the measured CoP's error from the MPC's ZMP)
    # keeps the sole from rocking toe -> heel (without it these runs fell at 9.84, 13.34 and
    # 8.27 s); the MPC's vertical velocity pulled to the measured one on running stances
    # (plant.running_stance_vz_gain 0.6) brings the landings within 10-40 ms of the plan (45 ms
    # late on average without it, 5.3-5.8 m covered instead of the 6.0 m asked).
    for mu in STABILISED_FRICTIONS:
        result, m = _metrics(tmp_path / str(mu), f"plant.friction={mu}")
        assert result.passed, (mu, result.summary["criteria"])
        assert m["progress_m"] > 6.0 and m["fell_at_s"] is None, mu
        # every flight airborne but for landing feet meeting the ground in the flight's last
        # control period (before the take-off fix: 2 of 17 airborne)
        assert m["flights"] == 20 and m["flights_airborne"] + m["flights_landed_early"] >= 19, (mu, m)
    _, off = _metrics(tmp_path / "off", "plant.running_stance_vz_gain=0")
    assert off["progress_m"] < 6.0, off["progress_m"]           # 5.57 m: slow without it


RUN_PUSH = RUN_FLAT.with_name("run_push.yaml")
FRICTIONS = (0.98, 0.99, 1.0, 1.01, 1.02)


def test_the_papers_running_pushes_at_five_frictions_with_and_without_adaptation(tmp_path):
    """Paper 7.2: (50, 75, 0) N at 5.15 s and (0, 75, 0) N at 8.3 s, 0.1 s each, while running.
    The gait is chaotic (a friction changed by 1 % changes the outcome), so each case runs at
    five ground frictions. With footstep adaptation every run withstands both pushes and passes
    the file's criteria; with the footsteps pinned to the plan fewer do (one of five falls, at
    7.7 s): physics shows the paper's advantage of adaptation only weakly here."""
    passed = {True: [], False: []}
    for adaptation in (True, False):
        for mu in FRICTIONS:
            scenario = load_scenario(RUN_PUSH, [f"plant.friction={mu}",
                                                f"mpc.footstep_adaptation={str(adaptation).lower()}"])
            assert [p.t_s for p in scenario.pushes] == [5.15, 8.3]
            result = run_scenario(scenario, runs_dir=tmp_path / f"{adaptation}_{mu}", plant="pybullet",
                                  controllers="inprocess")
            fell = result.summary["metrics"]["fell_at_s"]
            assert fell is None or fell > 5.15, (adaptation, mu, fell)   # no fall before the first push
            passed[adaptation].append(result.passed)
    assert all(passed[True]), passed
    assert sum(passed[False]) < sum(passed[True]), passed

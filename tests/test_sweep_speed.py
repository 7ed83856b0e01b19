"""`ismpc sweep-speed`: the top running speed, from the scenarios it builds to the table."""
from __future__ import annotations

import json

import numpy as np
import pytest

from ismpc.cli.main import main
from ismpc.orchestrator.scenario.load import parse_scenario
from ismpc.orchestrator.sweep import (DEFAULT_SPEEDS_MPS, DISTANCE_M, RUN_START_MPS, STEADY_WINDOW_S,
                                      WALK_MPS, WALK_S,
                                      friction_overrides, steady_speed_mps, sweep_result,
                                      sweep_scenario_yaml)


def _scenario(speed_mps, **kw):
    return parse_scenario(sweep_scenario_yaml(speed_mps, **kw), "<sweep>")


def _distance_m(command, duration_s, slowdown=1.0):
    """Distance covered over the run by a robot running at slowdown times the piecewise command."""
    times = [c.t_s for c in command] + [duration_s]
    return slowdown * sum(c.vx_mps * (t1 - c.t_s) for c, t1 in zip(command, times[1:]))


@pytest.mark.parametrize("accel", [0.25, 0.4, 1.0])
@pytest.mark.parametrize("speed", [0.2, 0.8, 1.0, 1.25, 1.6, 2.0])
def test_the_command_rises_to_the_speed_no_faster_than_the_acceleration(speed, accel):
    s = _scenario(speed, accel_mps2=accel)
    t = np.array([c.t_s for c in s.command])
    v = np.array([c.vx_mps for c in s.command])
    assert t[0] == 0.0 and v[0] == min(WALK_MPS, speed)   # walks first
    assert np.all(np.diff(v) > 0.0)                       # never slows down, no repeated entry
    assert v[-1] == pytest.approx(speed, abs=1e-6)        # reaches the speed under test
    if speed > WALK_MPS:                                  # to the running start at WALK_S
        assert t[1] == WALK_S and v[1] == min(RUN_START_MPS, speed)
    # above the running start: never above the ramp from RUN_START_MPS at WALK_S, and each
    # rise at most accel times the time since the previous entry
    assert np.all(v[1:] <= RUN_START_MPS + accel * (t[1:] - WALK_S) + 1e-6)
    assert np.all(np.diff(v[1:]) <= accel * np.diff(t[1:]) + 1e-6)
    # and no slower than the ramp either: the speed is reached within one step of the ramp's time
    assert t[-1] <= WALK_S + max(speed - RUN_START_MPS, 0.0) / accel + 0.4 + 1e-6
    assert s.robot == "hrp4" and s.criteria.no_fall and s.criteria.min_progress_m == DISTANCE_M


@pytest.mark.parametrize("speed", DEFAULT_SPEEDS_MPS)
def test_the_duration_lets_a_robot_25_percent_slow_cover_the_distance_at_the_speed(speed):
    s = _scenario(speed)
    assert _distance_m(s.command, s.duration_s, slowdown=0.75) >= DISTANCE_M
    # the steady-speed window lies where the command is already at the speed
    assert s.duration_s - STEADY_WINDOW_S >= s.command[-1].t_s


def test_the_planner_uses_the_given_t_bar_and_the_frictions_are_overrides():
    s = parse_scenario(sweep_scenario_yaml(1.4, t_bar_s=0.6), "<sweep>", friction_overrides(1.4, 0.97))
    assert s.planner["T_bar_s"] == 0.6 and set(s.planner) == {"T_bar_s"}   # the rest: the robot's
    assert s.plant["friction"] == 0.97 and s.name == "top_speed_1.40mps_mu0.97"
    assert parse_scenario(sweep_scenario_yaml(1.4), "<sweep>").planner["T_bar_s"] == 0.7


def test_set_overrides_reach_every_run(tmp_path, capsys):
    # 3 s of simulated time cannot cover 10 m at 1.25 m/s: the override must fail the speed
    code = main(["sweep-speed", "--plant", "model", "--speeds", "1.25", "--frictions", "1.0",
                 "--set", "duration_s=3.0", "--out", str(tmp_path), "--json"])
    assert code == 0
    row, = json.loads(capsys.readouterr().out)["rows"]
    run, = row["runs"]
    assert not row["passed"] and run["status"] == "completed" and run["progress_m"] < 2.0


def test_steady_speed_is_the_mean_com_speed_over_the_last_window():
    t = np.arange(0.0, 12.0 + 1e-9, 0.002)
    v = np.where(t < 6.0, 0.3, 1.1)                       # 0.3 m/s, then 1.1 m/s
    x = np.concatenate([[0.0], np.cumsum(v[:-1] * np.diff(t))])
    assert steady_speed_mps(t, x) == pytest.approx(1.1, abs=1e-9)
    assert steady_speed_mps(t, x, window_s=8.0) == pytest.approx((0.3 * 2.0 + 1.1 * 6.0) / 8.0, abs=1e-3)
    assert steady_speed_mps(t[:1000], x[:1000]) is None   # 2 s of samples: no 4 s window


def _summary(passed, progress=11.0, fell=None, flights=20, airborne=20):
    return {"passed": passed, "status": "completed" if fell is None else "fell",
            "metrics": {"progress_m": progress, "fell_at_s": fell, "flights": flights,
                        "flights_airborne": airborne}}


def test_a_speed_passes_only_when_every_friction_passes():
    frictions = [0.97, 1.0, 1.03]
    summaries = [_summary(True), _summary(True), _summary(True),                  # 1.0 m/s
                 _summary(True), _summary(False, 3.2, 3.5, 8, 7), _summary(True)]  # 1.4 m/s
    steady = [0.82, 0.80, 0.84, 1.10, None, 1.12]
    r = sweep_result([1.0, 1.4], frictions, summaries, steady)
    assert [row["passed"] for row in r.rows] == [True, False]
    assert [row["runs_passed"] for row in r.rows] == [3, 2]
    assert [run["friction"] for run in r.rows[1]["runs"]] == frictions
    assert r.rows[1]["progress_m"] == 3.2 and r.rows[1]["fell_at_s"] == 3.5
    assert (r.rows[1]["flights_airborne"], r.rows[1]["flights"]) == (47, 48)
    assert r.top_speed_mps == 1.0 and r.top_steady_speed_mps == 0.80   # the slowest of the runs


def test_top_speed_is_the_highest_of_an_unbroken_run_of_passes():
    ok, bad = _summary(True), _summary(False, 3.0, 4.0)
    r = sweep_result([2.0, 1.0, 1.5, 2.5], [1.0], [bad, ok, ok, ok], [None, 0.9, 1.2, 1.9])
    assert [row["speed_mps"] for row in r.rows] == [1.0, 1.5, 2.0, 2.5]
    assert r.top_speed_mps == 1.5 and r.top_steady_speed_mps == 1.2   # 2.5 after a failure does not count
    assert sweep_result([1.0], [1.0], [bad], [None]).top_speed_mps is None
    with pytest.raises(ValueError):
        sweep_result([1.0, 1.5], [1.0, 1.03], [ok, ok], [1.0, 1.0])


def test_sweep_on_the_model_plant_runs_each_friction_at_the_commanded_speed(tmp_path, capsys):
    code = main(["sweep-speed", "--plant", "model", "--speeds", "1.25", "--frictions", "0.97", "1.03",
                 "--out", str(tmp_path), "--json"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    row, = report["rows"]
    assert [run["friction"] for run in row["runs"]] == [0.97, 1.03]
    assert row["passed"] and row["progress_m"] >= DISTANCE_M and row["fell_at_s"] is None
    # the point mass runs at the commanded speed once the command has reached it
    assert row["steady_speed_mps"] == pytest.approx(1.25, abs=0.03)
    assert report["top_speed_mps"] == 1.25 and report["top_steady_speed_mps"] == row["steady_speed_mps"]
    for mu in ("0.97", "1.03"):
        summary = json.loads((tmp_path / f"top_speed_1.25mps_mu{mu}" / "summary.json").read_text())
        assert summary["passed"]


@pytest.mark.parametrize("option, value, named", [
    ("--speeds", "0", "--speeds"), ("--frictions", "-0.5", "--frictions"), ("--frictions", "0", "--frictions"),
    ("--t-bar", "0", "--t-bar"), ("--t-bar", "-0.6", "--t-bar"), ("--accel", "0", "--accel"),
    ("--accel", "-1", "--accel")])
def test_bad_options_are_refused_naming_the_option(option, value, named, capsys):
    assert main(["sweep-speed", "--plant", "model", option, value]) == 2
    err = capsys.readouterr().err
    assert named in err and "must be > 0" in err

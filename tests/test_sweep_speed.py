"""`ismpc sweep-speed`: the top running speed, from the scenarios it builds to the table."""
from __future__ import annotations

import json

from ismpc.cli.main import main
from ismpc.orchestrator.scenario import parse_scenario
from ismpc.orchestrator.sweep import DISTANCE_M, sweep_result, sweep_scenario_yaml


def test_each_speed_is_a_valid_scenario_that_runs_after_a_walk():
    s = parse_scenario(sweep_scenario_yaml(1.25), "<sweep>")
    assert s.robot == "hrp4" and s.criteria.min_progress_m == DISTANCE_M and s.criteria.no_fall
    speeds = [c.vx_mps for c in s.command]
    assert speeds == [0.3, 1.25]
    # enough time to cover the distance at the commanded speed after the walk
    assert s.duration_s > s.command[1].t_s + DISTANCE_M / 1.25


def test_top_speed_is_the_highest_of_an_unbroken_run_of_passes():
    def summary(passed):
        return {"passed": passed, "metrics": {"progress_m": 11.0 if passed else 3.0}}

    r = sweep_result([1.0, 1.5, 2.0, 2.5], [summary(True), summary(True), summary(False), summary(True)])
    assert r.top_speed_mps == 1.5            # 2.5 passing after a failure does not count
    assert [row["passed"] for row in r.rows] == [True, True, False, True]
    assert sweep_result([1.0], [summary(False)]).top_speed_mps is None


def test_sweep_on_the_model_plant_runs_10_m_at_the_papers_speed(tmp_path, capsys):
    code = main(["sweep-speed", "--plant", "model", "--speeds", "1.25", "--out", str(tmp_path), "--json"])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    row, = report["rows"]
    assert row["passed"] and row["progress_m"] >= DISTANCE_M and row["fell_at_s"] is None
    assert 1.1 < row["max_speed_mps"] < 1.4       # the point mass runs at the commanded speed
    assert report["top_speed_mps"] == 1.25
    assert (tmp_path / "top_speed_1.25mps" / "log.mcap").is_file()


def test_bad_speeds_are_refused(capsys):
    assert main(["sweep-speed", "--speeds", "0", "--plant", "model"]) == 2
    assert "speeds must be > 0" in capsys.readouterr().err

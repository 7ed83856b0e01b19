"""Scenario criteria on synthetic runs whose answers are known, and the summary.json shape."""
import json

import numpy as np
import pytest

from ismpc.fmus.common.errors import IsmpcError
from ismpc.orchestrator.scenario.criteria import (CriterionResult, RunRecord, com_x_speed_mps,
                                         evaluate_criteria, flight_counts, flights_landed_early, max_speed_mps,
                                         record_metrics)
from ismpc.orchestrator.scenario.load import Criteria
from ismpc.orchestrator.summary import METRICS, build_summary, write_summary

DT_S = 0.01


def walk(speed_mps=0.5, duration_s=10.0, height_m=0.75, ref_m=None, cmd_mps=None, **kw):
    """CoM moving at constant speed with a small sway, at a constant height."""
    t = np.arange(0.0, duration_s + DT_S / 2, DT_S)
    com = np.column_stack([0.2 + speed_mps * t, 0.05 * np.sin(2 * np.pi * t), np.full_like(t, height_m)])
    ref = np.full_like(t, height_m if ref_m is None else ref_m)
    cmd = np.full_like(t, speed_mps if cmd_mps is None else cmd_mps)
    return RunRecord(t, com, ref, cmd, **kw)


def test_speed_by_finite_differences_is_exact_for_linear_motion():
    rec = walk(0.5)
    np.testing.assert_allclose(com_x_speed_mps(rec), 0.5, atol=1e-12)


def test_no_fall():
    assert evaluate_criteria(Criteria(), walk())["no_fall"] == CriterionResult(True, None, None)
    fell = evaluate_criteria(Criteria(), walk(fell_at_s=4.2, fall_reason="torso touched ground"))
    assert fell["no_fall"].passed is False and fell["no_fall"].value == 4.2
    assert "torso touched ground" in fell["no_fall"].note
    assert "no_fall" not in evaluate_criteria(Criteria(no_fall=False), walk(fell_at_s=1.0))


def test_min_progress():
    # 0.5 m/s for 10 s: 5 m of progress
    ok = evaluate_criteria(Criteria(min_progress_m=4.9), walk(0.5))["min_progress_m"]
    assert ok.passed and ok.value == pytest.approx(5.0) and ok.limit == 4.9
    bad = evaluate_criteria(Criteria(min_progress_m=5.1), walk(0.5))["min_progress_m"]
    assert not bad.passed and bad.value == pytest.approx(5.0)
    # after a fall only the samples up to the fall count: 0.5 m/s * 3 s
    fell = evaluate_criteria(Criteria(min_progress_m=2.0), walk(0.5, fell_at_s=3.0))
    assert fell["min_progress_m"].value == pytest.approx(1.5) and not fell["min_progress_m"].passed


def test_no_overhang_contact_per_tick_and_flag():
    n = len(walk().t_s)
    clear = evaluate_criteria(Criteria(no_overhang_contact=True),
                              walk(overhang_contact=np.zeros(n, bool)))["no_overhang_contact"]
    assert clear.passed and clear.value is None
    touches = np.zeros(n, bool)
    touches[612:640] = True
    hit = evaluate_criteria(Criteria(no_overhang_contact=True),
                            walk(overhang_contact=touches))["no_overhang_contact"]
    assert not hit.passed and hit.value == pytest.approx(6.12)
    assert not evaluate_criteria(Criteria(no_overhang_contact=True),
                                 walk(overhang_contact=True))["no_overhang_contact"].passed
    assert "no_overhang_contact" not in evaluate_criteria(Criteria(), walk(overhang_contact=True))


def test_max_com_height_error():
    rec = walk(height_m=0.75, ref_m=0.72)   # a constant 3 cm error
    ok = evaluate_criteria(Criteria(max_com_height_error_m=0.05), rec)["max_com_height_error_m"]
    assert ok.passed and ok.value == pytest.approx(0.03)
    bad = evaluate_criteria(Criteria(max_com_height_error_m=0.02), rec)["max_com_height_error_m"]
    assert not bad.passed and bad.value == pytest.approx(0.03)
    # a NaN reference (no MPC output yet) is skipped; a 10 cm dip at one tick counts
    ref = rec.com_height_ref_m.copy()
    ref[:50] = np.nan
    com = rec.com_position_m.copy()
    com[300, 2] -= 0.10
    dip = RunRecord(rec.t_s, com, ref, rec.commanded_vx_mps)
    res = evaluate_criteria(Criteria(max_com_height_error_m=0.05), dip)["max_com_height_error_m"]
    assert not res.passed and res.value == pytest.approx(0.07)


def test_max_speed_error_uses_the_last_half():
    # commanded 0.6 m/s, the CoM goes 0.5 m/s: error 0.1 m/s
    rec = walk(0.5, cmd_mps=0.6)
    assert evaluate_criteria(Criteria(max_speed_error_mps=0.15), rec)["max_speed_error_mps"] \
        == CriterionResult(True, pytest.approx(0.1), 0.15)
    assert not evaluate_criteria(Criteria(max_speed_error_mps=0.05), rec)["max_speed_error_mps"].passed
    # a speed-up during the first half does not count: standing 5 s, then 1 m/s as commanded
    t = rec.t_s
    x = np.where(t < 5.0, 0.0, t - 5.0)
    cmd = np.where(t < 5.0, 0.0, 1.0)
    step = RunRecord(t, np.column_stack([x, 0 * t, 0.75 + 0 * t]), 0.75 + 0 * t, cmd)
    res = evaluate_criteria(Criteria(max_speed_error_mps=0.01), step)["max_speed_error_mps"]
    # 501 samples in [5, 10] s; only the kink at t = 5 s has a central difference of 0.5 m/s
    assert res.passed and res.value == pytest.approx(0.5 / 501, rel=1e-9)
    # lagging the command by 0.2 m/s over the second half only
    x_slow = np.where(t < 5.0, t, 5.0 + 0.8 * (t - 5.0))
    slow = RunRecord(t, np.column_stack([x_slow, 0 * t, 0.75 + 0 * t]), 0.75 + 0 * t, 0 * t + 1.0)
    res = evaluate_criteria(Criteria(max_speed_error_mps=0.1), slow)["max_speed_error_mps"]
    assert not res.passed and res.value == pytest.approx(0.2, abs=2e-3)


def test_max_speed_error_without_command_fails_with_a_note():
    rec = walk(cmd_mps=np.nan)
    res = evaluate_criteria(Criteria(max_speed_error_mps=0.1), rec)["max_speed_error_mps"]
    assert not res.passed and res.value is None and "no commanded velocity" in res.note


def test_metrics_from_the_record():
    # 0.5 m/s, then 1.2 m/s for the last 3 s
    t = np.arange(0.0, 10.0 + DT_S / 2, DT_S)
    x = np.where(t < 7.0, 0.5 * t, 3.5 + 1.2 * (t - 7.0))
    rec = RunRecord(t, np.column_stack([x, 0 * t, 0.7 + 0 * t]), 0.7 + 0 * t, 0 * t)
    assert max_speed_mps(rec) == pytest.approx(1.2)
    m = record_metrics(rec)
    assert m["progress_m"] == pytest.approx(7.1) and m["sim_time_s"] == pytest.approx(10.0)
    assert m["fell_at_s"] is None and m["fall_reason"] is None


def test_flights_and_airborne_flights_are_counted_per_flight_phase():
    stance, flight = ["single"] * 4, ["flight"] * 3
    phase = np.array(stance + flight + stance + flight + stance + flight + ["single"], dtype=object)
    t = DT_S * np.arange(len(phase))
    contact = phase != "flight"
    contact[len(stance) * 2 + len(flight) + 1] = True      # the second flight touches the ground once
    com = np.column_stack([t, 0 * t, 0.7 + 0 * t])
    rec = RunRecord(t, com, 0.7 + 0 * t, np.nan * t, phase=phase, sole_contact=contact)
    assert flight_counts(rec) == (3, 2)
    assert record_metrics(rec)["flights"] == 3 and record_metrics(rec)["flights_airborne"] == 2
    assert flights_landed_early(rec) == 0          # that touch was mid-flight
    # the third flight's landing foot meets the ground in its last tick: landed early, not airborne
    contact[len(stance) * 3 + len(flight) * 3 - 1] = True
    rec = RunRecord(t, com, 0.7 + 0 * t, np.nan * t, phase=phase, sole_contact=contact)
    assert flight_counts(rec) == (3, 1) and flights_landed_early(rec) == 1
    assert record_metrics(rec)["flights_landed_early"] == 1
    # a fall in the second flight: only the flights started before it count
    fell = RunRecord(t, com, 0.7 + 0 * t, np.nan * t, fell_at_s=t[len(stance) * 2 + len(flight)],
                     phase=phase, sole_contact=contact)
    assert record_metrics(fell)["flights"] == 2
    # no contact data (the model plant), no phases
    assert flight_counts(RunRecord(t, com, 0.7 + 0 * t, np.nan * t, phase=phase)) == (3, None)
    assert flight_counts(RunRecord(t, com, 0.7 + 0 * t, np.nan * t)) == (None, None)


def test_the_airborne_fraction_and_its_criterion():
    stance, flight = ["single"] * 4, ["flight"] * 3
    phase = np.array((stance + flight) * 4 + stance, dtype=object)
    t = DT_S * np.arange(len(phase))
    contact = phase != "flight"
    contact[len(stance) + 1] = True                  # the first of the four flights touches down
    com = np.column_stack([t, 0 * t, 0.7 + 0 * t])
    rec = RunRecord(t, com, 0.7 + 0 * t, np.nan * t, phase=phase, sole_contact=contact)
    assert record_metrics(rec)["flights_airborne_fraction"] == pytest.approx(3 / 4)
    ok = evaluate_criteria(Criteria(min_airborne_fraction=0.75), rec)["min_airborne_fraction"]
    short = evaluate_criteria(Criteria(min_airborne_fraction=0.8), rec)["min_airborne_fraction"]
    assert (ok.passed, ok.value, short.passed) == (True, pytest.approx(0.75), False)
    # the model plant has no contacts: nothing measured, the criterion does not fail the run
    model = RunRecord(t, com, 0.7 + 0 * t, np.nan * t, phase=phase)
    assert record_metrics(model)["flights_airborne_fraction"] is None
    assert evaluate_criteria(Criteria(min_airborne_fraction=0.8), model)["min_airborne_fraction"].passed
    # a walk plans no flight: the criterion cannot hold
    walk_rec = RunRecord(t, com, 0.7 + 0 * t, np.nan * t, phase=np.array(["single"] * len(t), dtype=object),
                         sole_contact=np.ones(len(t), bool))
    assert not evaluate_criteria(Criteria(min_airborne_fraction=0.5), walk_rec)["min_airborne_fraction"].passed


def test_record_shapes_are_checked():
    t = np.arange(5.0)
    with pytest.raises(IsmpcError, match=r"com_position_m has shape \(5, 2\), expected \(5, 3\)"):
        RunRecord(t, np.zeros((5, 2)), np.zeros(5), np.zeros(5))
    with pytest.raises(IsmpcError, match="overhang_contact"):
        RunRecord(t, np.zeros((5, 3)), np.zeros(5), np.zeros(5), overhang_contact=np.zeros(4, bool))


def test_summary_shape_matches_scenarios_md(tmp_path):
    results = evaluate_criteria(Criteria(min_progress_m=6.0), walk(0.72))
    metrics = {"sim_time_s": 10.0, "wall_time_s": 4.0, "real_time_factor": np.float64(2.5),
               "progress_m": results["min_progress_m"].value, "max_speed_mps": 0.72,
               "fell_at_s": None, "mpc_tick_ms_median": 0.4, "qp_failures": np.int64(0)}
    summary = build_summary("stairs-walk-run", results, metrics)
    assert summary == {
        "name": "stairs-walk-run", "passed": True,
        "criteria": {"no_fall": {"passed": True, "value": None, "limit": None},
                     "min_progress_m": {"passed": True, "value": pytest.approx(7.2), "limit": 6.0}},
        "metrics": {"sim_time_s": 10.0, "wall_time_s": 4.0, "real_time_factor": 2.5,
                    "progress_m": pytest.approx(7.2), "max_speed_mps": 0.72, "fell_at_s": None,
                    "mpc_tick_ms_median": 0.4, "qp_failures": 0, "flights": None, "flights_airborne": None,
                    "flights_landed_early": None, "flights_airborne_fraction": None,
                    "fall_reason": None, "peak_joint_speed_ratio": None, "peak_joint_speed_joint": None,
                    "peak_joint_torque_ratio": None, "peak_joint_torque_joint": None,
                    "peak_joint_power_W": None, "peak_joint_power_joint": None,
                    "zero_force_support_fraction": None, "zero_force_walking_support_fraction": None,
                    "zero_force_running_support_fraction": None, "grf_tracking_rms_N": None,
                    "estimator_com_error_rms_m": None, "estimator_com_error_max_m": None,
                    "estimator_com_velocity_error_rms_mps": None,
                    "estimator_com_velocity_error_max_mps": None},
    }
    assert list(summary["metrics"]) == list(METRICS)
    path = write_summary(tmp_path / "runs" / "stairs-walk-run", summary)
    assert path.name == "summary.json"
    assert json.loads(path.read_text()) == json.loads(json.dumps(summary))
    assert [p.name for p in path.parent.iterdir()] == ["summary.json"]   # no temporary left


def test_summary_fails_when_a_criterion_fails_and_has_no_nan(tmp_path):
    results = evaluate_criteria(Criteria(min_progress_m=6.0), walk(0.5, fell_at_s=2.0))
    summary = build_summary("x", results, {"real_time_factor": float("nan"), "extra_m": 1.0})
    assert summary["passed"] is False
    assert summary["criteria"]["no_fall"] == {"passed": False, "value": 2.0, "limit": None}
    assert summary["metrics"]["real_time_factor"] is None and summary["metrics"]["extra_m"] == 1.0
    assert summary["metrics"]["wall_time_s"] is None
    write_summary(tmp_path, summary)   # strict JSON: would raise on NaN
    # rewriting replaces the file whole
    write_summary(tmp_path, build_summary("x", {}, {}))
    assert json.loads((tmp_path / "summary.json").read_text())["passed"] is True

"""Every scenario file through the real `ismpc run` entry point, on the MPC's own model."""
import json
from pathlib import Path

import pytest

from ismpc.cli.main import main
from ismpc.orchestrator.log.mcap_log import read_log

ROOT = Path(__file__).resolve().parents[1]
FILES = sorted((ROOT / "scenarios").rglob("*.yaml"))


def test_there_are_scenarios():
    assert len(FILES) >= 12


# general scenarios (scenarios/general/) the IS-MPC does not yet take on its own model, as measured
FAILS_ON_MODEL = {
    "hrp4_walk_push_lateral": "(0, 100, 0) N for 0.1 s: QP-xy infeasible, the CoM leaves the support "
                              "footstep at 6.22 s ((0, 60, 0) N, hrp4_push_walk, passes)",
    "op3_walk_push": "(0, 8, 0) N for 0.1 s: QP-xy infeasible, the CoM leaves the support footstep at 6.8 s",
}


def _model_case(path):
    reason = FAILS_ON_MODEL.get(path.stem)
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(path, marks=marks, id=str(path.relative_to(ROOT / "scenarios")))


@pytest.mark.parametrize("path", [_model_case(p) for p in FILES])
def test_scenario_passes_on_the_model_plant(path, tmp_path, capsys):
    code = main(["run", str(path), "--plant", "model", "--out", str(tmp_path), "--no-plots", "--json"])
    summaries = json.loads(capsys.readouterr().out)
    assert code == 0, json.dumps(summaries, indent=1)
    (summary,) = summaries
    assert summary["passed"] and summary["status"] == "completed"
    log = read_log(Path(summary["run_dir"]) / "log.mcap", topics=["/mpc/output"])
    assert len(log["/mpc/output"]) > 10


def test_default_scenario_and_exit_codes(tmp_path, capsys):
    assert main(["run", "--plant", "model", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "hrp4-walk-flat" in out and "outputs in" in out
    run_dir = tmp_path / "hrp4-walk-flat"
    assert {"summary.json", "log.mcap", "com_zmp_xy.png", "com_height.png", "vertical_grf.png",
            "sagittal_velocity.png"} <= {p.name for p in run_dir.iterdir()}
    # a criterion that cannot be met: exit 1, the summary says which
    assert main(["run", "--plant", "model", "--out", str(tmp_path), "--no-plots",
                 "--set", "criteria.min_progress_m=50", "--set", "duration_s=2"]) == 1
    s = json.loads((run_dir / "summary.json").read_text())
    assert s["criteria"]["min_progress_m"] == {"passed": False, "value": pytest.approx(s["metrics"]["progress_m"]),
                                               "limit": 50.0}
    # invalid input: exit 2, nothing simulated
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: hrp5\nduration_s: 1\ncommand: [{t_s: 0, vx_mps: 0.1}]\n")
    assert main(["run", str(bad), "--plant", "model", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml:1: robot:" in err
    assert not (tmp_path / "x").exists()


def test_batch_in_parallel_writes_junit(tmp_path, capsys):
    files = [str(ROOT / "scenarios" / "paper" / "walk_variable_height.yaml"),
             str(ROOT / "scenarios" / "paper" / "run_flat.yaml")]
    junit = tmp_path / "junit.xml"
    code = main(["run", *files, "--plant", "model", "--jobs", "2", "--out", str(tmp_path), "--no-plots",
                 "--set", "duration_s=3", "--set", "criteria.min_progress_m=0.1", "--json",
                 "--junit", str(junit)])
    summaries = json.loads(capsys.readouterr().out)
    assert [s["name"] for s in summaries] == ["walk_variable_height", "run_flat"]
    import xml.etree.ElementTree as ET

    suite = ET.parse(junit).getroot()
    assert suite.get("tests") == "2"
    failed = [s["name"] for s in summaries if not s["passed"]]
    assert int(suite.get("failures")) == len(failed)
    assert {c.get("name") for c in suite.iter("testcase") if c.find("failure") is not None} == set(failed)
    assert code == (1 if failed else 0)


def test_run_push_is_absorbed_only_with_footstep_adaptation(tmp_path, capsys):
    path = str(ROOT / "scenarios" / "paper" / "run_push.yaml")
    assert main(["run", path, "--plant", "model", "--out", str(tmp_path / "a"), "--no-plots"]) == 0
    assert main(["run", path, "--plant", "model", "--out", str(tmp_path / "b"), "--no-plots",
                 "--set", "mpc.footstep_adaptation=false"]) == 1
    s = json.loads((tmp_path / "b" / "run_push" / "summary.json").read_text())
    assert s["status"] == "fell" and not s["criteria"]["no_fall"]["passed"]
    assert 5.42 < s["metrics"]["fell_at_s"] < 12.0           # after the first push
    events = read_log(tmp_path / "b" / "run_push" / "log.mcap", topics=["/events"])["/events"]
    kinds = [e["kind"] for _, e in events]
    assert kinds.count("push") >= 1 and "fall" in kinds and kinds[-1] == "run_end"


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_stopped_run_leaves_a_valid_log_and_a_summary_saying_why(tmp_path, sig):
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-m", "ismpc.cli.main", "run", "--plant", "model",
                             "--out", str(tmp_path), "--no-plots", "--set", "duration_s=120"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    log_path = tmp_path / "hrp4-walk-flat" / "log.mcap"
    deadline = time.time() + 60
    while (not log_path.exists() or log_path.stat().st_size < 200_000) and time.time() < deadline:
        time.sleep(0.2)
    proc.send_signal(getattr(signal, sig))
    proc.communicate(timeout=60)
    assert proc.returncode == 1
    s = json.loads((tmp_path / "hrp4-walk-flat" / "summary.json").read_text())
    assert s["status"] == "interrupted" and sig in s["reason"] and not s["passed"]
    assert 0 < s["metrics"]["sim_time_s"] < 120
    log = read_log(log_path)                      # has its footer: read without recovery
    assert len(log["/mpc/output"]) == pytest.approx(s["metrics"]["sim_time_s"] / 0.01, abs=1)
    assert log["/events"][-1][1]["kind"] == "run_end"

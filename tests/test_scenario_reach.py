"""Answers before a fall: `ismpc validate` warns about terrain the robot cannot take and commands
beyond its speed range (exit 0), rejects timing that cannot run (exit 2), and a run stops before
such terrain with an event and a summary that say why."""
import json
from pathlib import Path

import pytest
from mcap.reader import make_reader

from ismpc.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
WALK = "robot: hrp4\nduration_s: {d}\ncommand:\n  - {{t_s: 0.0, vx_mps: 0.3}}\n"
RISER = WALK + ("terrain:\n  patches:\n    - {{x_m: [-1.0, 1.5], y_m: [-1.5, 1.5], z_m: 0.0}}\n"
                "    - {{x_m: [1.5, 3.0], y_m: [-1.5, 1.5], z_m: 1.0}}\n")
OVERHANG = WALK + "terrain:\n  overhangs:\n    - {{x_m: [1.5, 2.5], y_m: [-1.5, 1.5], z_m: [0.3, 0.5]}}\n"
RAMP = WALK + ("terrain:\n  ramps:\n    - {{x_m: [1.5, 3.0], y_m: [-1.5, 1.5], z_m: 0.0, slope_deg: 20}}\n"
               "plant: {{friction: 0.3}}\nmpc: {{friction_coefficient: 0.3}}\n")


def _file(tmp_path, name, text):
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("name, text, line, key, words", [
    ("riser", RISER, 8, "terrain.patches[1]", "a riser of 1.000 m"),
    ("overhang", OVERHANG, 7, "terrain.overhangs[0]", "below the lowest crouch 0.500 m"),
    ("ramp", RAMP, 7, "terrain.ramps[0]", "ramp of 20.0 deg"),
])
def test_validate_warns_about_terrain_the_robot_cannot_take(tmp_path, capsys, name, text, line, key, words):
    path = _file(tmp_path, name, text.format(d=8.0))
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith(f"{path}:{line}: {key}: warning: ") and words in out[0]
    assert out[-1].startswith(f"{path}: valid (")


def test_validate_warns_about_a_ramp_steeper_than_the_ground_friction(tmp_path, capsys):
    path = _file(tmp_path, "ramp", RAMP.format(d=8.0))
    main(["validate", str(path)])
    assert (f"{path}:7: terrain.ramps[0].slope_deg: warning: 20 deg is steeper than the ground's "
            f"friction 0.3 holds") in capsys.readouterr().out


def test_validate_warns_about_commands_beyond_the_speed_range(tmp_path, capsys):
    fast = _file(tmp_path, "fast", WALK.format(d=5) + "  - {t_s: 2.0, vx_mps: 50}\n")
    assert main(["validate", str(fast)]) == 0
    out = capsys.readouterr().out
    assert f"{fast}:5: command[1].vx_mps: warning: 50 m/s is beyond hrp4's speed range (up to 2.70 m/s" in out
    # OP3 has no measured top speed: its range is the longest walking step's speed
    op3 = _file(tmp_path, "op3", WALK.format(d=5).replace("hrp4", "op3"))
    assert main(["validate", "--set", "command[0].vx_mps=0.5", str(op3)]) == 0
    assert "beyond op3's speed range (up to 0.38 m/s, the longest walking step" in capsys.readouterr().out


def test_shipped_scenarios_validate_without_warnings(capsys):
    files = sorted(str(p) for p in (ROOT / "scenarios").rglob("*.yaml"))
    assert main(["validate", *files]) == 0
    assert "warning" not in capsys.readouterr().out


@pytest.mark.parametrize("overrides, key", [
    (["mpc.delta_s=0.0001"], "mpc.delta_s"),
    (["mpc.delta_s=0.0105"], "mpc.delta_s"),
    (["plant.physics_rate_hz=330"], "plant.physics_rate_hz"),
    (["pushes=[{t_s: 1.0, duration_s: 0.0105, force_N: [10, 0, 0]}]"], "pushes[0].duration_s"),
])
def test_timing_that_cannot_run_is_rejected(tmp_path, capsys, overrides, key):
    path = _file(tmp_path, "walk", WALK.format(d=2))
    args = [a for o in overrides for a in ("--set", o)]
    assert main(["validate", str(path), *args]) == 2
    out = capsys.readouterr().out
    assert f"{key}: " in out and "whole number of physics steps" in out
    assert main(["run", str(path), "--plant", "model", "--out", str(tmp_path / "runs"), *args]) == 2
    assert not (tmp_path / "runs").exists()     # nothing simulated
    assert main(["validate", str(path), "--set", "mpc.delta_s=0.005"]) == 0   # 5 physics steps


def test_a_listed_footstep_off_the_ground_cannot_run(tmp_path, capsys):
    path = _file(tmp_path, "off", "robot: hrp4\nduration_s: 4\nterrain:\n  patches:\n"
                 "    - {x_m: [-1, 1], y_m: [-1, 1], z_m: 0}\nfootsteps:\n"
                 "  - {x_m: 2.0, y_m: 0.1, single_support_s: 0.5, transition_s: 0.2, mode: walk}\n")
    assert main(["validate", str(path)]) == 2
    assert "the scenario cannot run: footsteps[0] at (2.000, 0.100) m" in capsys.readouterr().out


def _events(log_path, kind):
    with open(log_path, "rb") as f:
        return [json.loads(m.data) for _, ch, m in make_reader(f).iter_messages(topics=["/events"])
                if json.loads(m.data)["kind"] == kind]


@pytest.mark.parametrize("controllers", ["inprocess", "fmu"])
def test_a_run_stops_before_a_riser_and_says_so(tmp_path, capsys, controllers):
    path = _file(tmp_path, "riser", RISER.format(d=7.0))
    out = tmp_path / "runs"
    assert main(["run", str(path), "--plant", "model", "--controllers", controllers, "--no-plots",
                 "--out", str(out)]) == 0
    summary = json.loads((out / "riser" / "summary.json").read_text())
    stops = summary["terrain_stops"]
    assert stops and stops[0]["kind"] == "riser" and stops[0]["value"] == pytest.approx(1.0)
    assert summary["reason"] == stops[0]["message"]
    # the robot stays before the wall at x = 1.5 m and stands there
    assert summary["metrics"]["progress_m"] < 1.5
    events = _events(out / "riser" / "log.mcap", "terrain_stop")
    assert [e["data"]["kind"] for e in events] == [s["kind"] for s in stops]
    assert events[0]["detail"] == stops[0]["message"]


def test_the_fmu_and_in_process_routes_report_the_same_stops(tmp_path, capsys):
    path = _file(tmp_path, "riser", RISER.format(d=7.0))
    runs = {}
    for controllers in ("inprocess", "fmu"):
        out = tmp_path / controllers
        main(["run", str(path), "--plant", "model", "--controllers", controllers, "--no-plots", "--out", str(out)])
        runs[controllers] = [(s["kind"], round(s["x_m"], 3), s["value"], s["limit"])
                             for s in json.loads((out / "riser" / "summary.json").read_text())["terrain_stops"]]
    # the same stops, where and why (planner.fmu replans every step, so it may tell them sooner)
    assert runs["fmu"] == runs["inprocess"] and runs["fmu"]


def test_hrp4_stands_before_a_1m_riser_in_physics(tmp_path, capsys):
    path = _file(tmp_path, "riser", RISER.format(d=7.0))
    out = tmp_path / "runs"
    assert main(["run", str(path), "--controllers", "inprocess", "--no-plots", "--out", str(out)]) == 0
    summary = json.loads((out / "riser" / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["metrics"]["fell_at_s"] is None
    assert summary["terrain_stops"][0]["kind"] == "riser"

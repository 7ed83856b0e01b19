"""`ismpc robustness`: the perturbation sets, FILE x perturbation expansion, the pass-rate math,
the table and JSON, invalid input; the perturbation keys' effect (PyBullet masses, the trunk's
CoM, push times); a small real bench on the model plant through the CLI."""
from __future__ import annotations

import json
import os
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from ismpc.cli.main import main
from ismpc.orchestrator.config import PlantConfig, resolve
from ismpc.orchestrator.log.mcap_log import read_log
from ismpc.orchestrator.plant import PybulletPlant
from ismpc.orchestrator.plant.model_error import trunk_links, trunk_mass_kg
from ismpc.orchestrator.plant.robot import whole_body_com
from ismpc.orchestrator.robustness import PERTURBATIONS, SETS, select
from ismpc.orchestrator.robustness.bench import BenchRun, aggregate, exit_code, expand, format_report, run_record
from ismpc.orchestrator.robustness.perturbations import TABLE, markdown_table
from ismpc.orchestrator.scenario.keys import iter_keys
from ismpc.orchestrator.scenario.load import load_scenario
from ismpc.orchestrator.scenario.types import Push
from ismpc.robots import ROBOT_NAMES, load_robot

ROOT = Path(__file__).resolve().parents[1]
RUN_PUSH = ROOT / "scenarios" / "paper" / "run_push.yaml"
WALK = ROOT / "scenarios" / "hrp4_walk_flat.yaml"
KEYS = {path for path, _ in iter_keys()}


# -- the perturbation table ----------------------------------------------------------------

def test_default_set_covers_the_issue_list():
    overrides = {o for name in SETS["default"] for o in PERTURBATIONS[name].overrides}
    assert {"plant.friction=0.6", "plant.friction=0.8", "plant.friction=1.0", "plant.friction=1.2",
            "plant.physics_rate_hz=2000", "plant.solver_iterations=50", "plant.solver_iterations=100",
            "plant.mass_scale=0.95", "plant.mass_scale=1.05", "plant.trunk_com_offset_m=0.01",
            "plant.trunk_com_offset_m=-0.01", "plant.push_time_shift_s=-0.1",
            "plant.push_time_shift_s=0.1"} <= overrides
    assert set(SETS["quick"]) <= set(SETS["default"]) and 3 <= len(SETS["quick"]) <= 4


def test_every_perturbation_sets_existing_keys_and_optional_ones_only_when_present():
    for p in TABLE:
        present = all(k in KEYS for k in p.key_paths())
        if p.optional:   # the sensor model's keys: in the sets exactly when in the key table
            assert (p.name in PERTURBATIONS) == present, p.name
        else:
            assert present, f"{p.name} sets a key that is not in the key table: {p.key_paths()}"
    sensor = [p for p in TABLE if p.optional]
    assert {k for p in sensor for k in p.key_paths()} == {"plant.sensor_noise", "plant.sensor_delay_ticks"}


def test_select_sets_lists_and_unknown_names():
    assert [p.name for p in select("quick")] == list(SETS["quick"])
    assert [p.name for p in select("mass-0.95, friction-0.6")] == ["mass-0.95", "friction-0.6"]
    for bad in ("nope", "friction-0.6,nope", "", "mass-0.95,mass-0.95"):
        with pytest.raises(ValueError):
            select(bad)


def test_markdown_table_lists_the_default_set():
    table = markdown_table()
    assert all(f"`{name}`" in table for name in SETS["default"])
    assert "files with pushes only" in table


# -- expansion -----------------------------------------------------------------------------

def test_expand_names_runs_and_applies_overrides_after_the_users():
    perts = select("default")
    runs, problems = expand([str(RUN_PUSH), str(WALK)], perts, ["duration_s=2", "plant.friction=0.5"])
    assert problems == []
    base = load_scenario(RUN_PUSH)
    push_only = [p.name for p in perts if p.needs_pushes]
    assert [r.perturbation for r in runs if r.scenario == "run_push"] == [p.name for p in perts]
    # hrp4_walk_flat has no pushes: the push perturbations would change nothing
    assert [r.perturbation for r in runs if r.scenario == "hrp4_walk_flat"] == \
        [p.name for p in perts if p.name not in push_only]
    for r in runs:
        assert r.run_scenario.name == f"{r.scenario}--{r.perturbation}"
        assert r.run_scenario.duration_s == 2
        for o in PERTURBATIONS[r.perturbation].overrides:
            key, value = o.split("=")
            assert r.run_scenario.plant[key.split(".")[1]] == pytest.approx(yaml.safe_load(value))
        if not r.perturbation.startswith("friction"):
            assert r.run_scenario.plant["friction"] == 0.5   # the user's own override stays
    assert len({r.run_scenario.name for r in runs}) == len(runs)
    shifted = next(r for r in runs if r.perturbation == "push-later-0.1s").run_scenario
    assert shifted.pushes == base.pushes   # the file's pushes; the runner adds the shift
    assert PlantConfig(**shifted.plant).shifted_pushes(shifted.pushes)[0].t_s == pytest.approx(base.pushes[0].t_s + 0.1)


def test_expand_reports_bad_files_duplicates_and_pushless_only_sets(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: hrp5\nduration_s: 1\ncommand: [{t_s: 0, vx_mps: 0.1}]\n")
    runs, problems = expand([str(bad), str(tmp_path / "missing.yaml")], select("quick"))
    assert runs == [] and len(problems) >= 2
    assert any("bad.yaml:1: robot" in p for p in problems) and any("missing.yaml" in p for p in problems)
    _, problems = expand([str(WALK), str(WALK)], select("quick"))
    assert any("also" in p and "collide" in p for p in problems)
    _, problems = expand([str(WALK)], select("push-later-0.1s"))
    assert problems and "has none" in problems[0]


# -- aggregation, table, JSON ---------------------------------------------------------------

def _summary(passed: bool, fell_at=None, progress=1.0, status="completed") -> dict:
    return {"passed": passed, "status": status, "metrics": {"fell_at_s": fell_at, "progress_m": progress}}


def _report(min_rate: float) -> dict:
    outcomes = {("a", "p1"): _summary(True), ("a", "p2"): _summary(True), ("a", "p3"): _summary(False, 2.5),
                ("b", "p1"): _summary(True), ("b", "p2"): _summary(False, status="error"),
                ("b", "p3"): _summary(False, 1.0)}
    records = [run_record(BenchRun(s, p, None), summ) for (s, p), summ in outcomes.items()]
    return aggregate(records, min_rate)


def test_pass_rates_per_scenario_perturbation_and_overall():
    r = _report(0.5)
    assert r["pass_rate"] == pytest.approx(3 / 6)
    assert r["by_scenario"] == pytest.approx({"a": 2 / 3, "b": 1 / 3})
    assert r["by_perturbation"] == pytest.approx({"p1": 1.0, "p2": 0.5, "p3": 0.0})
    assert list(r["by_scenario"]) == ["a", "b"] and list(r["by_perturbation"]) == ["p1", "p2", "p3"]


@pytest.mark.parametrize("min_rate, code", [(0.0, 0), (1 / 3, 0), (0.34, 1), (0.95, 1), (1.0, 1)])
def test_exit_code_is_every_scenario_reaching_the_minimum(min_rate, code):
    assert exit_code(_report(min_rate)) == code


def test_json_shape():
    r = json.loads(json.dumps(_report(0.95)))
    assert {"runs", "pass_rate", "by_scenario"} <= set(r)
    assert {"scenario", "perturbation", "passed", "fell_at_s", "progress_m"} <= set(r["runs"][0])
    assert r["runs"][2] == {"scenario": "a", "perturbation": "p3", "passed": False, "fell_at_s": 2.5,
                            "progress_m": 1.0, "status": "completed"}


def test_table_has_a_cell_per_run_and_the_rates():
    records = _report(0.95)["runs"][:-1]   # b x p3 missing: shown as "-"
    text = format_report(aggregate(records, 0.95))
    lines = text.splitlines()
    assert lines[0].split() == ["perturbation", "a", "b", "pass", "rate"]
    row = {l.split()[0]: l for l in lines[2:5]}
    assert "pass" in row["p1"] and "ERROR" in row["p2"] and "FAIL fell 2.50 s" in row["p3"] and row["p3"].split()[-2] == "-"
    assert "overall pass rate 0.60 (3/5 runs)" in text and "below --min-pass-rate 0.95: a (0.67), b (0.50)" in text


# -- the perturbation keys in the plant -----------------------------------------------------

def _loaded(spec, **model_error):
    plant = PybulletPlant(spec, **model_error)
    c, b = plant.client, plant.body
    links = range(-1, c.getNumJoints(b.body_id))
    return plant, np.array([c.getDynamicsInfo(b.body_id, l)[0] for l in links]), \
        np.array([c.getDynamicsInfo(b.body_id, l)[2] for l in links])


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_mass_scale_scales_every_mass_and_inertia(robot):
    spec = load_robot(robot)
    nominal, m0, i0 = _loaded(spec)
    scaled, m1, i1 = _loaded(spec, mass_scale=1.05)
    with nominal, scaled:
        assert m0.sum() == pytest.approx(spec.mass_kg, rel=1e-9)   # the URDF's, as the MPC's mass_kg
        assert m1 == pytest.approx(1.05 * m0, rel=1e-9)
        # the links' own inertia (the URDF's, diagonal there) x 1.05; the drives' rotor inertia,
        # added about each joint axis after the scaling, stays as it is
        links = {l.get("name"): l.find("inertial/inertia") for l in ET.parse(spec.urdf_path).getroot().iter("link")}
        names = [scaled.body.link_names[l] for l in range(-1, len(m0) - 1)]
        assert all(float(links[n].get(k)) == 0 for n in names for k in ("ixy", "ixz", "iyz"))
        urdf = np.array([[float(links[n].get(k)) for k in ("ixx", "iyy", "izz")] for n in names])
        assert i1 - i0 == pytest.approx(0.05 * urdf, rel=1e-6, abs=1e-12)
        assert scaled.body.masses_kg.sum() == pytest.approx(1.05 * spec.mass_kg, rel=1e-9)
        # a uniform scale leaves the CoM where it was
        assert whole_body_com(scaled.client, scaled.body)[0] == pytest.approx(
            whole_body_com(nominal.client, nominal.body)[0], abs=1e-9)


@pytest.mark.parametrize("robot", ROBOT_NAMES)
def test_trunk_com_offset_moves_the_whole_body_com(robot):
    spec = load_robot(robot)
    urdf_before = spec.urdf_path.read_bytes()
    temp_before = set(os.listdir(tempfile.gettempdir()))
    trunk = trunk_mass_kg(spec.urdf_path, spec.torso_link)
    assert trunk > 0.3 * 0.1 * spec.mass_kg   # the trunk is a heavy body, not the massless torso frame
    assert spec.torso_link in trunk_links(ET.parse(spec.urdf_path).getroot(), spec.torso_link)
    for offset in (0.01, -0.01):
        nominal, m0, _ = _loaded(spec)
        moved, m1, _ = _loaded(spec, trunk_com_offset_m=offset)
        with nominal, moved:
            c, b = moved.client, moved.body
            orn = c.getLinkState(b.body_id, b.link_index[spec.torso_link])[5]
            x_axis = np.array(c.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 0]
            shift = whole_body_com(c, b)[0] - whole_body_com(nominal.client, nominal.body)[0]
            assert m1.sum() == pytest.approx(m0.sum(), rel=1e-12)
            assert shift == pytest.approx(trunk * offset / m1.sum() * x_axis, abs=1e-9)
            assert np.linalg.norm(shift) > 1e-3
            # the robot stands where it did: the URDF frames of the soles do not move
            for frame in (spec.left_sole_frame, spec.right_sole_frame):
                at = [np.array(q.client.getLinkState(q.body.body_id, q.body.link_index[frame])[4])
                      for q in (moved, nominal)]
                assert at[0] == pytest.approx(at[1], abs=1e-9)
    assert spec.urdf_path.read_bytes() == urdf_before   # the robot's file is never changed
    assert {f for f in set(os.listdir(tempfile.gettempdir())) - temp_before if "trunk-com" in f} == set()


def test_run_set_reaches_the_model_errors_in_the_physics_plant():
    """`ismpc run --set plant.mass_scale=... --set plant.trunk_com_offset_m=...` gets to PyBullet."""
    from ismpc.orchestrator.plant.adapters import make_plant
    from ismpc.orchestrator.runner import make_chain

    s = load_scenario(WALK, ["plant.mass_scale=0.95", "plant.trunk_com_offset_m=0.01"])
    cfg = resolve(s)
    assert (cfg.plant.mass_scale, cfg.plant.trunk_com_offset_m) == (0.95, 0.01)
    chain = make_chain(cfg, "inprocess", "pybullet")
    try:
        plant = make_plant("pybullet", cfg, chain.plan)
        try:
            assert plant.sim.body.masses_kg.sum() == pytest.approx(0.95 * cfg.robot.mass_kg, rel=1e-9)
            assert plant.sim.model_error == {"mass_scale": 0.95, "trunk_com_offset_m": 0.01}
            assert cfg.mpc.mass_kg == pytest.approx(cfg.robot.mass_kg)   # the controllers do not know
        finally:
            plant.close()
    finally:
        chain.close()


def test_shifted_pushes_start_no_earlier_than_zero():
    pushes = (Push(0.05, 0.1, (1.0, 0.0, 0.0)), Push(1.0, 0.1, (0.0, 1.0, 0.0)))
    assert PlantConfig().shifted_pushes(pushes) == list(pushes)
    assert [p.t_s for p in PlantConfig(push_time_shift_s=-0.1).shifted_pushes(pushes)] == pytest.approx([0.0, 0.9])
    assert [p.t_s for p in PlantConfig(push_time_shift_s=0.1).shifted_pushes(pushes)] == pytest.approx([0.15, 1.1])


PUSHED = """robot: hrp4
duration_s: 1.0
command: [{t_s: 0, vx_mps: 0.2}]
pushes: [{t_s: 0.5, duration_s: 0.1, force_N: [20, 0, 0]}]
"""


@pytest.mark.parametrize("shift, at", [(0.0, 0.5), (0.2, 0.7), (-0.3, 0.2)])
def test_push_time_shift_moves_the_logged_push(tmp_path, capsys, shift, at):
    path = tmp_path / "pushed.yaml"
    path.write_text(PUSHED)
    code = main(["run", str(path), "--plant", "model", "--controllers", "inprocess", "--out", str(tmp_path),
                 "--no-plots", "--json", "--set", f"plant.push_time_shift_s={shift}"])
    (summary,) = json.loads(capsys.readouterr().out)
    assert code == 0, summary
    events = read_log(Path(summary["run_dir"]) / "log.mcap", topics=["/events"])["/events"]
    assert [t for t, e in events if e["kind"] == "push"] == [pytest.approx(at, abs=1e-9)]


# -- the CLI -------------------------------------------------------------------------------

def test_cli_invalid_input_exits_2_and_runs_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: hrp5\nduration_s: 1\ncommand: [{t_s: 0, vx_mps: 0.1}]\n")
    cases = [
        ([str(WALK), "--perturbations", "nope"], "unknown perturbation set or name nope"),
        ([str(bad)], "bad.yaml:1: robot"),
        ([str(tmp_path / "missing.yaml")], "missing.yaml"),
        ([str(WALK), "--min-pass-rate", "1.5"], "--min-pass-rate"),
        ([str(WALK), "--jobs", "0"], "--jobs"),
        ([], "no scenario FILE"),
        ([str(WALK), str(WALK)], "collide"),
        ([str(WALK), "--set", "plant.mass_scale=-1"], "mass_scale"),
    ]
    for argv, message in cases:
        assert main(["robustness", *argv, "--plant", "model", "--out", str(out)]) == 2, argv
        err = capsys.readouterr().err
        assert message in err and "nothing simulated" in err, (argv, err)
    assert not out.exists()
    with pytest.raises(SystemExit) as exc:   # argparse's own exit 2
        main(["robustness", str(WALK), "--executor", "ray"])
    assert exc.value.code == 2


def test_cli_list_prints_the_sets(capsys):
    assert main(["robustness", "--list"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("default: ") and "quick: " in out and "--set plant.mass_scale=0.95" in out


def test_small_bench_on_the_model_plant(tmp_path, capsys):
    argv = ["robustness", str(RUN_PUSH), str(WALK), "--plant", "model", "--controllers", "inprocess",
            "--perturbations", "mass-1.05,push-later-0.1s", "--set", "duration_s=3",
            "--set", "criteria.min_progress_m=0.1", "--out", str(tmp_path), "--json"]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert [(r["scenario"], r["perturbation"]) for r in report["runs"]] == [
        ("run_push", "mass-1.05"), ("run_push", "push-later-0.1s"), ("hrp4_walk_flat", "mass-1.05")]
    assert report["pass_rate"] == 1.0 and report["by_scenario"] == {"run_push": 1.0, "hrp4_walk_flat": 1.0}
    assert all(r["passed"] and r["fell_at_s"] is None and r["progress_m"] > 0.1 for r in report["runs"])
    for r in report["runs"]:
        summary = json.loads((tmp_path / f"{r['scenario']}--{r['perturbation']}" / "summary.json").read_text())
        assert summary["metrics"]["progress_m"] == r["progress_m"]
    # a criterion no run meets: every rate 0, exit 1; the table names each failing run
    argv[argv.index("criteria.min_progress_m=0.1")] = "criteria.min_progress_m=50"
    assert main([a for a in argv if a != "--json"] + ["--min-pass-rate", "0.5"]) == 1
    out = capsys.readouterr().out
    assert "overall pass rate 0.00 (0/3 runs)" in out and "run_push--push-later-0.1s: min_progress_m" in out


def test_docs_show_the_default_set_and_the_readme_links_it():
    table = markdown_table().strip()
    assert table in (ROOT / "docs/robustness.md").read_text(), \
        "docs/robustness.md's perturbation table is not markdown_table()'s"
    assert "(docs/robustness.md)" in (ROOT / "README.md").read_text()

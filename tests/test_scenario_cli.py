"""`ismpc validate` and `ismpc schema` through the real entry point."""
import json
import subprocess
import sys
from pathlib import Path

from ismpc.cli.main import main
from ismpc.orchestrator.scenario.schema import scenario_json_schema

DATA = Path(__file__).parent / "data"


def test_validate_exit_codes_and_messages(tmp_path, capsys):
    good = DATA / "scenario_example_command.yaml"
    bad = tmp_path / "stairs.yaml"
    bad.write_text("robot: hrp4\nduration_s: 10\ncommand:\n  - {t_s: 0, vx_mps: 0.3}\n"
                   "terrain:\n  ramps:\n    - {x_m: [0, 1], y_m: [0, 1], z_m: 0, slope_deg: steep}\n")
    missing = tmp_path / "missing.yaml"
    # the contract's example world has no ground between x = 2.3 and 4.0 m: valid, with a warning
    gap = (f"{good}:7: terrain: warning: no ground at x = 2.47 m, y = -0.12 m and no footstep "
           f"fits before it: the planner stops at the edge")
    assert main(["validate", str(good)]) == 0
    assert capsys.readouterr().out == f"{gap}\n{good}: valid (1 warning(s))\n"
    assert main(["validate", str(good), str(bad), str(missing)]) == 2
    out = capsys.readouterr().out.splitlines()
    assert out == [gap, f"{good}: valid (1 warning(s))",
                   f"{bad}:7: terrain.ramps[0].slope_deg: expected a number, got 'steep'",
                   f"{missing}: no such file",
                   "2 of 3 file(s) invalid"]


def test_validate_set_overrides(capsys):
    both = DATA / "scenario_example_both.yaml"
    assert main(["validate", str(both)]) == 2
    assert "footsteps: `command` and `footsteps` are both given" in capsys.readouterr().out
    assert main(["validate", "-q", str(both), "--set", "footsteps=null"]) == 0
    assert capsys.readouterr().out.endswith("warning: no ground at x = 2.47 m, y = -0.12 m and no "
                                            "footstep fits before it: the planner stops at the edge\n")
    assert main(["validate", "-q", str(both), "--set", "footsteps=", "--set", "mpc.delta_s=0"]) == 2
    assert capsys.readouterr().out == "--set mpc.delta_s=0: mpc.delta_s: must be > 0, got 0\n"


def test_console_script_never_shows_a_traceback(tmp_path):
    binary = tmp_path / "x.yaml"
    binary.write_bytes(bytes(range(256)))
    done = subprocess.run([sys.executable, "-m", "ismpc.cli.main", "validate", str(binary),
                           str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert "Traceback" not in done.stdout + done.stderr
    assert f"{binary}:2: not a YAML text file (not valid UTF-8)" in done.stdout
    assert f"{tmp_path}: is a directory, not a scenario file" in done.stdout


def test_schema_command_prints_the_schema(capsys):
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == scenario_json_schema()
    assert main(["schema", "--markdown"]) == 0
    assert "| `terrain.ramps[].slope_deg` |" in capsys.readouterr().out

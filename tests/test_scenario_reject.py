"""Every rejection rule of scenario files: the message, the line and the key path."""
import pytest

from ismpc.orchestrator.scenario.load import validate_file, validate_text

BASE = "robot: hrp4\nduration_s: 10\ncommand:\n  - {t_s: 0, vx_mps: 0.3}\n"   # lines 1-4
FOOT = "  - {x_m: 0.1, y_m: -0.1, single_support_s: 0.5, transition_s: 0.2, mode: walk}\n"
FOOTSTEPS = "robot: hrp4\nduration_s: 10\nfootsteps:\n" + FOOT   # lines 1-4


def problems(text, overrides=()):
    return [(p.line, p.key_path, p.message) for p in validate_text(text, "s.yaml", overrides)]


def check(text, expected, overrides=()):
    """The document has exactly the expected problems: (line, key path, message fragment)."""
    got = problems(text, overrides)
    assert len(got) == len(expected), got
    for (line, path, message), (want_line, want_path, fragment) in zip(got, expected):
        assert (line, path) == (want_line, want_path), got
        assert fragment in message, got


def test_valid_base_documents_have_no_problem():
    assert problems(BASE) == [] and problems(FOOTSTEPS) == []


CASES = {
    # unknown keys, with and without a close match
    "misspelt top key": (BASE + "sede: 3\n", [(5, "sede", "unknown key 'sede'; did you mean 'seed'?")]),
    "unrelated key": (BASE + "colour: red\n", [(5, "colour", "valid keys: name, robot, duration_s")]),
    "misspelt nested key": (
        BASE + "terrain:\n  patches:\n    - x_m: [0, 1]\n      y_m: [0, 1]\n      zm: 0.1\n",
        [(7, "terrain.patches[0].z_m", "required key is missing"),
         (9, "terrain.patches[0].zm", "did you mean 'z_m'?")]),
    "misspelt section": (BASE + "critera: {no_fall: true}\n",
                         [(5, "critera", "did you mean 'criteria'?")]),
    "misspelt criterion": (BASE + "criteria:\n  min_progres_m: 3\n",
                           [(6, "criteria.min_progres_m", "did you mean 'min_progress_m'?")]),
    "misspelt mpc field": (BASE + "mpc: {delta: 0.01}\n", [(5, "mpc.delta", "did you mean 'delta_s'?")]),
    "unknown planner key": (BASE + "planner: {T_bar: 0.9}\n",
                            [(5, "planner.T_bar", "did you mean 'T_bar_s'?")]),
    "unknown plant key": (BASE + "plant: {friccion: 0.9}\n",
                          [(5, "plant.friccion", "did you mean 'friction'?")]),
    # robots
    "unknown robot": (BASE.replace("hrp4", "hrp5"),
                      [(1, "robot", "unknown robot 'hrp5'; did you mean 'hrp4'? (valid: hrp4, op3)")]),
    "robot missing": (BASE.replace("robot: hrp4\n", ""), [(1, "robot", "required key is missing")]),
    "robot null": (BASE.replace("robot: hrp4", "robot:"), [(1, "robot", "required, got null")]),
    # wrong types
    "string for a number": (BASE + "terrain:\n  ramps:\n    - {x_m: [0, 1], y_m: [0, 1], z_m: 0, "
                            "slope_deg: steep}\n",
                            [(7, "terrain.ramps[0].slope_deg", "expected a number, got 'steep'")]),
    "bool is not a number": (BASE.replace("10", "true"),
                             [(2, "duration_s", "expected a number, got true")]),
    "bool in a vector": (BASE + "pushes:\n  - {t_s: 1, duration_s: 0.1, force_N: [1, false, 0]}\n",
                         [(6, "pushes[0].force_N[1]", "expected a number, got false")]),
    "float for an integer": (BASE + "seed: 1.5\n", [(5, "seed", "expected an integer, got 1.5")]),
    "bool for an integer": (BASE + "seed: true\n", [(5, "seed", "expected an integer, got true")]),
    "negative seed": (BASE + "seed: -1\n", [(5, "seed", "must be >= 0, got -1")]),
    "string for a boolean": (BASE + "criteria: {no_fall: 'yes please'}\n",
                             [(5, "criteria.no_fall", "expected true or false, got 'yes please'")]),
    "number for a boolean": (BASE + "plant: {gui: 1}\n",
                             [(5, "plant.gui", "expected true or false, got 1")]),
    "list for a mapping": (BASE + "terrain: [1, 2]\n",
                           [(5, "terrain", "expected a mapping of keys, got a list")]),
    "mapping for a list": (BASE + "pushes: {t_s: 1}\n", [(5, "pushes", "expected a list, got a mapping")]),
    "number for a string": (BASE + "name: 3\n", [(5, "name", "expected a string, got 3")]),
    "infinite number": (BASE.replace("10", ".inf"),
                        [(2, "duration_s", "expected a finite number, got inf")]),
    "not-a-number": (BASE.replace("0.3}", ".nan}"),
                     [(4, "command[0].vx_mps", "expected a finite number, got nan")]),
    "integer beyond floats": (BASE.replace("10", "1" + "0" * 400),
                              [(2, "duration_s", "expected a finite number, got 1000")]),
    "integer beyond reading": (BASE + "seed: " + "9" * 5000 + "\n",
                               [(5, "seed", "unreadable value: Exceeds the limit")]),
    "impossible date": (BASE + "seed: 2001-13-45\n", [(5, "seed", "unreadable value")]),
    "bad name": (BASE + "name: ../x\n", [(5, "name", "invalid name '../x'")]),
    "mpc solver not a string": (BASE + "mpc: {solver: 3}\n", [(5, "mpc.solver", "expected a string")]),
    "mpc flag not a bool": (BASE + "mpc: {footstep_adaptation: 0}\n",
                            [(5, "mpc.footstep_adaptation", "expected true or false, got 0")]),
    "mpc integer": (BASE + "mpc: {max_footsteps: 2.5}\n",
                    [(5, "mpc.max_footsteps", "expected an integer, got 2.5")]),
    # non-positive durations and heights
    "zero duration": (BASE.replace("10", "0"), [(2, "duration_s", "must be > 0, got 0")]),
    "zero push duration": (BASE + "pushes:\n  - {t_s: 1, duration_s: 0, force_N: [1, 0, 0]}\n",
                           [(6, "pushes[0].duration_s", "must be > 0, got 0")]),
    "negative single support": (FOOTSTEPS.replace("single_support_s: 0.5", "single_support_s: -0.5"),
                                [(4, "footsteps[0].single_support_s", "must be > 0, got -0.5")]),
    "zero transition": (FOOTSTEPS.replace("transition_s: 0.2", "transition_s: 0"),
                        [(4, "footsteps[0].transition_s", "must be > 0, got 0")]),
    "zero com height": (BASE + "com_height_m: 0\n", [(5, "com_height_m", "must be > 0, got 0")]),
    "negative segment height": (BASE.replace("vx_mps: 0.3}", "vx_mps: 0.3, com_height_m: -0.7}"),
                                [(4, "command[0].com_height_m", "must be > 0, got -0.7")]),
    "zero footstep height": (FOOTSTEPS.replace("mode: walk}", "mode: walk, com_height_m: 0.0}"),
                             [(4, "footsteps[0].com_height_m", "must be > 0, got 0.0")]),
    "negative push time": (BASE + "pushes:\n  - {t_s: -1, duration_s: 0.1, force_N: [1, 0, 0]}\n",
                           [(6, "pushes[0].t_s", "must be >= 0, got -1")]),
    "mpc rejects short preview": (BASE + "mpc:\n  preview_horizon_s: 0.5\n",
                                  [(6, "mpc", "preview_horizon_s must be >= mpc.control_horizon_s")]),
    "mpc non-positive delta": (BASE + "mpc:\n  delta_s: 0\n", [(6, "mpc.delta_s", "must be > 0, got 0")]),
    "planner fraction": (BASE + "planner: {double_support_fraction: 1.5}\n",
                         [(5, "planner.double_support_fraction", "must be > 0 and < 1, got 1.5")]),
    "plant iterations": (BASE + "plant: {solver_iterations: 0}\n",
                         [(5, "plant.solver_iterations", "must be >= 1, got 0")]),
    # intervals
    "reversed interval": (BASE + "terrain:\n  patches:\n    - {x_m: [2, 1], y_m: [0, 1], z_m: 0}\n",
                          [(7, "terrain.patches[0].x_m", "reversed or empty interval [2, 1]")]),
    "empty interval": (BASE + "terrain:\n  ramps:\n    - {x_m: [0, 1], y_m: [1, 1], z_m: 0, slope_deg: 5}\n",
                       [(7, "terrain.ramps[0].y_m", "reversed or empty interval [1, 1]")]),
    "reversed overhang heights": (
        BASE + "terrain:\n  overhangs:\n    - {x_m: [0, 1], y_m: [0, 1], z_m: [1.6, 1.25]}\n",
        [(7, "terrain.overhangs[0].z_m", "reversed or empty interval [1.6, 1.25]")]),
    "interval of three": (BASE + "terrain:\n  patches:\n    - {x_m: [0, 1, 2], y_m: [0, 1], z_m: 0}\n",
                          [(7, "terrain.patches[0].x_m", "expected an interval [low, high] of two "
                            "numbers, got a list of 3")]),
    # slopes
    "slope of 30 deg": (BASE + "terrain:\n  ramps:\n    - {x_m: [0, 1], y_m: [0, 1], z_m: 0, slope_deg: 30}\n",
                        [(7, "terrain.ramps[0].slope_deg", "must be > -30 and < 30, got 30")]),
    "slope of -45 deg": (BASE + "terrain:\n  ramps:\n    - {x_m: [0, 1], y_m: [0, 1], z_m: 0, slope_deg: -45}\n",
                         [(7, "terrain.ramps[0].slope_deg", "must be > -30 and < 30, got -45")]),
    # gait source
    "both command and footsteps": (BASE + "footsteps:\n" + FOOT,
                                   [(5, "footsteps", "`command` and `footsteps` are both given")]),
    "neither command nor footsteps": ("robot: hrp4\nduration_s: 10\n",
                                      [(1, "", "neither `command` nor `footsteps` is given")]),
    "empty command": ("robot: hrp4\nduration_s: 10\ncommand: []\n",
                      [(3, "command", "needs at least 1 entry")]),
    "speed criterion needs a command": (FOOTSTEPS + "criteria: {max_speed_error_mps: 0.1}\n",
                                        [(5, "criteria.max_speed_error_mps", "needs a `command`")]),
    # times
    "repeated command time": (BASE + "  - {t_s: 5, vx_mps: 0.5}\n  - {t_s: 5, vx_mps: 0.7}\n",
                              [(6, "command[2].t_s", "times must increase: 5 s is not after "
                                "command[1].t_s = 5 s")]),
    "decreasing command time": (BASE + "  - {t_s: 5, vx_mps: 0.5}\n  - {t_s: 3, vx_mps: 0.7}\n",
                                [(6, "command[2].t_s", "3 s is not after command[1].t_s = 5 s")]),
    "negative first time": (BASE.replace("t_s: 0", "t_s: -1"),
                            [(4, "command[0].t_s", "must be >= 0, got -1")]),
    "missing segment velocity": (BASE.replace(", vx_mps: 0.3", ""),
                                 [(4, "command[0].vx_mps", "required key is missing")]),
    # forces
    "two-vector force": (BASE + "pushes:\n  - {t_s: 1, duration_s: 0.1, force_N: [50, 75]}\n",
                         [(6, "pushes[0].force_N", "expected a 3-vector [x, y, z] of numbers, got a "
                           "list of 2")]),
    "scalar force": (BASE + "pushes:\n  - {t_s: 1, duration_s: 0.1, force_N: 50}\n",
                     [(6, "pushes[0].force_N", "expected a 3-vector [x, y, z] of numbers, got 50")]),
    # overlapping patches
    "patches overlap at different heights": (
        BASE + "terrain:\n  patches:\n    - {x_m: [0, 2], y_m: [-1, 1], z_m: 0}\n"
               "    - {x_m: [1.5, 3], y_m: [0.5, 2], z_m: 0.1}\n",
        [(8, "terrain.patches[1]", "overlaps terrain.patches[0] (line 7) in x-y at a different "
          "height (0.1 m vs 0 m)")]),
    # modes
    "unknown mode": (FOOTSTEPS.replace("mode: walk", "mode: jog"),
                     [(4, "footsteps[0].mode", "unknown mode 'jog' (valid: walk, run)")]),
    "misspelt mode": (FOOTSTEPS.replace("mode: walk", "mode: wlak"),
                      [(4, "footsteps[0].mode", "unknown mode 'wlak'; did you mean 'walk'?")]),
    "missing mode": (FOOTSTEPS.replace(", mode: walk", ""),
                     [(4, "footsteps[0].mode", "required key is missing")]),
    # document shape
    "duplicate key": (BASE + "duration_s: 3\n", [(5, "duration_s", "duplicate key (first written at line 2)")]),
    "non-string key": (BASE + "1: x\n", [(5, "", "keys must be plain strings, got 1")]),
    "non-mapping document": ("- robot\n- hrp4\n", [(1, "", "the document must be a mapping of keys")]),
    "scalar document": ("just some words\n", [(1, "", "must be a mapping of keys (robot, duration_s, "
                                               "command, ...), got 'just some words'")]),
    "empty file": ("", [(1, "", "the file is empty")]),
    "only comments": ("# nothing here\n\n", [(1, "", "the file is empty")]),
    "bad YAML": (BASE + "terrain: {patches: [\n", [(6, "", "not valid YAML")]),
    "tab indentation": (BASE + "terrain:\n\tpatches: []\n", [(6, "", "not valid YAML")]),
    "two documents": (BASE + "---\nrobot: op3\n", [(5, "", "not valid YAML: expected a single document")]),
    "unsupported tag": (BASE + "seed: !!python/object:os.system x\n",
                        [(5, "seed", "unsupported YAML tag 'tag:yaml.org,2002:python/object:os")]),
}


@pytest.mark.parametrize("name", CASES)
def test_rejection(name):
    text, expected = CASES[name]
    check(text, expected)


def test_accepted_edge_values():
    # touching patches at different heights, overlapping patches at one height, 29.9 deg
    text = BASE + ("terrain:\n  patches:\n    - {x_m: [-1, 2], y_m: [-1, 1], z_m: 0}\n"
                   "    - {x_m: [2, 2.3], y_m: [-1, 1], z_m: 0.06}\n"
                   "    - {x_m: [1, 1.5], y_m: [0, 2], z_m: 0}\n"
                   "  ramps:\n    - {x_m: [4, 5], y_m: [-1, 1], z_m: 0, slope_deg: -29.9}\n"
                   "pushes:\n  - {t_s: 5, duration_s: 0.1, force_N: [0, 75, 0]}\n"
                   "  - {t_s: 2, duration_s: 0.1, force_N: [50, 75, 0]}\n")   # any order
    assert problems(text) == []


def test_all_problems_of_a_file_at_once_in_line_order():
    text = ("robot: hrp5\nduration_s: -2\nseed: x\ncommand:\n  - {t_s: 1, vx_mps: fast}\n"
            "  - {t_s: 0.5, vx_mps: 1}\npushes:\n  - {t_s: 1, duration_s: 0, force_N: [1, 2]}\n")
    got = problems(text)
    assert [(line, path) for line, path, _ in got] == [
        (1, "robot"), (2, "duration_s"), (3, "seed"), (5, "command[0].vx_mps"),
        (6, "command[1].t_s"), (8, "pushes[0].duration_s"), (8, "pushes[0].force_N")]


def test_unknown_solver_has_a_hint():
    check(BASE + "mpc: {solver: proxqpp}\n",
          [(5, "mpc.solver", "unknown or not installed QP solver 'proxqpp'; did you mean 'proxqp'?")])


def test_set_problems_name_the_override():
    got = validate_text(BASE, "s.yaml", ["mpc.solvr=proxqp", "duration_s=-3", "command[0].t_s=x"])
    assert sorted(str(p) for p in got) == [
        "--set command[0].t_s=x: command[0].t_s: expected a number, got 'x'",
        "--set duration_s=-3: duration_s: must be > 0, got -3",
        "--set mpc.solvr=proxqp: mpc.solvr: unknown key 'solvr'; did you mean 'solver'?",
    ]
    assert all(p.line is None for p in got)


@pytest.mark.parametrize("override, fragment", [
    ("mpc.solver", "expected key.path=value"),
    ("mpc..solver=x", "expected key.path=value"),
    ("command[3].vx_mps=1", "index 3 is out of range: command has 1 entries (index 1 appends one)"),
    ("robot.name=x", "cannot set key 'name': robot is 'hrp4', not a mapping"),
    ("duration_s[0]=1", "cannot index [0]: duration_s is 10, not a list"),
    ("duration_s=[1", "value is not valid YAML"),
])
def test_malformed_set(override, fragment):
    got = validate_text(BASE, "s.yaml", [override])
    assert len(got) == 1 and got[0].file == f"--set {override}" and fragment in got[0].message, got


def test_set_problem_inside_file_problems():
    # an override that fixes a file problem removes it; a bad one replaces it
    bad = BASE.replace("10", "-1")
    assert validate_text(bad, "s.yaml", ["duration_s=10"]) == []
    assert [str(p) for p in validate_text(bad, "s.yaml", ["duration_s=off"])] == [
        "--set duration_s=off: duration_s: expected a number, got false"]


def test_file_problems(tmp_path):
    missing = tmp_path / "missing.yaml"
    assert [str(p) for p in validate_file(missing)] == [f"{missing}: no such file"]
    assert [p.message for p in validate_file(tmp_path)] == ["is a directory, not a scenario file"]
    binary = tmp_path / "b.yaml"
    binary.write_bytes(b"robot: hrp4\n\xff\xfe\x00garbage")
    assert [(p.line, p.message) for p in validate_file(binary)] == [
        (2, "not a YAML text file (not valid UTF-8)")]
    example = tmp_path / "stairs.yaml"
    example.write_text(BASE + "terrain:\n  ramps:\n    - {x_m: [0, 1], y_m: [0, 1], z_m: 0, "
                       "slope_deg: steep}\n")
    assert [str(p) for p in validate_file(example)] == [
        f"{example}:7: terrain.ramps[0].slope_deg: expected a number, got 'steep'"]


def test_mangled_files_give_problems_never_exceptions():
    """Random edits of the SCENARIOS.md example: each result is problems or a Scenario."""
    import random
    from pathlib import Path

    from ismpc.orchestrator.scenario.load import Scenario, ScenarioError, parse_scenario

    text = (Path(__file__).parent / "data" / "scenario_example_both.yaml").read_text()
    rng = random.Random(0)
    alphabet = list(" :-[]{},#\n\t'\"!&*|>?%@`0123456789.e_x") + ["\x00", "null", "~", "*a", "&a "]
    outcomes = {"problems": 0, "scenario": 0}
    for _ in range(400):
        chars = list(text)
        for _ in range(rng.randint(1, 4)):
            k = rng.randrange(len(chars))
            if rng.random() < 0.5:
                del chars[k]
            else:
                chars.insert(k, rng.choice(alphabet))
        try:
            scenario = parse_scenario("".join(chars), "f.yaml", ["footsteps=null"])
            assert isinstance(scenario, Scenario)
            outcomes["scenario"] += 1
        except ScenarioError as exc:
            assert exc.problems and all(p.message and (p.line is None or p.line >= 1)
                                        for p in exc.problems)
            outcomes["problems"] += 1
    assert outcomes["problems"] > 100 and outcomes["scenario"] > 10, outcomes

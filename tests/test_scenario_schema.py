"""The JSON Schema and the loader agree: same keys, and the same verdict on good and bad documents."""
import copy
import json
import re
from dataclasses import fields

import pytest
import yaml

from ismpc.fmus.mpc.params import MpcParams
from ismpc.orchestrator.scenario.load import keys_markdown, validate_text
from ismpc.orchestrator.scenario.schema import scenario_json_schema

SCHEMA = scenario_json_schema()

# The public contract of SCENARIOS.md: each of these must be accepted exactly as written.
CONTRACT = {
    "name", "robot", "duration_s", "seed", "terrain", "terrain.patches", "terrain.patches[].x_m",
    "terrain.patches[].y_m", "terrain.patches[].z_m", "terrain.ramps", "terrain.ramps[].x_m",
    "terrain.ramps[].y_m", "terrain.ramps[].z_m", "terrain.ramps[].slope_deg", "terrain.overhangs",
    "terrain.overhangs[].x_m", "terrain.overhangs[].y_m", "terrain.overhangs[].z_m", "command",
    "command[].t_s", "command[].vx_mps", "command[].vy_mps", "command[].yaw_rate_radps",
    "command[].com_height_m", "planner", "planner.alpha", "planner.T_bar_s", "planner.L_bar_m",
    "planner.L_max_m", "footsteps", "footsteps[].x_m", "footsteps[].y_m", "footsteps[].yaw_rad",
    "footsteps[].single_support_s", "footsteps[].transition_s", "footsteps[].mode",
    "footsteps[].com_height_m", "com_height_m", "pushes", "pushes[].t_s", "pushes[].duration_s",
    "pushes[].force_N", "criteria", "criteria.no_fall", "criteria.min_progress_m",
    "criteria.no_overhang_contact", "criteria.max_com_height_error_m",
    "criteria.max_speed_error_mps", "mpc", "plant",
}
PLANNER_KEYS = {"alpha", "T_bar_s", "L_bar_m", "L_max_m", "double_support_fraction",
                "foot_distance_m", "swing_height_m", "max_command_accel_mps2"}
PLANT_KEYS = {"physics_rate_hz", "friction", "gui", "solver_iterations", "com_filter_gain",
              "flight_com_z_gain", "running_stance_vz_gain", "flight_com_vx_gain",
              "flight_com_vy_gain", "flight_attitude_gain", "walking_com_velocity_gain",
              "walking_velocity_band_mps",
              "mass_scale", "trunk_com_offset_m", "push_time_shift_s",   # `ismpc robustness`'s model errors
              "sensor_noise", "sensor_delay_ticks"}   # the sensor model (orchestrator/plant/sensors.py)
UNITS = {"_s": " s", "_m": " m", "_mps": "m/s", "_N": " N", "_deg": "deg", "_rad": "rad",
         "_radps": "rad/s", "_hz": "Hz", "_kg": "kg", "_mps2": "m/s^2"}


def schema_paths(node=SCHEMA, prefix=""):
    """Dotted key paths of the schema (list items as `[]`) -> property schema."""
    out = {}
    for name, prop in node.get("properties", {}).items():
        path = prefix + name
        out[path] = prop
        if "properties" in prop:
            out.update(schema_paths(prop, path + "."))
        if "properties" in prop.get("items", {}):
            out.update(schema_paths(prop["items"], path + "[]."))
    return out


def objects(node):
    if isinstance(node, dict):
        if node.get("type") in ("object", ["object", "null"]):
            yield node
        for value in node.values():
            yield from objects(value)
    elif isinstance(node, list):
        for value in node:
            yield from objects(value)


# A tiny validator for the keywords the generated schema uses.
def _type_ok(value, name):
    return {"null": value is None, "boolean": isinstance(value, bool),
            "string": isinstance(value, str), "array": isinstance(value, list),
            "object": isinstance(value, dict),
            "integer": isinstance(value, int) and not isinstance(value, bool),
            "number": isinstance(value, (int, float)) and not isinstance(value, bool)}[name]


def schema_errors(value, s, path="$"):
    errors = []
    types = s.get("type")
    if types is not None:
        if not any(_type_ok(value, t) for t in (types if isinstance(types, list) else [types])):
            return [f"{path}: type"]
    if "enum" in s and value not in s["enum"]:
        errors.append(f"{path}: enum")
    if isinstance(value, str) and "pattern" in s and not re.search(s["pattern"], value):
        errors.append(f"{path}: pattern")
    if _type_ok(value, "number"):
        for word, ok in (("minimum", lambda b: value >= b), ("maximum", lambda b: value <= b),
                         ("exclusiveMinimum", lambda b: value > b),
                         ("exclusiveMaximum", lambda b: value < b)):
            if word in s and not ok(s[word]):
                errors.append(f"{path}: {word}")
    if isinstance(value, list):
        if len(value) < s.get("minItems", 0) or len(value) > s.get("maxItems", len(value)):
            errors.append(f"{path}: items count")
        for i, item in enumerate(value):
            errors += schema_errors(item, s.get("items", {}), f"{path}[{i}]")
    if isinstance(value, dict):
        props = s.get("properties", {})
        for key in s.get("required", []):
            if key not in value:
                errors.append(f"{path}.{key}: required")
        for key, item in value.items():
            if key in props:
                errors += schema_errors(item, props[key], f"{path}.{key}")
            elif s.get("additionalProperties") is False:
                errors.append(f"{path}.{key}: additional")
    if "oneOf" in s and sum(not schema_errors(value, sub, path) for sub in s["oneOf"]) != 1:
        errors.append(f"{path}: oneOf")
    return errors


def test_schema_is_draft_2020_12_closed_and_described():
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    json.dumps(SCHEMA)   # plain JSON
    for obj in objects(SCHEMA):
        assert obj["additionalProperties"] is False
    for path, prop in schema_paths().items():
        assert prop["description"].strip(), path
        unit = next((u for s, u in sorted(UNITS.items(), key=lambda i: -len(i[0]))
                     if path.endswith(s)), None)
        if unit:
            assert unit in prop["description"], (path, prop["description"])


def test_schema_keys_are_the_contract_plus_the_documented_sections():
    paths = set(schema_paths())
    assert CONTRACT <= paths
    assert {p[len("mpc."):] for p in paths if p.startswith("mpc.")} == {f.name for f in fields(MpcParams)}
    assert {p[len("planner."):] for p in paths if p.startswith("planner.")} == PLANNER_KEYS
    assert {p[len("plant."):] for p in paths if p.startswith("plant.")} == PLANT_KEYS
    added = paths - CONTRACT
    assert {p.split(".")[0] for p in added} <= {"mpc", "planner", "plant", "criteria"}
    assert {p for p in added if p.startswith("criteria")} == {"criteria.min_airborne_fraction"}
    markdown = keys_markdown()
    for path in paths:
        assert f"| `{path}` |" in markdown


def _set_path(path):
    """A --set path to the key (first list entry for list items)."""
    return path.replace("[].", "[0].")


@pytest.mark.parametrize("path", sorted(schema_paths()))
def test_loader_accepts_every_schema_key_and_rejects_a_misspelling(path):
    base = "robot: hrp4\nduration_s: 10\ncommand:\n  - {t_s: 0, vx_mps: 0.3}\n"
    def unknown(p):
        return [q for q in validate_text(base, "s.yaml", [f"{p}=1"]) if "unknown key" in q.message]
    assert unknown(_set_path(path)) == []
    bad = _set_path(path) + "_x"
    assert [q.key_path for q in unknown(bad)] == [bad]


GOOD = {"robot": "hrp4", "duration_s": 10, "command": [{"t_s": 0, "vx_mps": 0.3}]}
EXAMPLE = {
    "name": "stairs-walk-run", "robot": "hrp4", "duration_s": 30.0, "seed": 0,
    "terrain": {"patches": [{"x_m": [-1.0, 2.0], "y_m": [-1.5, 1.5], "z_m": 0.0},
                            {"x_m": [2.0, 2.3], "y_m": [-1.5, 1.5], "z_m": 0.06}],
                "ramps": [{"x_m": [4.0, 5.0], "y_m": [-1.5, 1.5], "z_m": 0.0, "slope_deg": 8.0}],
                "overhangs": [{"x_m": [6.0, 6.6], "y_m": [-1.5, 1.5], "z_m": [1.25, 1.6]}]},
    "command": [{"t_s": 0.0, "vx_mps": 0.3}, {"t_s": 16.0, "vx_mps": 1.15, "com_height_m": 0.7}],
    "planner": {"alpha": 0.4, "T_bar_s": 0.9, "L_bar_m": 0.3, "L_max_m": 0.35},
    "com_height_m": 0.7, "pushes": [{"t_s": 6.0, "duration_s": 0.1, "force_N": [50, 75, 0]}],
    "criteria": {"no_fall": True, "min_progress_m": 6.0, "no_overhang_contact": True,
                 "max_com_height_error_m": 0.05, "max_speed_error_mps": 0.15},
    "mpc": {"solver": "proxqp", "alpha_z": 1e-5, "max_footsteps": 3, "footstep_adaptation": False},
    "plant": {"physics_rate_hz": 1000, "friction": 0.9, "gui": False, "solver_iterations": 50,
              "com_filter_gain": 1.0, "flight_com_z_gain": 0.3},
}
STEPS = {"robot": "op3", "duration_s": 5, "footsteps": [
    {"x_m": 0.05, "y_m": -0.04, "single_support_s": 0.3, "transition_s": 0.1, "mode": "walk"},
    {"x_m": 0.1, "y_m": 0.04, "yaw_rad": 0.1, "single_support_s": 0.3, "transition_s": 0.1,
     "mode": "run", "com_height_m": 0.22}]}


def edit(doc, path, value):
    doc = copy.deepcopy(doc)
    *parents, last = path
    target = doc
    for key in parents:
        target = target.setdefault(key, {}) if isinstance(key, str) else target[key]
    if value is DELETE:
        del target[last]
    else:
        target[last] = value
    return doc


DELETE = object()
BAD = [
    edit(GOOD, ["robot"], "hrp5"), edit(GOOD, ["robot"], DELETE), edit(GOOD, ["durations"], 3),
    edit(GOOD, ["duration_s"], True), edit(GOOD, ["duration_s"], 0), edit(GOOD, ["duration_s"], "1"),
    edit(GOOD, ["seed"], 1.5), edit(GOOD, ["seed"], -1), edit(GOOD, ["name"], "a b"),
    edit(GOOD, ["command"], []), edit(GOOD, ["command"], DELETE),
    edit(GOOD, ["command", 0, "t_s"], -1), edit(GOOD, ["command", 0, "vx"], 1),
    edit(GOOD, ["footsteps"], STEPS["footsteps"]), edit(EXAMPLE, ["pushes", 0, "force_N"], [1, 2]),
    edit(EXAMPLE, ["pushes", 0, "duration_s"], 0), edit(EXAMPLE, ["terrain", "ramps", 0, "slope_deg"], 30),
    edit(EXAMPLE, ["terrain", "ramps", 0, "slope_deg"], -31), edit(EXAMPLE, ["terrain", "hills"], []),
    edit(EXAMPLE, ["terrain", "patches", 0, "x_m"], [1]), edit(EXAMPLE, ["criteria", "no_fall"], 1),
    edit(EXAMPLE, ["criteria", "max_com_height_error_m"], 0), edit(EXAMPLE, ["mpc", "solver"], 2),
    edit(EXAMPLE, ["mpc", "delta_s"], -0.01), edit(EXAMPLE, ["mpc", "max_footsteps"], 0),
    edit(EXAMPLE, ["mpc", "horizon"], 1), edit(EXAMPLE, ["planner", "T_bar_s"], 0),
    edit(EXAMPLE, ["plant", "gui"], "no"), edit(EXAMPLE, ["plant", "com_filter_gain"], 1.5),
    edit(EXAMPLE, ["plant", "flight_com_z_gain"], 1.5), edit(EXAMPLE, ["plant", "flight_com_z_gain"], -0.1),
    edit(STEPS, ["footsteps", 0, "mode"], "jog"), edit(STEPS, ["footsteps", 0, "transition_s"], 0),
    edit(STEPS, ["footsteps", 1, "single_support_s"], DELETE), edit(EXAMPLE, ["terrain"], []),
]
# Rules across values: the schema cannot express them, the loader checks them.
LOADER_ONLY = [
    edit(EXAMPLE, ["terrain", "patches", 0, "x_m"], [2.0, -1.0]),
    edit(EXAMPLE, ["terrain", "overhangs", 0, "z_m"], [1.6, 1.25]),
    edit(EXAMPLE, ["terrain", "patches", 1, "x_m"], [1.5, 2.3]),
    edit(EXAMPLE, ["command", 1, "t_s"], 0.0),
    edit(STEPS, ["criteria"], {"max_speed_error_mps": 0.1}),
]


@pytest.mark.parametrize("doc", [GOOD, EXAMPLE, STEPS, edit(GOOD, ["terrain"], None)])
def test_good_documents_pass_both(doc):
    assert schema_errors(doc, SCHEMA) == []
    assert validate_text(yaml.safe_dump(doc)) == []


@pytest.mark.parametrize("index", range(len(BAD)))
def test_bad_documents_fail_both(index):
    doc = BAD[index]
    assert schema_errors(doc, SCHEMA), doc
    assert validate_text(yaml.safe_dump(doc)), doc


@pytest.mark.parametrize("index", range(len(LOADER_ONLY)))
def test_cross_value_rules_are_the_loaders(index):
    doc = LOADER_ONLY[index]
    assert schema_errors(doc, SCHEMA) == []
    assert validate_text(yaml.safe_dump(doc))

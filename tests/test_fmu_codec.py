"""Pure parts of the FMUs: plan and terrain codecs, variable tables, the modelDescription."""
from __future__ import annotations

import math
from xml.etree.ElementTree import fromstring

import numpy as np
import pytest

from ismpc.fmus.common.errors import ConfigError, PlanError
from ismpc.fmus.common.plan import Footstep, Plan, Region
from ismpc.fmus.common.terrain import Overhang, Patch, Ramp, Terrain
from ismpc.fmus.fmi.model_description import native_model_description
from ismpc.fmus.fmi.plan_codec import N_PLAN, decode_plan, encode_plan, plan_variables
from ismpc.fmus.fmi.terrain_codec import footsteps_from_text, terrain_from_text, terrain_to_text
from ismpc.fmus.fmi.variables import FmiVar
from test_fmu_support import walking_plan


def _mixed_plan() -> Plan:
    """Walking, running, both sides, a ramp slope, regions and a turn."""
    r = Region(-0.1, 0.4, -0.3, 0.05)
    return Plan((
        Footstep(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, "walk", 0.70, "both", r),
        Footstep(0.0, -0.125, 0.0, 0.0, 1.0, 0.5, 0.2, "walk", 0.71, "right"),
        Footstep(0.3, 0.125, 0.02, 0.1, 1.7, 0.3, 0.15, "run", 0.72, "left", None, math.radians(8)),
        Footstep(0.6, -0.1, 0.06, 0.2, 2.15, 0.3, 0.15, "run", 0.73, "right", Region(0.5, 0.7, -0.2, 0.0)),
    ))


def test_plan_round_trip_is_exact():
    for plan in (walking_plan(), _mixed_plan()):
        values = encode_plan(plan)
        assert values["plan_count"] == len(plan.footsteps)
        assert decode_plan(values) == plan          # dataclass equality: every field, bit for bit


def test_plan_encoding_fills_the_whole_window_and_matches_the_declarations():
    values = encode_plan(_mixed_plan())
    declared = {v.name: v for v in plan_variables("input")}
    assert set(values) == set(declared)
    assert len(declared) == 1 + 16 * N_PLAN
    for i in range(len(_mixed_plan().footsteps), N_PLAN):   # unused entries are zero
        assert values[f"plan[{i}].x_m"] == 0.0 and values[f"plan[{i}].has_region"] is False
    assert values["plan[2].mode"] == 1 and values["plan[1].mode"] == 0
    assert values["plan[0].side"] == 0 and values["plan[1].side"] == 2 and values["plan[2].side"] == 1
    for name, v in declared.items():
        assert type(values[name]) is {"Real": float, "Integer": int, "Boolean": bool}[v.type]


def test_plan_decoding_errors_name_the_variable():
    values = encode_plan(walking_plan())
    with pytest.raises(PlanError, match="plan_count = 0"):
        decode_plan({**values, "plan_count": 0})
    with pytest.raises(PlanError, match=r"plan\[2\].mode = 5 is not a valid mode"):
        decode_plan({**values, "plan[2].mode": 5})
    with pytest.raises(PlanError, match=r"plan\[1\].side = 7"):
        decode_plan({**values, "plan[1].side": 7})
    with pytest.raises(PlanError, match="steps must follow each other"):
        decode_plan({**values, "plan[3].start_s": 9.0})
    base = walking_plan().footsteps                     # 8 footsteps, the last one ends at 9.2 s
    long_plan = Plan(base + tuple(Footstep(0.9 + 0.1 * i, 0.0, 0.0, 0.0, 9.2 + i, 1.0, 0.0, "walk", 0.7, "left")
                                  for i in range(N_PLAN + 1 - len(base))))
    with pytest.raises(PlanError, match=f"holds {N_PLAN}"):
        encode_plan(long_plan)


def test_terrain_text_round_trip_and_errors():
    terrain = Terrain(patches=(Patch((-1.0, 2.0), (-1.5, 1.5), 0.0), Patch((2.0, 2.3), (-1.5, 1.5), 0.06)),
                      ramps=(Ramp((4.0, 5.0), (-1.5, 1.5), 0.0, 8.0),),
                      overhangs=(Overhang((6.0, 6.6), (-1.5, 1.5), (1.25, 1.6)),))
    assert terrain_from_text(terrain_to_text(terrain)) == terrain
    yaml_text = "patches:\n  - {x_m: [-1.0, 2.0], y_m: [-1.5, 1.5], z_m: 0.0}\n"
    assert terrain_from_text(yaml_text).patches == (Patch((-1.0, 2.0), (-1.5, 1.5), 0.0),)
    assert terrain_from_text("") == Terrain() and terrain_from_text("  ") == Terrain()
    with pytest.raises(ConfigError, match=r"terrain.patches\[0\]: unknown keys \['z'\]"):
        terrain_from_text("patches: [{x_m: [0, 1], y_m: [0, 1], z: 0}]")
    with pytest.raises(ConfigError, match=r"terrain.ramps\[0\].x_m: \[1.0, 0.0\] must be an increasing"):
        terrain_from_text("ramps: [{x_m: [1, 0], y_m: [0, 1], z_m: 0, slope_deg: 5}]")
    with pytest.raises(ConfigError, match="unknown keys \\['stairs'\\]"):
        terrain_from_text("stairs: []")
    with pytest.raises(ConfigError, match="not valid YAML"):
        terrain_from_text("patches: [")
    assert footsteps_from_text('[{"x_m": 0.15, "y_m": -0.09, "single_support_s": 0.5, '
                               '"transition_s": 0.2, "mode": "walk"}]')[0]["x_m"] == 0.15
    with pytest.raises(ConfigError, match="list of mappings"):
        footsteps_from_text("x_m: 1")


def test_variable_declarations_reject_what_fmi_or_the_readme_cannot_use():
    with pytest.raises(ConfigError, match="needs a unit"):
        FmiVar("x_m", "Real", "input", "x", start=0.0)
    with pytest.raises(ConfigError, match="only a Real has one"):
        FmiVar("n", "Integer", "output", "count", unit="1")
    with pytest.raises(ConfigError, match="needs a start value"):
        FmiVar("u_m", "Real", "input", "u", unit="m")
    with pytest.raises(ConfigError, match="description is empty"):
        FmiVar("y_m", "Real", "output", "", unit="m")
    assert FmiVar("n", "Integer", "output", "count").fmi_variability == "discrete"
    assert FmiVar("y_m", "Real", "output", "y", unit="m").fmi_variability == "continuous"
    assert FmiVar("p", "String", "parameter", "p", start="a").fmi_variability == "fixed"


_TABLE = (FmiVar("p", "String", "parameter", "a parameter", start="a"),
          FmiVar("u_m", "Real", "input", "an input", unit="m", start=0.0),
          FmiVar("y_ms", "Real", "output", "a time", unit="ms"),
          FmiVar("n", "Integer", "output", "a count"),
          FmiVar("flag", "Boolean", "output", "a flag"))


def test_model_description_declares_units_variabilities_and_structure():
    root = fromstring(native_model_description("M", "m", "{g}", "a model", _TABLE, variable_step=False))
    sv = {s.get("name"): s for s in root.iter("ScalarVariable")}
    assert [s.get("valueReference") for s in sv.values()] == ["0", "1", "2", "3", "4"]
    assert sv["n"].get("variability") == "discrete" and sv["flag"].get("variability") == "discrete"
    assert sv["p"].get("variability") == "fixed" and sv["p"].find("String").get("start") == "a"
    assert sv["u_m"].find("Real").get("unit") == "m" and sv["y_ms"].find("Real").get("unit") == "ms"
    assert sv["y_ms"].find("Real").get("start") is None and sv["y_ms"].get("initial") == "calculated"
    assert all(s.get("description") for s in sv.values())
    units = {u.get("name"): u.find("BaseUnit").attrib for u in root.find("UnitDefinitions")}
    assert units == {"m": {"m": "1"}, "ms": {"s": "1", "factor": "0.001"}}
    structure = root.find("ModelStructure")
    assert [u.get("index") for u in structure.find("Outputs")] == ["3", "4", "5"]
    assert [u.get("index") for u in structure.find("InitialUnknowns")] == ["3", "4", "5"]
    # the schema's order of the elements
    assert [c.tag for c in root] == ["CoSimulation", "UnitDefinitions", "LogCategories", "DefaultExperiment",
                                     "ModelVariables", "ModelStructure"]
    assert root.find("CoSimulation").get("canHandleVariableCommunicationStepSize") == "false"
    with pytest.raises(ConfigError, match="unit 'furlong' has no definition"):
        native_model_description("M", "m", "{g}", "a model", _TABLE[:2] + (
            FmiVar("y_ms", "Real", "output", "a time", unit="furlong"),) + _TABLE[3:], variable_step=True)


def test_mpc_output_mapping_keeps_plan_values_where_nothing_is_adapted():
    from ismpc.fmus.fmi.mpc_io import output_values
    from ismpc.fmus.mpc import ComState, IsMpc
    from ismpc.robots import load_robot

    plan = walking_plan()
    values = encode_plan(plan)
    mpc = IsMpc(load_robot("hrp4").mpc_params())
    out = mpc.step(0.0, ComState(np.array([0.0, 0.0, 0.7]), np.zeros(3)), plan)
    v = output_values(out, values, fallback_count=0, tick=1)
    rows = dict(zip(out.footstep_indices.tolist(), out.footsteps_m))
    for i in range(len(plan.footsteps)):
        expected = rows.get(i, [plan.footsteps[i].x_m, plan.footsteps[i].y_m, plan.footsteps[i].z_m,
                                plan.footsteps[i].yaw_rad])
        assert [v[f"footstep[{i}].{f}"] for f in ("x_m", "y_m", "z_m", "yaw_rad")] == list(expected)
    j = out.next_footstep_index
    assert v["next_footstep_index"] == j == 2    # footstep 1 (the standing right foot) is down
    assert (v["next_footstep_x_m"], v["next_footstep_y_m"]) == (v[f"footstep[{j}].x_m"], v[f"footstep[{j}].y_m"])
    assert v["phase"] == 1 and v["support_side"] == 0      # standing double support, both feet
    assert v["com_ref_z_m"] == out.com_position_m[2] and v["f_z_N"] == out.f_z_N

"""planner.fmu is native: a C++ binary with no Python in it, equal to the in-process planner.

The reference is ismpc.fmus.planner driven as the FMU drives the core (OnlinePlanner replanned at
each step from the landed feet, the window from the support on, or an explicit plan with its
support moved as it lands). ismpc.fmus.planner binds the same C++ core (ismpc._native), so this
checks the FMU's FMI layer (parameters, inputs, outputs, the online loop of planner_fmu.cpp)
against the Python one. Every output is compared to 1e-12.
"""
from __future__ import annotations

import shutil
import subprocess
import zipfile
from dataclasses import replace

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from ismpc.fmus.common.errors import ConfigError
from ismpc.fmus.fmi.build import build_fmu
from ismpc.fmus.fmi.native_build import BinaryInfo, binary_info, check_table
from ismpc.fmus.fmi.planner_io import (OUTPUTS, VARIABLES, command, landed, output_values,
                                       planner_params, start_feet)
from ismpc.fmus.fmi.terrain_codec import footsteps_from_text, terrain_from_text
from ismpc.fmus.fmi.variables import initial_values
from ismpc.fmus.planner import VelocityPlanner, explicit_plan, window
from ismpc.fmus.planner.online import OnlinePlanner, with_support_moved

STEP_S = 0.01
NAMES = [v.name for v in OUTPUTS]
STAIRS = ('{"patches": [{"x_m": [-1, 0.6], "y_m": [-1, 1], "z_m": 0.0}, '
          '{"x_m": [0.6, 0.9], "y_m": [-1, 1], "z_m": 0.1}, {"x_m": [0.9, 3], "y_m": [-1, 1], "z_m": 0.2}], '
          '"overhangs": [{"x_m": [1.5, 2.0], "y_m": [-1, 1], "z_m": [1.3, 1.5]}]}')


@pytest.fixture(scope="module")
def planner_fmu(tmp_path_factory):
    return build_fmu("planner", tmp_path_factory.mktemp("native_planner"))


def reference(values: dict, stop_s: float, inputs=lambda t, v: None) -> dict[str, np.ndarray]:
    """The outputs at 0, STEP_S, ... stop_s of the Python core, as the FMU computes them: the
    window at t after the step from t (outputs after do_step(t, h) describe the plan at t)."""
    v = initial_values(VARIABLES) | values
    params, terrain = planner_params(v), terrain_from_text(str(v["terrain"]))
    specs = footsteps_from_text(str(v["footsteps"]))
    online = plan = None
    if specs:
        plan = explicit_plan(specs, start_feet(v), terrain, params, 0.0)
    else:
        online = OnlinePlanner(VelocityPlanner(params, terrain), 0.0, start_feet(v), command(v, 0.0))
    rows = []
    for k in range(int(round(stop_s / STEP_S)) + 1):
        t, h = (0.0, 0.0) if k == 0 else ((k - 1) * STEP_S, STEP_S)
        if k > 0:
            inputs(t, v)
        horizon_s = float(v["window_horizon_s"]) + h
        if plan is not None:
            plan = with_support_moved(plan, t, lambda s: landed(s, v))
            rows.append(output_values(window(plan, t, horizon_s)))
        else:
            online.commands.receive(command(v, t))
            p = online.replan(t, lambda s: landed(s, v))
            rows.append(output_values(window(p, t, horizon_s), online.terrain_stop))
    return {n: np.array([float(r[n]) for r in rows]) for n in NAMES}


def assert_same(got, want):
    for n in NAMES:
        a, b = np.asarray(got[n], dtype=float), want[n]
        assert a.shape == b.shape, n
        assert np.allclose(a, b, rtol=0, atol=1e-12, equal_nan=True), \
            f"{n}: largest difference {np.nanmax(np.abs(a - b))}"


def simulate(fmu, values, stop_s, input_table=None):
    return simulate_fmu(str(fmu), start_values=values, stop_time=stop_s, step_size=STEP_S,
                        output_interval=STEP_S, output=NAMES, input=input_table)


@pytest.mark.parametrize("values", [
    {"vx_mps": 0.3},
    {"vx_mps": 1.2, "yaw_rate_radps": 0.2},                       # running while turning
    {"vx_mps": 0.2, "vy_mps": -0.1, "robot": "op3", "planner_first_support_side": "left"},
    {"vx_mps": 0.3, "terrain": STAIRS},                           # risers, patch regions, crouch
    {"vx_mps": 0.4, "terrain": STAIRS, "planner_max_step_height_m": 0.05},   # stops at the riser
], ids=["walk", "run_turn", "op3_side", "stairs_overhang", "riser_stop"])
def test_the_native_planner_equals_the_python_core(planner_fmu, values):
    want = reference(values, 4.0)
    assert_same(simulate(planner_fmu, values, 4.0), want)
    assert want["plan_count"].min() >= 2


def test_a_riser_above_the_bound_is_reported_where_it_is(planner_fmu):
    out = simulate(planner_fmu, {"vx_mps": 0.4, "terrain": STAIRS, "planner_max_step_height_m": 0.05}, 3.0)
    assert out["terrain_stop"][-1] == 1                           # riser
    assert out["terrain_stop_value"][-1] == pytest.approx(0.1, abs=1e-9)
    assert 0.6 - 0.2 < out["terrain_stop_x_m"][-1] < 0.9          # the footstep on the riser


def test_commands_and_landed_feet_reach_the_native_planner_as_the_python_one(planner_fmu):
    """A rising command and measured feet off their planned spots: the plan follows both alike."""
    rows = [(0.1, False, 0.0, 0.125, 0.0, -0.125), (0.5, True, 0.02, 0.13, 0.01, -0.12),
            (1.0, True, 0.02, 0.13, 0.01, -0.12)]
    # each value holds until the next time (a repeated time is a step in FMPy's input table)
    table = np.array([(0.0, *rows[0]), (1.5, *rows[0]), (1.5, *rows[1]), (3.0, *rows[1]), (3.0, *rows[2]),
                      (4.0, *rows[2])],
                     dtype=[("time", float), ("vx_mps", float), ("use_measured_feet", bool),
                            ("left_foot_x_m", float), ("left_foot_y_m", float),
                            ("right_foot_x_m", float), ("right_foot_y_m", float)])

    def inputs(t, v):
        row = table[np.searchsorted(table["time"], t + 1e-9, side="right") - 1]
        v.update({n: row[n].item() for n in table.dtype.names[1:]})

    want = reference({"vx_mps": 0.1}, 4.0, inputs)
    assert_same(simulate(planner_fmu, {"vx_mps": 0.1}, 4.0, table), want)


def test_an_explicit_footstep_list_equals_the_python_core(planner_fmu):
    steps = ('[{"x_m": 0.15, "y_m": 0.125, "single_support_s": 0.5, "transition_s": 0.2, "mode": "walk"},'
             ' {"x_m": 0.45, "y_m": -0.125, "single_support_s": 0.3, "transition_s": 0.1, "mode": "run"},'
             ' {"x_m": 0.75, "y_m": 0.125, "single_support_s": 0.3, "transition_s": 0.2, "mode": "walk",'
             '  "yaw_rad": 0.1, "com_height_m": 0.65}]')
    values = {"footsteps": steps, "terrain": STAIRS}
    want = reference(values, 3.5)
    assert_same(simulate(planner_fmu, values, 3.5), want)
    assert want["plan[0].side"][-1] == 0                          # ends standing


@pytest.mark.parametrize("values, words", [
    ({"robot": "atlas"}, ["unknown robot 'atlas'", "hrp4", "op3"]),
    ({"terrain": '{"patches": [{"x_m": [1, 0], "y_m": [-1, 1], "z_m": 0}]}'},
     ["terrain.patches[0].x_m", "increasing"]),
    ({"terrain": '{"patches": [{"x_m": [0, 1], "y": [-1, 1], "z_m": 0}]}'}, ["unknown keys [y]", "missing keys [y_m]"]),
    ({"terrain": "{patches: oops"}, ["not valid JSON at character 1"]),
    ({"footsteps": '[{"x_m": 0.1, "y_m": 0.1, "single_support_s": -1, "transition_s": 0.1, "mode": "walk"}]'},
     ["footsteps[0]", "single_support_s"]),
    ({"planner_double_support_fraction": 1.5}, ["planner.double_support_fraction must be in (0, 1)"]),
    ({"planner_first_support_side": "middle"}, ["first_support_side", "'left' or 'right'"]),
])
def test_bad_parameters_give_fmi2_error_naming_them(planner_fmu, values, words):
    messages = []
    with pytest.raises(FMICallException) as err:
        simulate_fmu(str(planner_fmu), start_values=values, stop_time=0.1, step_size=STEP_S,
                     logger=lambda *args: messages.append(args[-1].decode()), debug_logging=False)
    assert "fmi2ExitInitializationMode failed with status 3" in str(err.value)   # fmi2Error
    text = " ".join(messages)
    assert "invalid parameters" in text and all(w in text for w in words), text


def test_a_failed_step_gives_fmi2_error_with_its_time(planner_fmu):
    table = np.array([(0.0, 0.3), (0.5, 0.3), (0.5, np.nan), (1.0, np.nan)], dtype=[("time", float), ("vx_mps", float)])
    messages = []
    with pytest.raises(FMICallException) as err:
        simulate_fmu(str(planner_fmu), stop_time=1.0, step_size=STEP_S, input=table,
                     logger=lambda *args: messages.append(args[-1].decode()))
    assert "fmi2DoStep" in str(err.value)
    assert any("the step at t = 0.5" in m and "finite" in m for m in messages), messages


def test_the_binary_holds_no_python_and_exports_only_the_fmi_functions(planner_fmu, tmp_path):
    with zipfile.ZipFile(planner_fmu) as z:
        z.extractall(tmp_path)
        names = z.namelist()
    assert not any("python" in n.lower() or n.endswith(".py") for n in names)
    so = tmp_path / "binaries" / "linux64" / "planner.so"
    if shutil.which("readelf"):
        dynamic = subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True).stdout
        needed = {line.split("[")[1].rstrip("]") for line in dynamic.splitlines() if "(NEEDED)" in line}
        assert needed <= {"libc.so.6", "libm.so.6", "ld-linux-x86-64.so.2"}, needed
    if shutil.which("nm"):
        symbols = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True,
                                 text=True).stdout.split()[2::3]
        assert symbols and all(s.startswith("fmi2") or s == "ismpc_fmu_info" for s in symbols), symbols
        assert "fmi2DoStep" in symbols and "fmi2Instantiate" in symbols


def test_the_build_refuses_a_binary_whose_table_differs(planner_fmu, tmp_path):
    with zipfile.ZipFile(planner_fmu) as z:
        z.extractall(tmp_path)
    info = binary_info(tmp_path / "binaries" / "linux64" / "planner.so")
    check_table(info, VARIABLES, "planner")                       # agrees
    renamed = list(info.variables)
    renamed[7] = ("planner_beta",) + renamed[7][1:]
    with pytest.raises(ConfigError, match="value reference 7"):
        check_table(BinaryInfo(info.identifier, info.guid, tuple(renamed)), VARIABLES, "planner")
    with pytest.raises(ConfigError, match="variables"):
        check_table(replace(info, variables=info.variables[:-1]), VARIABLES, "planner")


def test_start_values_simulate(planner_fmu):
    """With no input connected the robot steps in place at the start feet (v = 0): every step
    succeeds and the plan stays within a foot of the origin."""
    out = simulate(planner_fmu, {}, 3.0)
    assert np.all(out["plan_count"] >= 2)
    assert np.max(np.abs(out["plan[1].x_m"])) < 1e-12 and np.max(np.abs(out["plan[1].y_m"])) <= 0.125 + 1e-12


@pytest.mark.skipif(shutil.which("valgrind") is None or shutil.which("cc") is None,
                    reason="needs valgrind and a C compiler")
def test_the_c_host_loads_runs_and_unloads_it_with_no_memory_error_or_leak(planner_fmu, tmp_path):
    """The plain C host under valgrind, planner.fmu chained to mpc.fmu: 3 s from standing to
    running at 1.2 m/s, then fmi2FreeInstance and dlclose of both. No invalid access, nothing
    definitely lost (each binary's statically linked C++ runtime releases its exception pool
    when the library unloads)."""
    from fmpy import read_model_description

    from native.host import compile_host, host_spec, parse_host_csv, unpack_fmu

    host = compile_host(tmp_path)
    planner = unpack_fmu(planner_fmu, tmp_path / "planner")
    mpc = unpack_fmu(build_fmu("mpc", tmp_path / "mpc_fmu"), tmp_path / "mpc")
    plan_names = [v.name for v in read_model_description(str(planner_fmu)).modelVariables
                  if v.name == "plan_count" or v.name.startswith("plan[")]
    spec = host_spec([planner, mpc], 0.0, 3.0, STEP_S, set={"planner.vx_mps": 1.2},
                     connect=[(f"planner.{n}", f"mpc.{n}") for n in plan_names],
                     output=["planner.plan[1].x_m", "planner.plan[1].mode", "mpc.com_ref_x_m", "mpc.phase"])
    (tmp_path / "spec.txt").write_text(spec)
    done = subprocess.run(["valgrind", "--leak-check=full", "--errors-for-leak-kinds=definite",
                           "--error-exitcode=9", str(host), str(tmp_path / "spec.txt")],
                          capture_output=True, text=True, timeout=900, env={"PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr[-3000:]
    assert "ERROR SUMMARY: 0 errors" in done.stderr and "definitely lost: 0 bytes" in done.stderr \
        or "All heap blocks were freed" in done.stderr, done.stderr[-3000:]
    out = parse_host_csv(done.stdout)
    assert out["mpc.phase"].max() == 2 and out["mpc.com_ref_x_m"][-1] > 0.5   # flights, moving on
    assert out["planner.plan[1].mode"].max() == 1                 # it runs: flights planned

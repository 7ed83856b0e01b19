"""The plain-C FMI 2.0 co-simulation host tests/native/fmi2_host.c: it builds warning-free, runs
planner.fmu as FMPy does, the chains planner -> mpc (-> kinematics), kinematics.fmu and
estimator.fmu with no Python, and reports a missing binary or symbol with exit status 4. Its helpers (compile_host, unpack_fmu, host_spec,
run_host, check_run, ...) are in tests/native/host.py, the compiled host is the fixture `host` of
tests/conftest.py. They make a chained run a few lines (FMU names are plain words; a variable is
named "FMU.VARIABLE", split at the first dot):

    fmus = [unpack_fmu(planner_fmu, tmp_path / "planner"), unpack_fmu(mpc_fmu, tmp_path / "mpc")]
    spec = host_spec(fmus, 0.0, 2.0, 0.01, set={"planner.vx_mps": 0.3},
                     connect=[("planner.plan_count", "mpc.plan_count")],
                     output=["mpc.com_ref_x_m"])
    out = check_run(host, spec, tmp_path, fmus)          # {"time": array, "mpc.com_ref_x_m": array}
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from native.host import (CFLAGS, EXIT_DISCARD, EXIT_ERROR, EXIT_LOAD, Unpacked, check_run, compile_host,
                         fmi2_header_dir, host_env, host_spec, needs_cc, parse_host_csv, run_host,
                         unpack_fmu)


# ---------------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="module")
def planner_fmu(tmp_path_factory) -> Path:
    """The project's planner.fmu (zipped)."""
    from ismpc.fmus.fmi.build import build_fmu

    return build_fmu("planner", tmp_path_factory.mktemp("planner_fmu"))


# ---------------------------------------------------------------------------------- tests

@needs_cc
def test_the_host_compiles_without_warnings(tmp_path):
    exe = compile_host(tmp_path)
    done = subprocess.run([str(exe)], capture_output=True, text=True, timeout=30)
    assert done.returncode == 1 and "usage" in done.stderr


PLAN_SLOTS = 12
OUTPUTS = ["plan_count", "plan[0].x_m", "plan[1].x_m", "plan[1].start_s"]
STARTS = [f"plan[{k}].start_s" for k in range(PLAN_SLOTS)]


def test_the_host_runs_the_planner_fmu_as_fmpy_does(host, planner_fmu, tmp_path):
    """2 s at 0.01 s with vx_mps = 0.3: the host's every row equals FMPy's simulate_fmu to
    1e-12, and the plan is a plan: 1..12 footsteps whose start times increase."""
    from fmpy import simulate_fmu

    planner = unpack_fmu(planner_fmu, tmp_path / "planner")
    assert "LD_PRELOAD" not in host_env([planner]) and "PYTHONHOME" not in host_env([planner])
    names = OUTPUTS + [n for n in STARTS if n not in OUTPUTS]
    spec = host_spec([planner], 0.0, 2.0, 0.01, set={"planner.vx_mps": 0.3},
                     output=[f"planner.{n}" for n in names])
    out = check_run(host, spec, tmp_path, [planner])

    ref = simulate_fmu(str(planner_fmu), start_values={"vx_mps": 0.3}, output=names,
                       output_interval=0.01, stop_time=2.0)
    assert len(out["time"]) == len(ref) == 201
    np.testing.assert_allclose(out["time"], ref["time"], rtol=0, atol=1e-12)
    for n in names:
        np.testing.assert_allclose(out[f"planner.{n}"], np.asarray(ref[n], dtype=float),
                                   rtol=0, atol=1e-12, err_msg=n)

    count = out["planner.plan_count"]
    assert np.all(count == np.round(count)) and np.all((count >= 1) & (count <= PLAN_SLOTS))
    starts = np.column_stack([out[f"planner.{n}"] for n in STARTS])
    for row, n in zip(starts, count.astype(int)):
        assert np.all(np.diff(row[:n]) > 0), row[:n]
    # walking forward at 0.3 m/s: the first footsteps move forward, never back
    x1 = out["planner.plan[1].x_m"]
    assert x1[-1] > 0.1 and np.all(np.diff(out["planner.plan[0].x_m"]) >= 0)


# A co-simulation FMU small enough to check the host's stepping order and failure handling.
# Reals: 0 x (input), 1 y = x + n (output; n counts the steps); Integers: 0 n, 1 discard_at,
# 2 error_at (the step that returns fmi2Discard / fmi2Error; 0: none); String: 0 label (logged
# on leaving initialisation). Terminate and FreeInstance leave a line on stderr.
_FAKE_FMU = r"""
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"
typedef struct { fmi2CallbackFunctions cb; char name[64]; double x; int n, discard_at, error_at; char label[256]; } Fake;
#define LOG(f, st, ...) (f)->cb.logger((f)->cb.componentEnvironment, (f)->name, st, "fake", __VA_ARGS__)
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean vis, fmi2Boolean log) {
  (void)vis; (void)log;
  if (type != fmi2CoSimulation || strcmp(guid, "fake-guid") || strncmp(res, "file:///", 8)) return NULL;
  Fake *f = cb->allocateMemory(1, sizeof *f);
  f->cb = *cb; snprintf(f->name, sizeof f->name, "%s", name);
  return f;
}
void fmi2FreeInstance(fmi2Component c) { Fake *f = c; fprintf(stderr, "fake %s: freed\n", f->name); f->cb.freeMemory(f); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real b, fmi2Real t0, fmi2Boolean d, fmi2Real t1) {
  (void)c; (void)a; (void)b; (void)t0; (void)d; (void)t1; return fmi2OK; }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Fake *f = c; LOG(f, fmi2OK, "label=%s n=%d", f->label, f->n); return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { fprintf(stderr, "fake %s: terminated\n", ((Fake *)c)->name); return fmi2OK; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean nos) {
  Fake *f = c; (void)h; (void)nos; f->n++;
  if (f->n == f->discard_at) { LOG(f, fmi2Discard, "step %d at t=%g refused", f->n, t); return fmi2Discard; }
  if (f->n == f->error_at) { LOG(f, fmi2Error, "step %d at t=%g broke", f->n, t); return fmi2Error; }
  return fmi2OK;
}
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  Fake *f = c; for (size_t i = 0; i < n; i++) v[i] = vr[i] ? f->x + f->n : f->x; return fmi2OK; }
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  Fake *f = c; for (size_t i = 0; i < n; i++) { if (vr[i]) return fmi2Error; f->x = v[i]; } return fmi2OK; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
  Fake *f = c; for (size_t i = 0; i < n; i++) v[i] = vr[i] == 0 ? f->n : vr[i] == 1 ? f->discard_at : f->error_at; return fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
  Fake *f = c; for (size_t i = 0; i < n; i++) { if (vr[i] == 1) f->discard_at = v[i]; else if (vr[i] == 2) f->error_at = v[i]; else return fmi2Error; } return fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
  (void)c; (void)vr; (void)n; (void)v; return fmi2Error; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
  (void)c; (void)vr; (void)n; (void)v; return fmi2Error; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
  Fake *f = c; for (size_t i = 0; i < n; i++) v[i] = f->label; (void)vr; return fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
  Fake *f = c; (void)vr; for (size_t i = 0; i < n; i++) snprintf(f->label, sizeof f->label, "%s", v[i]); return fmi2OK; }
"""


def _fake_fmu(tmp_path: Path, name: str) -> Unpacked:
    """An unpacked fake FMU (see _FAKE_FMU) named name, its variables as the helpers need."""
    from types import SimpleNamespace as V

    root = tmp_path / "fake_fmu"
    so = root / "binaries" / "linux64" / "Fake.so"
    if not so.is_file():
        so.parent.mkdir(parents=True)
        (root / "resources").mkdir()
        (tmp_path / "fake.c").write_text(_FAKE_FMU)
        subprocess.run(["cc", *CFLAGS, "-shared", "-fPIC", "-I", str(fmi2_header_dir()), "-o", str(so),
                        str(tmp_path / "fake.c")], check=True, timeout=120)
    variables = {"x": V(type="Real", valueReference=0), "y": V(type="Real", valueReference=1),
                 "n": V(type="Integer", valueReference=0), "discard_at": V(type="Integer", valueReference=1),
                 "error_at": V(type="Integer", valueReference=2), "label": V(type="String", valueReference=0)}
    return Unpacked(name, root, "Fake", "fake-guid", variables, root / "fake.fmu")


@needs_cc
@pytest.mark.parametrize("order", ["a_first", "b_first"])
def test_connections_follow_the_declared_stepping_order(host, tmp_path, order):
    """a.y -> b.x: b declared after a reads a's value of the same step (y = x + n: 1 + k), b
    declared first reads a's value of the previous communication point (k)."""
    a, b = _fake_fmu(tmp_path, "a"), _fake_fmu(tmp_path, "b")
    fmus = [a, b] if order == "a_first" else [b, a]
    spec = host_spec(fmus, 0.0, 0.5, 0.1, set={"a.x": 1.0, "a.label": "two words\tand\na new line"},
                     connect=[("a.y", "b.x")], output=["a.y", "b.x", "b.y", "b.n", "a.label"])
    done = run_host(host, spec, tmp_path)
    assert done.returncode == 0, done.stderr
    out = parse_host_csv(done.stdout)
    k = np.arange(6)
    np.testing.assert_array_equal(out["time"], k * 0.1)
    np.testing.assert_array_equal(out["a.y"], 1 + k)
    np.testing.assert_array_equal(out["b.x"], np.r_[0, 1 + k[1:]] if order == "a_first" else np.r_[0, k[1:]])
    np.testing.assert_array_equal(out["b.y"], out["b.x"] + k)
    assert list(out["a.label"]) == ["two words\tand\na new line"] * 6
    assert "[a] fmi2OK fake: label=two words\tand\na new line n=0" in done.stderr
    assert all(f"fake {n}: {what}" in done.stderr for n in "ab" for what in ("terminated", "freed"))


@needs_cc
@pytest.mark.parametrize("status, code", [("discard", EXIT_DISCARD), ("error", EXIT_ERROR)])
def test_a_failed_step_stops_the_run_with_its_status(host, tmp_path, status, code):
    """b's third step fails: rows up to t = 0.2, the call, FMU, time and status on stderr, the FMU
    log line, exit 2 (Discard) or 3 (Error); both instances are freed, a failed-with-Error one
    is not terminated."""
    a, b = _fake_fmu(tmp_path, "a"), _fake_fmu(tmp_path, "b")
    spec = host_spec([a, b], 0.0, 1.0, 0.1, set={f"b.{status}_at": 3}, output=["b.n"])
    done = run_host(host, spec, tmp_path)
    assert done.returncode == code, done.stderr
    out = parse_host_csv(done.stdout)
    np.testing.assert_array_equal(out["b.n"], [0, 1, 2])
    name = {"discard": "fmi2Discard", "error": "fmi2Error"}[status]
    assert f"fmi2DoStep of FMU 'b' at t=0.20000000000000001 returned {name}" in done.stderr
    assert f"[b] {name} fake: step 3 at t=0.2 " in done.stderr
    assert "fake a: terminated" in done.stderr and "fake a: freed" in done.stderr
    assert "fake b: freed" in done.stderr
    assert ("fake b: terminated" in done.stderr) == (status == "discard")


@needs_cc
def test_a_missing_binary_exits_4_naming_its_path(host, tmp_path):
    ghost = tmp_path / "ghost"
    (ghost / "resources").mkdir(parents=True)
    spec = "fmu ghost {} Ghost {{00000000-0000-0000-0000-000000000000}}\nrun 0 1 0.1\n".format(ghost)
    done = run_host(host, spec, tmp_path)
    assert done.returncode == EXIT_LOAD, done.stderr
    assert str(ghost / "binaries" / "linux64" / "Ghost.so") in done.stderr
    assert done.stdout == ""


@needs_cc
def test_a_binary_without_the_fmi_functions_exits_4_naming_the_symbol(host, tmp_path):
    lib = tmp_path / "fake" / "binaries" / "linux64"
    lib.mkdir(parents=True)
    (tmp_path / "fake.c").write_text("int fmi2Instantiate_is_not_here(void) { return 0; }\n")
    subprocess.run(["cc", "-shared", "-fPIC", "-o", str(lib / "Fake.so"), str(tmp_path / "fake.c")],
                   check=True, timeout=60)
    done = run_host(host, f"fmu fake {tmp_path / 'fake'} Fake guid\nrun 0 1 0.1\n", tmp_path)
    assert done.returncode == EXIT_LOAD, done.stderr
    assert "fmi2Instantiate" in done.stderr and "fake" in done.stderr


@pytest.fixture(scope="module")
def mpc_fmu(tmp_path_factory) -> Path:
    """The project's mpc.fmu (zipped, native)."""
    from ismpc.fmus.fmi.build import build_fmu

    return build_fmu("mpc", tmp_path_factory.mktemp("mpc_fmu"))


CHAIN_OUT = ["com_ref_x_m", "com_ref_y_m", "com_ref_z_m", "f_z_N", "zmp_y_m", "phase", "next_footstep_x_m"]


def test_the_host_chains_the_native_planner_and_mpc_with_no_python(host, planner_fmu, mpc_fmu, tmp_path):
    """planner.fmu -> mpc.fmu in the C host, with an environment holding no Python at all: the
    plan window wired by name, the MPC on its own model, 3 s of walking at 0.3 m/s. Every row
    equals the same chain stepped through FMPy in this process to 1e-12, and the gait is a
    gait: the CoM moves forward at about 0.3 m/s once walking, its height goes from the standing
    0.76 m (no measured CoM connected) to the plan's 0.70 m, f_z stays near m g, and the ZMP
    swings from foot to foot."""
    from fmpy import read_model_description
    from test_fmu_support import FmpySlave

    planner = unpack_fmu(planner_fmu, tmp_path / "planner")
    mpc = unpack_fmu(mpc_fmu, tmp_path / "mpc")
    plan_names = [v.name for v in read_model_description(str(planner_fmu)).modelVariables
                  if v.name == "plan_count" or v.name.startswith("plan[")]
    spec = host_spec([planner, mpc], 0.0, 3.0, 0.01, set={"planner.vx_mps": 0.3},
                     connect=[(f"planner.{n}", f"mpc.{n}") for n in plan_names],
                     output=[f"mpc.{n}" for n in CHAIN_OUT])
    done = run_host(host, spec, tmp_path, env={"PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr[-3000:]
    out = parse_host_csv(done.stdout)

    # the same chain through FMPy, stepped in the host's order (planner, then its outputs to
    # the MPC, then the MPC), rows after each step
    p, m = FmpySlave(planner_fmu, values={"vx_mps": 0.3}), FmpySlave(mpc_fmu)
    p.initialise()
    m.initialise()
    rows = [m.get(CHAIN_OUT)]
    for k in range(300):
        t = k * 0.01
        p.step(t, 0.01)
        m.set(dict(zip(plan_names, p.get(plan_names))))
        m.step(t, 0.01)
        rows.append(m.get(CHAIN_OUT))
    p.close()
    m.close()
    ref = np.array(rows, dtype=float)
    assert len(out["time"]) == len(ref) == 301
    for j, n in enumerate(CHAIN_OUT):
        np.testing.assert_allclose(out[f"mpc.{n}"], ref[:, j], rtol=0, atol=1e-12, err_msg=n)

    x, z, fz, zy = (out[f"mpc.{n}"] for n in ("com_ref_x_m", "com_ref_z_m", "f_z_N", "zmp_y_m"))
    t = out["time"]
    late = t >= 2.0
    speed = (x[-1] - x[t >= 2.0][0]) / (t[-1] - 2.0)
    assert 0.2 < speed < 0.4, speed
    assert abs(z[0] - 0.76) < 1e-3 and np.max(np.abs(z[late] - 0.70)) < 1e-3
    mg = 38.06 * 9.81
    assert np.all(np.abs(fz[1:] - mg) < 0.2 * mg)
    assert zy[late].max() > 0.05 and zy[late].min() < -0.05          # feet at +-0.125 m


@pytest.fixture(scope="module")
def estimator_fmu(tmp_path_factory) -> Path:
    """The project's estimator.fmu (zipped, native)."""
    from ismpc.fmus.fmi.build import build_fmu

    return build_fmu("estimator", tmp_path_factory.mktemp("estimator_fmu"))


ESTIMATE_OUT = ["com_position_x_m", "com_position_z_m", "kinematic_com_z_m", "zmp_x_m", "base_position_z_m",
                "left_sole_y_m", "right_sole_yaw_rad", "left_contact", "right_placed_base"]


def test_the_host_runs_the_native_estimator_fmu_with_no_python(host, estimator_fmu, tmp_path):
    """estimator.fmu in the C host, with an environment holding no Python: the OP3 standing in
    its start posture with half its weight on each foot. Every row is the in-process Python
    StateEstimator's estimate on those readings to 1e-12 (the readings' time does not advance:
    the start estimate holds)."""
    from functools import partial

    from ismpc.fmus.common.terrain import Terrain, ground_height_m
    from ismpc.fmus.estimator import SensorReadings, StateEstimator
    from ismpc.fmus.fmi.estimator_io import output_values, readings_values
    from ismpc.robots import load_robot

    spec = load_robot("op3")
    StateEstimator.use_native_core = False
    try:
        python = StateEstimator(spec.urdf_path, spec.left_sole_frame, spec.right_sole_frame, spec.joint_names,
                                0.01, spec.foot_length_m, spec.foot_width_m,
                                ground_height_m=partial(ground_height_m, Terrain()))
    finally:
        StateEstimator.use_native_core = True
    half_weight = np.array([0.0, 0.0, python.legs.mass_kg * 9.81 / 2])
    n = len(spec.joint_names)
    readings = SensorReadings(
        0.0, np.array([spec.initial_posture_rad.get(j, 0.0) for j in spec.joint_names]), np.zeros(n),
        np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(3), np.array([0.0, 0.0, 9.81]), half_weight, half_weight,
        np.zeros(2), np.zeros(2))
    want = output_values(python.reset(readings, (0.1, -0.2, 0.25)))

    fmu = unpack_fmu(estimator_fmu, tmp_path / "estimator")
    values = {"robot": "op3", "start_base_x_m": 0.1, "start_base_y_m": -0.2, "start_base_z_m": 0.25,
              **readings_values(readings)}
    spec_text = host_spec([fmu], 0.0, 0.5, 0.01, set={f"estimator.{k}": v for k, v in values.items()},
                          output=[f"estimator.{n}" for n in ESTIMATE_OUT])
    done = run_host(host, spec_text, tmp_path, env={"PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr[-3000:]
    out = parse_host_csv(done.stdout)
    assert len(out["time"]) == 51
    for name in ESTIMATE_OUT:
        np.testing.assert_allclose(out[f"estimator.{name}"], float(want[name]), rtol=0, atol=1e-12, err_msg=name)
    assert want["left_contact"] and want["right_placed_base"] and abs(want["zmp_x_m"] - 0.1) < 0.05   # under the base


@pytest.fixture(scope="module")
def kinematics_fmu(tmp_path_factory) -> Path:
    """The project's kinematics.fmu (zipped, native)."""
    from ismpc.fmus.fmi.build import build_fmu

    return build_fmu("kinematics", tmp_path_factory.mktemp("kinematics_fmu"))


KIN_OUT = ["q[0]", "q[3]", "q[9]", "qd[3]", "left_sole_x_m", "right_sole_z_m", "left_on_ground", "right_on_ground",
           "com_error_m", "foot_error_m", "ik_iterations", "joint_count"]


def test_the_host_chains_planner_mpc_and_kinematics_with_no_python(host, planner_fmu, mpc_fmu, kinematics_fmu,
                                                                  tmp_path):
    """planner.fmu -> mpc.fmu -> kinematics.fmu in the C host with no Python in its environment,
    wired as the orchestrator wires them (ismpc.orchestrator.cosim.wiring.chain_wiring): 3 s of
    walking at 0.3 m/s on the MPC's own model. Every row equals the same chain stepped through
    FMPy to 1e-12, and the joint targets realise a walk: the IK tracks the MPC's CoM and the
    soles within 0.01 mm on most ticks (within 3 mm and 0.3 mm where a step's end reaches the
    legs' limits, 2.1 s), each foot leaves the ground in turn and lands ahead."""
    from fmpy import read_model_description

    from ismpc.fmus.fmi.joints import JOINT_NAMES
    from ismpc.orchestrator.cosim.wiring import KINEMATICS_FROM_MPC
    from test_fmu_support import FmpySlave

    fmus = [unpack_fmu(f, tmp_path / f.stem) for f in (planner_fmu, mpc_fmu, kinematics_fmu)]
    plan_names = [v.name for v in read_model_description(str(planner_fmu)).modelVariables
                  if v.name == "plan_count" or v.name.startswith("plan[")]
    connect = ([(f"planner.{n}", f"mpc.{n}") for n in plan_names]
               + [(f"planner.{n}", f"kinematics.{n}") for n in plan_names]
               + [(f"mpc.{n}", f"kinematics.{n}") for n in KINEMATICS_FROM_MPC])
    spec = host_spec(fmus, 0.0, 3.0, 0.01, set={"planner.vx_mps": 0.3}, connect=connect,
                     output=[f"kinematics.{n}" for n in KIN_OUT])
    done = run_host(host, spec, tmp_path, env={"PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr[-3000:]
    out = parse_host_csv(done.stdout)

    p, m, k = FmpySlave(planner_fmu, values={"vx_mps": 0.3}), FmpySlave(mpc_fmu), FmpySlave(kinematics_fmu)
    for s in (p, m, k):
        s.initialise()
    rows = [k.get(KIN_OUT)]
    for step in range(300):
        t = step * 0.01
        p.step(t, 0.01)
        plan = dict(zip(plan_names, p.get(plan_names)))
        m.set(plan)
        m.step(t, 0.01)
        k.set({**plan, **dict(zip(KINEMATICS_FROM_MPC, m.get(list(KINEMATICS_FROM_MPC))))})
        k.step(t, 0.01)
        rows.append(k.get(KIN_OUT))
    for s in (p, m, k):
        s.close()
    ref = np.array(rows, dtype=float)
    assert len(out["time"]) == len(ref) == 301
    for j, n in enumerate(KIN_OUT):
        np.testing.assert_allclose(out[f"kinematics.{n}"], ref[:, j], rtol=0, atol=1e-12, err_msg=n)

    assert np.all(out["kinematics.joint_count"] == len(JOINT_NAMES["hrp4"]))
    com_error, foot_error = out["kinematics.com_error_m"], out["kinematics.foot_error_m"]
    assert np.max(com_error) < 3e-3 and np.max(foot_error) < 3e-4
    assert np.median(com_error) < 1e-5 and np.median(foot_error) < 1e-5
    left, right = out["kinematics.left_on_ground"] > 0.5, out["kinematics.right_on_ground"] > 0.5
    assert not np.all(left) and not np.all(right) and np.all(left | right)    # walking: one foot at a time
    x = out["kinematics.left_sole_x_m"]
    assert x[-1] - x[0] > 0.2                                                  # the left foot walked ahead


def test_the_kinematics_fmu_holds_its_standing_posture_on_its_start_values(host, kinematics_fmu, tmp_path):
    """kinematics.fmu alone on its start values (no plan connected) in the C host: 1 s of the
    same joint targets, those of its initialisation, the IK converged on the standing feet."""
    fmu = unpack_fmu(kinematics_fmu, tmp_path / "kinematics")
    spec = host_spec([fmu], 0.0, 1.0, 0.01, output=[f"kinematics.{n}" for n in KIN_OUT])
    done = run_host(host, spec, tmp_path, env={"PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr[-3000:]
    out = parse_host_csv(done.stdout)
    assert len(out["time"]) == 101
    for n in KIN_OUT:
        assert np.all(out[f"kinematics.{n}"] == out[f"kinematics.{n}"][0]), n
    assert out["kinematics.com_error_m"][0] < 1e-6 and out["kinematics.foot_error_m"][0] < 1e-6
    assert out["kinematics.left_on_ground"][0] == 1 and out["kinematics.right_on_ground"][0] == 1
    assert np.all(out["kinematics.qd[3]"] == 0.0)

"""mpc.fmu (native) outside this process's ismpc: a Python host without ismpc, and a C host with no
Python environment at all; kinematics.fmu (pythonfmu) beside it in one interpreter."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from ismpc.fmus.fmi.plan_codec import encode_plan
from ismpc.fmus.mpc import ComState, IsMpc
from ismpc.robots import load_robot
from test_fmu_support import built_fmus, walking_plan

STEPS = 30
COM = ["com_ref_x_m", "com_ref_y_m", "com_ref_z_m"]


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    return built_fmus(tmp_path_factory)


@pytest.fixture(scope="module")
def expected():
    mpc = IsMpc(load_robot("hrp4").mpc_params())
    com, rows = ComState(np.array([0.0, 0.0, 0.70]), np.zeros(3)), []
    for k in range(STEPS):
        out = mpc.step(k * 0.01, com, walking_plan())
        com = ComState(out.com_position_m, out.com_velocity_mps)
        rows.append(out.com_position_m)
    return np.array(rows)


def _inputs() -> dict:
    values = encode_plan(walking_plan())
    values.update(com_z_m=0.70)
    return values


_HIDDEN_ISMPC = r"""
import importlib.abc, json, sys

class HideIsmpc(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == "ismpc" or name.startswith("ismpc."):
            raise ImportError(f"{name}: ismpc is not installed in this host")

sys.meta_path.insert(0, HideIsmpc())
import fmpy
fmu, values, steps = sys.argv[1], json.loads(sys.argv[2]), int(sys.argv[3])
r = fmpy.simulate_fmu(fmu, start_values=values, output=["com_ref_x_m", "com_ref_y_m", "com_ref_z_m"],
                      step_size=0.01, stop_time=steps * 0.01)
print(json.dumps([list(row)[1:] for row in r[1:]]))
print(json.dumps(sorted(m for m in sys.modules if m.startswith("ismpc"))))
"""


def test_a_python_host_without_ismpc_runs_the_fmu(fmu_dir, expected):
    """fmpy.simulate_fmu in a fresh interpreter where `import ismpc` fails: the native FMU imports
    no Python module and computes the same trajectory as the Python core here."""
    proc = subprocess.run([sys.executable, "-c", _HIDDEN_ISMPC, str(fmu_dir / "mpc.fmu"),
                           json.dumps(_inputs()), str(STEPS)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    rows, modules = (json.loads(line) for line in proc.stdout.strip().splitlines()[-2:])
    assert np.max(np.abs(np.array(rows) - expected)) <= 1e-9
    assert modules == []


_TWO_EXTRACTIONS = r"""
import json, os, shutil, sys
sys.path.insert(0, sys.argv[3])
from test_fmu_support import run_fmpy
import fmpy

fmu_dir, values = sys.argv[1], json.loads(sys.argv[2])
out = []
for n in range(2):                 # FMPy unpacks each simulation into a new temporary folder
    out.append(run_fmpy(f"{fmu_dir}/mpc.fmu", values, ["com_ref_x_m", "com_ref_y_m", "com_ref_z_m"],
                        5, 0.01).tolist())
    plan = {k: v for k, v in values.items() if k.startswith("plan")}
    out.append(run_fmpy(f"{fmu_dir}/kinematics.fmu", {**plan, "com_ref_z_m": 0.7},
                        ["q[3]", "com_error_m"], 2, 0.01).tolist())
    folders = {m.__path__[0] for name, m in sys.modules.items()
               if name.startswith(("ismpc_mpc_", "ismpc_kinematics_")) and hasattr(m, "__path__")}
    for folder in folders:         # delete the unpacked FMU the cached modules came from
        shutil.rmtree(folder.split("/resources/")[0], ignore_errors=True)
print(json.dumps(out), flush=True)
# every instance is freed: leave without finalising the interpreter the FMUs ran in (native
# extensions may crash in their exit handlers then, see ismpc.fmus.fmi.build)
os._exit(0)
"""


def test_the_fmus_still_run_when_the_folder_their_modules_came_from_is_gone(fmu_dir):
    """One interpreter caches the bundled modules of the first unpacked copy of an FMU; a later
    copy must not need the first one's files (robot.yaml, URDF, lazily imported modules)."""
    tests = os.path.dirname(__file__)
    proc = subprocess.run([sys.executable, "-c", _TWO_EXTRACTIONS, str(fmu_dir), json.dumps(_inputs()),
                           tests], capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stderr[-3000:]
    mpc_a, kin_a, mpc_b, kin_b = json.loads(proc.stdout.strip().splitlines()[-1])
    assert np.max(np.abs(np.array(mpc_a) - mpc_b)) <= 1e-9     # ProxQP repeats to ~1e-16, not bit
    assert np.max(np.abs(np.array(kin_a) - kin_b)) <= 1e-9     # for bit, from run to run
    assert np.all(np.isfinite(mpc_b)) and kin_b[-1][1] < 1e-3


_C_HOST = r"""
/* Minimal FMI 2.0 co-simulation master: loads one FMU binary, sets start values, steps,
   prints the requested Reals after each step. */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

typedef void *Comp;
typedef struct {
  void (*logger)(void *, const char *, int, const char *, const char *, ...);
  void *(*alloc)(size_t, size_t);
  void (*freef)(void *);
  void *step_finished;
  void *env;
} Callbacks;

static void logger(void *env, const char *inst, int status, const char *cat, const char *msg, ...) {
  (void)env; (void)cat;
  fprintf(stderr, "[%s %d] %s\n", inst, status, msg);
}

#define SYM(var, name) *(void **)(&var) = dlsym(lib, name); if (!var) { fprintf(stderr, "no %s\n", name); return 3; }

int main(int argc, char **argv) {
  if (argc < 7) { fprintf(stderr, "usage: host SO RESOURCE_URI GUID VALUES STEPS H VR...\n"); return 2; }
  void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 4; }
  Comp (*inst)(const char *, int, const char *, const char *, const Callbacks *, int, int);
  int (*setup)(Comp, int, double, double, int, double);
  int (*enter)(Comp), (*exitm)(Comp), (*term)(Comp);
  int (*dostep)(Comp, double, double, int);
  int (*getr)(Comp, const unsigned *, size_t, double *);
  int (*setr)(Comp, const unsigned *, size_t, const double *);
  int (*seti)(Comp, const unsigned *, size_t, const int *);
  int (*setb)(Comp, const unsigned *, size_t, const int *);
  void (*freei)(Comp);
  SYM(inst, "fmi2Instantiate") SYM(setup, "fmi2SetupExperiment") SYM(enter, "fmi2EnterInitializationMode")
  SYM(exitm, "fmi2ExitInitializationMode") SYM(dostep, "fmi2DoStep") SYM(getr, "fmi2GetReal")
  SYM(setr, "fmi2SetReal") SYM(seti, "fmi2SetInteger") SYM(setb, "fmi2SetBoolean")
  SYM(term, "fmi2Terminate") SYM(freei, "fmi2FreeInstance")
  Callbacks cb = {logger, calloc, free, NULL, NULL};
  Comp c = inst("host", 1, argv[3], argv[2], &cb, 0, 1);
  if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 5; }
  if (setup(c, 0, 0.0, 0.0, 0, 0.0) || enter(c)) return 6;
  FILE *f = fopen(argv[4], "r");
  char type; unsigned vr; double x;
  while (f && fscanf(f, " %c %u %lf", &type, &vr, &x) == 3) {
    int i = (int)x, st = type == 'R' ? setr(c, &vr, 1, &x) : type == 'I' ? seti(c, &vr, 1, &i) : setb(c, &vr, 1, &i);
    if (st) { fprintf(stderr, "setting %c %u failed: %d\n", type, vr, st); return 7; }
  }
  if (f) fclose(f);
  if (exitm(c)) return 8;
  int steps = atoi(argv[5]), n = argc - 7;
  double h = strtod(argv[6], NULL), out[16];
  unsigned vrs[16];
  for (int i = 0; i < n && i < 16; i++) vrs[i] = (unsigned)atoi(argv[7 + i]);
  for (int k = 0; k < steps; k++) {
    int st = dostep(c, k * h, h, 1);
    if (st) { fprintf(stderr, "fmi2DoStep %d: %d\n", k, st); return 9; }
    getr(c, vrs, (size_t)n, out);
    for (int i = 0; i < n; i++) printf(i ? ",%.17g" : "%.17g", out[i]);
    printf("\n");
  }
  term(c);
  freei(c);
  fflush(stdout);
  if (dlclose(lib)) { fprintf(stderr, "dlclose: %s\n", dlerror()); return 5; }
  return 0;  /* a plain exit: the native FMU has nothing that crashes at unload */
}
"""


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc to build the C host")
def test_a_c_host_runs_the_fmu_with_no_python_environment(fmu_dir, expected, tmp_path):
    host = tmp_path / "host"
    (tmp_path / "host.c").write_text(_C_HOST)
    subprocess.run(["gcc", "-O1", "-o", str(host), str(tmp_path / "host.c"), "-ldl"], check=True,
                   timeout=120)
    unpacked = tmp_path / "mpc"
    with zipfile.ZipFile(fmu_dir / "mpc.fmu") as zf:
        zf.extractall(unpacked)
    md = read_model_description(str(fmu_dir / "mpc.fmu"))
    v = {x.name: x for x in md.modelVariables}
    lines = [f"{v[k].type[0]} {v[k].valueReference} {float(x)!r}" for k, x in _inputs().items()]
    (tmp_path / "values.txt").write_text("\n".join(lines) + "\n")
    args = [str(host), str(unpacked / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"),
            (unpacked / "resources").as_uri(), md.guid, str(tmp_path / "values.txt"), str(STEPS), "0.01",
            *(str(v[n].valueReference) for n in COM)]
    env = {k: x for k, x in os.environ.items() if k not in ("LD_PRELOAD", "PYTHONHOME", "PYTHONPATH")}

    env = {"PATH": "/usr/bin:/bin"}      # no Python environment: the native FMU needs none

    proc = subprocess.run(args, capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rows = np.array([[float(x) for x in line.split(",")] for line in proc.stdout.split()])
    assert rows.shape == (STEPS, 3)
    assert np.max(np.abs(rows - expected)) <= 1e-9

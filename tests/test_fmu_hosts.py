"""mpc.fmu (native) outside this process's ismpc: a Python host without ismpc, and the C host
tests/native/fmi2_host.c with no Python environment at all."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from ismpc.fmus.fmi.plan_codec import encode_plan
from ismpc.fmus.mpc import ComState, IsMpc
from ismpc.robots import load_robot
from native.host import host_spec, needs_cc, parse_host_csv, run_host, unpack_fmu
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


@needs_cc
def test_a_c_host_runs_the_fmu_with_no_python_environment(host, fmu_dir, expected, tmp_path):
    """The C host tests/native/fmi2_host.c runs mpc.fmu alone, its environment holding no Python
    at all: the CoM after each step equals the Python core's to 1e-9, and the host frees the
    instance and unloads the binary without an error."""
    mpc = unpack_fmu(fmu_dir / "mpc.fmu", tmp_path / "mpc")
    spec = host_spec([mpc], 0.0, STEPS * 0.01, 0.01, set={f"mpc.{k}": x for k, x in _inputs().items()},
                     output=[f"mpc.{n}" for n in COM])
    env = {"PATH": "/usr/bin:/bin"}      # no Python environment: the native FMU needs none
    done = run_host(host, spec, tmp_path, env=env)
    assert done.returncode == 0, done.stderr
    assert "dlclose" not in done.stderr, done.stderr
    out = parse_host_csv(done.stdout)
    rows = np.column_stack([out[f"mpc.{n}"] for n in COM])[1:]     # row 0: the start, before a step
    assert rows.shape == (STEPS, 3)
    assert np.max(np.abs(rows - expected)) <= 1e-9

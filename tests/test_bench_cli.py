"""`ismpc bench` through the real entry point: the JSON shape, the tables, the errors."""
from __future__ import annotations

import contextlib
import io
import json
from importlib import metadata

import numpy as np
import pytest

from ismpc.cli.main import main

TICKS = 20


@pytest.fixture(scope="module")
def op3_report():
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["bench", "--robots", "op3", "--solvers", "proxqp", "--ticks", str(TICKS),
                     "--json"])
    assert code == 0, err.getvalue()
    assert err.getvalue() == ""           # --json: no progress lines
    return json.loads(out.getvalue())


def test_json_has_the_documented_shape(op3_report):
    assert set(op3_report) == {"machine", "mpc", "cosim"}
    (row,) = op3_report["mpc"]
    assert (row["robot"], row["solver"], row["ticks"]) == ("op3", "proxqp", TICKS)
    for key in ("median_ms", "p95_ms", "qp_z_median_ms", "qp_xy_median_ms"):
        assert isinstance(row[key], float) and row[key] > 0, key
    assert row["p95_ms"] >= row["median_ms"]
    # per tick, the MPC's own clock covers both solves: what is left (building) is >= 0
    assert row["build_median_ms"] >= 0
    assert row["delta_ms"] == pytest.approx(25.0)
    assert row["median_over_delta"] == pytest.approx(row["median_ms"] / 25.0, rel=1e-4)
    assert row["fallbacks"] == 0 and row["max_com_diff_m"] == 0.0   # proxqp is the reference


def test_the_measured_ticks_are_running(op3_report):
    """After the warm-up (stance and the walking step) every measured tick belongs to a
    running step: single support or flight, never a double support; OP3 at 0.5 m/s runs
    with 0.25 s single support and 0.1 s flight, so 20 ticks (0.5 s) include a flight."""
    (row,) = op3_report["mpc"]
    phases = row["phase_ticks"]
    assert sum(phases.values()) == TICKS
    assert phases["double"] == 0 and phases["flight"] >= 4 and phases["single"] >= 10
    assert row["warmup_ticks"] == 38          # 0.6 s stance + 0.35 s walking step, delta 25 ms
    assert row["speed_mps"] == 0.5


def test_machine_names_the_cpu_python_and_versions(op3_report):
    m = op3_report["machine"]
    assert m["cpu_model"] and m["cores"] >= 1
    assert m["packages"]["numpy"] == np.__version__
    assert m["packages"]["proxsuite"] == metadata.version("proxsuite")
    assert m["python"].count(".") == 2
    assert m["blas_threads"]["method"] in ("threadpoolctl", "openblas_ctypes", "none")


def test_cosim_rows_compare_the_fmu_with_the_core_in_process(op3_report):
    core, fmu = op3_report["cosim"]
    assert (core["kind"], fmu["kind"]) == ("in_process", "fmu_step")
    assert core["ticks"] == fmu["ticks"] == TICKS
    # the FMU carries the same core: the same CoM trajectory, tick for tick
    assert fmu["max_com_diff_m"] <= 1e-9
    assert fmu["fmu_tick_median_ms"] > 0 and fmu["fmi_overhead_median_ms"] > 0
    assert fmu["overhead_median_ms"] == pytest.approx(fmu["median_ms"] - core["median_ms"], abs=2e-6)


def test_the_table_has_every_column(capsys):
    code = main(["bench", "--robots", "op3", "--solvers", "proxqp", "--ticks", "5",
                 "--sections", "mpc", "-q"])
    out = capsys.readouterr().out
    assert code == 0
    header = out.splitlines()[4]
    for column in ("robot", "solver", "ticks", "median_ms", "p95_ms", "qp_z_med", "qp_xy_med",
                   "fallbacks", "med/delta", "max_com_diff_m vs proxqp"):
        assert column in header
    row = out.splitlines()[6].split()
    assert row[:3] == ["op3", "proxqp", "5"]
    assert out.startswith("machine: ") and "BLAS threads" in out.splitlines()[0]


@pytest.mark.parametrize("argv, expected", [
    (["--robots", "atlas"], "valid robots: hrp4, op3"),
    (["--solvers", "no_such_solver"], "available: proxqp"),
    (["--sections", "gpu"], "valid: mpc, cosim"),
    (["--ticks", "0"], "--ticks must be >= 1"),
])
def test_bad_options_exit_2_with_a_message(capsys, argv, expected):
    assert main(["bench", *argv, "--json"]) == 2
    captured = capsys.readouterr()
    assert expected in captured.err and captured.out == ""

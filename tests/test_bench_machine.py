"""One BLAS thread while the benchmark runs, restored after; the machine description; tables."""
from __future__ import annotations

import os

import numpy as np
import pytest

from ismpc.orchestrator.bench.report import format_table
from ismpc.orchestrator.bench.case import delta_ratios, time_stats
from ismpc.orchestrator.bench.machine import cpu_model
from ismpc.orchestrator.blas_threads import blas_thread_counts, single_blas_thread


def test_single_blas_thread_limits_and_restores_without_touching_the_environment():
    import scipy.linalg  # noqa: F401  (its own OpenBLAS, loaded by the context otherwise)

    before_env = dict(os.environ)
    before = blas_thread_counts()
    if not before:
        pytest.skip("no OpenBLAS with a thread count is loaded in this process")
    with single_blas_thread() as info:
        assert info["method"] in ("threadpoolctl", "openblas_ctypes")
        assert info["threads"] == 1 and info["before"] == before
        assert set(blas_thread_counts().values()) == {1}
        a = np.arange(9.0).reshape(3, 3)
        assert np.allclose(a @ np.eye(3), a)     # the BLAS still computes
    assert blas_thread_counts() == before
    assert dict(os.environ) == before_env


def test_cpu_model_is_the_one_in_proc_cpuinfo():
    with open("/proc/cpuinfo") as f:
        names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
    assert cpu_model() == (names[0] if names else cpu_model())


def test_time_stats_and_ratios():
    s = time_stats("", [1.0, 2.0, 3.0, 4.0, 100.0])
    assert s["median_ms"] == 3.0 and s["max_ms"] == 100.0 and s["mean_ms"] == 22.0
    assert s["p95_ms"] == pytest.approx(4.0 + 0.8 * 96.0)          # linear interpolation
    r = delta_ratios({"median_ms": 0.5, "p95_ms": 1.0}, 10.0)
    assert r == {"median_over_delta": 0.05, "p95_over_delta": 0.1, "times_under_delta": 20.0}


def test_format_table_aligns_and_marks_missing_values():
    text = format_table([{"a": "x", "b": 1.23456}, {"a": "long", "b": None}],
                        [("A", "a", "s"), ("B", "b", ".2f"), ("C", "c", "d")])
    lines = text.splitlines()
    assert lines[0].split() == ["A", "B", "C"]
    assert lines[2].split() == ["x", "1.23", "-"] and lines[3].split() == ["long", "-", "-"]
    assert len({len(line) for line in lines}) == 1


def test_a_registered_row_function_joins_its_section(monkeypatch):
    from ismpc.orchestrator.bench import report as bench

    seen = []

    def walking_rtf(opts):
        seen.append(opts)
        return [{"robot": r, "kind": "walking_rtf", "real_time_factor": 0.5} for r in opts.robots]

    monkeypatch.setitem(bench.SECTIONS, "cosim", [])
    bench.register_rows("cosim", walking_rtf)
    opts = bench.BenchOptions(robots=("op3",), ticks=3)
    report = bench.bench_report(opts, sections=("cosim",))
    assert set(report) == {"machine", "cosim"} and seen == [opts]
    assert report["cosim"] == [{"robot": "op3", "kind": "walking_rtf", "real_time_factor": 0.5}]
    assert "walking_rtf" in bench.format_report(report)

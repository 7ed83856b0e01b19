"""`ismpc bench`: the report, made of sections of rows, and its text tables.

A section is a name ("mpc", "cosim") and a list of row functions, each taking
the BenchOptions and returning a list of dicts (one per table row). The report
is {"machine": {...}, "<section>": [rows...], ...}, measured with the BLAS
limited to one thread. More rows join a section through register_rows(), e.g.
the real-time factor of a walking run under "cosim".
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from ismpc.fmus.common.errors import ConfigError

from ismpc.orchestrator.bench.machine import machine_info
from ismpc.orchestrator.blas_threads import single_blas_thread
from ismpc.orchestrator.bench.mpc import bench_mpc, check_solvers

ROBOTS = ("hrp4", "op3")


@dataclass(frozen=True)
class BenchOptions:
    """What to measure. ticks: measured MPC ticks per row; warmup_ticks None: up to the first
    running step. solvers None: every installed one. fmu_path None: mpc.fmu is built."""

    robots: tuple[str, ...] = ROBOTS
    solvers: tuple[str, ...] | None = None
    ticks: int = 500
    warmup_ticks: int | None = None
    fmu_path: Path | None = None
    progress: Callable[[str], None] | None = None


RowFunction = Callable[[BenchOptions], list[dict]]


def mpc_rows(opts: BenchOptions) -> list[dict]:
    return bench_mpc(opts.robots, opts.solvers, opts.ticks, opts.warmup_ticks, opts.progress)


def fmu_step_rows(opts: BenchOptions) -> list[dict]:
    """In-process against mpc.fmu per robot (default solver); the FMU is built once."""
    import shutil
    import tempfile

    from ismpc.orchestrator.bench.cosim import bench_fmu_step

    fmu_path, tmp = opts.fmu_path, None
    if fmu_path is None:
        from ismpc.fmus.fmi.build import build_fmu

        tmp = tempfile.mkdtemp(prefix="ismpc_bench_fmu_")
        if opts.progress is not None:
            opts.progress("cosim: building mpc.fmu")
        fmu_path = build_fmu("mpc", Path(tmp))
    rows = []
    try:
        for robot in opts.robots:
            if opts.progress is not None:
                opts.progress(f"cosim {robot}: in-process and through mpc.fmu")
            rows += bench_fmu_step(robot, opts.ticks, opts.warmup_ticks, fmu_path)
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    return rows


def walking_rows(opts: BenchOptions) -> list[dict]:
    from ismpc.orchestrator.bench.rtf import walking_rtf_rows

    return walking_rtf_rows(opts)


SECTIONS: dict[str, list[RowFunction]] = {"mpc": [mpc_rows], "cosim": [fmu_step_rows, walking_rows]}


def register_rows(section: str, rows: RowFunction) -> None:
    """Add a row function to a section (a new section is created)."""
    SECTIONS.setdefault(section, []).append(rows)


def check_options(opts: BenchOptions, sections: Sequence[str]) -> None:
    unknown = [s for s in sections if s not in SECTIONS]
    if unknown:
        raise ConfigError(f"unknown bench section(s) {unknown}; valid: {', '.join(SECTIONS)}")
    bad = [r for r in opts.robots if r not in ROBOTS]
    if bad or not opts.robots:
        raise ConfigError(f"unknown robot(s) {bad or '(none given)'}; valid robots: {', '.join(ROBOTS)}")
    if opts.solvers is not None:
        check_solvers(opts.solvers)
    if opts.ticks < 1:
        raise ConfigError(f"--ticks must be >= 1, got {opts.ticks}")
    if opts.warmup_ticks is not None and opts.warmup_ticks < 0:
        raise ConfigError(f"--warmup must be >= 0, got {opts.warmup_ticks}")


def bench_report(opts: BenchOptions, sections: Sequence[str] = ("mpc", "cosim")) -> dict:
    """{"machine": machine_info, section: rows, ...}, measured with one BLAS thread."""
    check_options(opts, sections)
    with single_blas_thread() as blas:
        report: dict = {"machine": machine_info(blas)}
        for name in sections:
            report[name] = [row for fn in SECTIONS[name] for row in fn(opts)]
    return report


# -- text tables --------------------------------------------------------------------------
# section -> (header, key, format); a missing key prints "-"
COLUMNS: dict[str, list[tuple[str, str, str]]] = {
    "mpc": [("robot", "robot", "s"), ("solver", "solver", "s"), ("ticks", "ticks", "d"),
            ("median_ms", "median_ms", ".3f"), ("p95_ms", "p95_ms", ".3f"),
            ("cpu_med", "cpu_median_ms", ".3f"), ("cpu_p95", "cpu_p95_ms", ".3f"),
            ("qp_z_med", "qp_z_median_ms", ".3f"), ("qp_xy_med", "qp_xy_median_ms", ".3f"),
            ("build_med", "build_median_ms", ".3f"), ("fallbacks", "fallbacks", "d"),
            ("xy_by_proxqp", "xy_proxqp_ticks", "d"),
            ("over_delta", "over_delta_ticks", "d"), ("med/delta", "median_over_delta", ".3f"),
            ("x_under", "times_under_delta", ".1f"),
            ("max_com_diff_m vs proxqp", "max_com_diff_m", ".1e")],
    "cosim": [("robot", "robot", "s"), ("kind", "kind", "s"), ("ticks", "ticks", "d"),
              ("median_ms", "median_ms", ".3f"), ("p95_ms", "p95_ms", ".3f"),
              ("cpu_med", "cpu_median_ms", ".3f"), ("fmu_tick_med", "fmu_tick_median_ms", ".3f"),
              ("fmi_overhead_med", "fmi_overhead_median_ms", ".3f"),
              ("vs_in_process_med", "overhead_median_ms", ".3f"),
              ("med/delta", "median_over_delta", ".3f"), ("max_com_diff_m", "max_com_diff_m", ".1e"),
              ("rtf", "real_time_factor", ".2f")],
}


def _cell(row: dict, key: str, fmt: str) -> str:
    value = row.get(key)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    try:
        return format(value, fmt)
    except (TypeError, ValueError):
        return str(value)


def format_table(rows: list[dict], columns: list[tuple[str, str, str]] | None = None) -> str:
    """Aligned text table; columns None: every key of the first row."""
    if columns is None:
        columns = [(k, k, "") for k in (rows[0] if rows else {})]
    cells = [[h for h, _, _ in columns]] + [[_cell(r, k, f) for _, k, f in columns] for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(columns))]
    lines = ["  ".join(c.rjust(w) if j else c.ljust(w) for j, (c, w) in enumerate(zip(line, widths)))
             for line in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def format_report(report: dict) -> str:
    """The machine line and one table per section."""
    m = report.get("machine", {})
    pk = m.get("packages", {})
    blas = m.get("blas_threads", {})
    out = [f"machine: {m.get('cpu_model', '?')}, {m.get('cores', '?')} cores, load "
           f"{m.get('load_average_1_5_15')}, Python {m.get('python')}, numpy {pk.get('numpy', '?')}, "
           f"numba {pk.get('numba', '?')}, proxsuite {pk.get('proxsuite', '?')}; BLAS threads: {blas.get('threads')} "
           f"({blas.get('method', '?')})",
           "times per tick in ms: wall clock (perf_counter), which includes preemption on a busy "
           "machine; cpu_*: process CPU time; x_under: delta / median"]
    for name, rows in report.items():
        if name == "machine":
            continue
        out += ["", f"[{name}]", format_table(rows, COLUMNS.get(name)) if rows else "(no rows)"]
    return "\n".join(out)

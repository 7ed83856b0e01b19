"""`ismpc bench`: MPC tick time per robot and QP solver over a running plan, and the co-simulation cost.

Prints a table per section; with --json prints {"machine": {...}, "mpc": [rows],
"cosim": [rows]} on stdout (progress goes to stderr unless --json or --quiet).
median_ms / p95_ms are wall-clock times per tick (time.perf_counter), so on a busy
machine they include preemption; cpu_median_ms is process CPU time. The BLAS is
limited to one thread while measuring (ismpc.orchestrator.bench.machine).
"""
from __future__ import annotations

import argparse
import json
import math
import sys


def _names(values: list[str] | None) -> tuple[str, ...] | None:
    """Names given as `a b`, `a,b` or repeated options."""
    if values is None:
        return None
    return tuple(n for v in values for n in v.split(",") if n)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robots", nargs="+", action="extend", metavar="ROBOT",
                        help="robots to benchmark: hrp4, op3 (default: both)")
    parser.add_argument("--solvers", nargs="+", action="extend", metavar="SOLVER",
                        help="QP solvers: proxqp (default: exact active sets, ProxQP workspaces "
                             "when they do not settle) and any "
                             "installed qpsolvers name (default: every installed one)")
    parser.add_argument("--ticks", type=int, default=500,
                        help="measured MPC ticks per row (default 500)")
    parser.add_argument("--warmup", type=int, default=None, metavar="TICKS",
                        help="unmeasured ticks first (default: up to the first running step)")
    parser.add_argument("--sections", nargs="+", action="extend", metavar="SECTION",
                        help="mpc (tick per solver), cosim (mpc.fmu step vs in-process); "
                             "default: all")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress on stderr")


def _json_safe(value):
    """NaN and infinities become null (JSON has no such numbers)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def run(args: argparse.Namespace) -> int:
    from ismpc.fmus.common.errors import IsmpcError
    from ismpc.orchestrator.bench.report import ROBOTS, SECTIONS, BenchOptions, bench_report, format_report

    def progress(text: str) -> None:
        print(f"ismpc bench: {text}", file=sys.stderr, flush=True)

    opts = BenchOptions(robots=_names(args.robots) or ROBOTS, solvers=_names(args.solvers),
                        ticks=args.ticks, warmup_ticks=args.warmup,
                        progress=None if (args.json or args.quiet) else progress)
    sections = _names(args.sections) or tuple(SECTIONS)
    try:
        report = bench_report(opts, sections)
    except IsmpcError as exc:
        print(f"ismpc bench: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(_json_safe(report), indent=2))
    else:
        print(format_report(report))
    return 0

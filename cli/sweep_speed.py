"""Top running speed of HRP-4: 10 m on flat ground at each commanded speed, the highest that passes.

The scenarios are those of ismpc.orchestrator.sweep (walk at 0.3 m/s for 2 s, then the command
steps to the speed under test); every run leaves its log and summary under --out like `ismpc
run`. Exit status 0 when the sweep ran (whatever its result), 2 on bad arguments.
"""
from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from ismpc.orchestrator.sweep import DEFAULT_SPEEDS_MPS

    parser.add_argument("--speeds", type=float, nargs="+", default=list(DEFAULT_SPEEDS_MPS),
                        metavar="MPS", help="commanded speeds, m/s (default: %(default)s)")
    parser.add_argument("--plant", choices=("pybullet", "model"), default="pybullet",
                        help="pybullet (default): the robot in physics; model: the MPC's point mass")
    parser.add_argument("--controllers", choices=("fmu", "inprocess"), default="inprocess",
                        help="inprocess (default) or the FMU chain")
    parser.add_argument("--jobs", type=int, default=1, help="speeds run in parallel (default 1)")
    parser.add_argument("--out", default="runs/sweep", help="output folder (default runs/sweep)")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")


def run(args: argparse.Namespace) -> int:
    from ismpc.orchestrator.batch import RunRequest, run_batch
    from ismpc.orchestrator.scenario import ScenarioError, parse_scenario
    from ismpc.orchestrator.sweep import format_sweep, sweep_result, sweep_scenario_yaml

    bad = [v for v in args.speeds if not v > 0.0]
    if bad or args.jobs < 1:
        print(f"ismpc sweep-speed: speeds must be > 0 (got {bad}) and --jobs >= 1", file=sys.stderr)
        return 2
    speeds = sorted(set(args.speeds))
    try:
        scenarios = [parse_scenario(sweep_scenario_yaml(v), f"<sweep {v} m/s>") for v in speeds]
    except ScenarioError as exc:
        print("\n".join(exc.problems), file=sys.stderr)
        return 2
    requests = [RunRequest(s, args.out, args.plant, None, False, args.controllers) for s in scenarios]
    result = sweep_result(speeds, run_batch(requests, args.jobs))
    if args.json:
        print(json.dumps({"top_speed_mps": result.top_speed_mps, "rows": result.rows}, indent=1))
    else:
        print(format_sweep(result))
    return 0

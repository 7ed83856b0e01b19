"""Top running speed of HRP-4: 10 m on flat ground at each commanded speed and ground friction,
the highest speed whose every run passes, with the steady speed the robot measured there.

The scenarios are those of ismpc.orchestrator.sweep (walk at 0.3 m/s for 2 s, then the command
rises at --accel to the speed under test, planner T_bar --t-bar); each speed runs once per
--frictions value, and every run leaves its log and summary under --out like `ismpc run`.
Exit status 0 when the sweep ran (whatever its result), 2 on bad arguments.
"""
from __future__ import annotations

import argparse
import json
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from ismpc.orchestrator.sweep import (DEFAULT_ACCEL_MPS2, DEFAULT_FRICTIONS, DEFAULT_SPEEDS_MPS,
                                          DEFAULT_T_BAR_S)

    parser.add_argument("--speeds", type=float, nargs="+", default=list(DEFAULT_SPEEDS_MPS),
                        metavar="MPS", help="commanded speeds, m/s (default: %(default)s)")
    parser.add_argument("--frictions", type=float, nargs="+", default=list(DEFAULT_FRICTIONS),
                        metavar="MU", help="ground frictions, one run each per speed (default: %(default)s)")
    parser.add_argument("--t-bar", dest="t_bar_s", type=float, default=DEFAULT_T_BAR_S, metavar="S",
                        help="planner nominal step duration T_bar, s (default %(default)s; the other "
                             "planner values are the robot's)")
    parser.add_argument("--accel", dest="accel_mps2", type=float, default=DEFAULT_ACCEL_MPS2,
                        metavar="MPS2", help="rise of the command from 0.3 m/s to the speed, m/s^2 "
                                             "(default %(default)s)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="override a key of every run's scenario, as `ismpc run --set` (e.g. "
                             "plant.flight_com_z_gain=0.3)")
    parser.add_argument("--plant", choices=("pybullet", "model"), default="pybullet",
                        help="pybullet (default): the robot in physics; model: the MPC's point mass")
    parser.add_argument("--controllers", choices=("fmu", "inprocess"), default="inprocess",
                        help="inprocess (default) or the FMU chain")
    parser.add_argument("--jobs", type=int, default=1, help="runs in parallel (default 1)")
    parser.add_argument("--out", default="runs/sweep", help="output folder (default runs/sweep)")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")


def _bad_options(args: argparse.Namespace) -> list[str]:
    bad = []
    if any(not v > 0.0 for v in args.speeds):
        bad.append(f"--speeds must be > 0 (got {args.speeds})")
    if any(not mu > 0.0 for mu in args.frictions):
        bad.append(f"--frictions must be > 0 (got {args.frictions})")
    if not args.t_bar_s > 0.0:
        bad.append(f"--t-bar must be > 0 s (got {args.t_bar_s})")
    if not args.accel_mps2 > 0.0:
        bad.append(f"--accel must be > 0 m/s^2 (got {args.accel_mps2})")
    if args.jobs < 1:
        bad.append(f"--jobs must be >= 1 (got {args.jobs})")
    return bad


def run(args: argparse.Namespace) -> int:
    from ismpc.orchestrator.batch import RunRequest, run_batch
    from ismpc.orchestrator.scenario.load import ScenarioError, parse_scenario
    from ismpc.orchestrator.sweep import (format_sweep, friction_overrides, run_steady_speed_mps,
                                          sweep_json, sweep_result, sweep_scenario_yaml)

    bad = _bad_options(args)
    if bad:
        for message in bad:
            print(f"ismpc sweep-speed: {message}", file=sys.stderr)
        return 2
    speeds, frictions = sorted(set(args.speeds)), sorted(set(args.frictions))
    try:
        scenarios = [parse_scenario(sweep_scenario_yaml(v, t_bar_s=args.t_bar_s, accel_mps2=args.accel_mps2),
                                    f"<sweep {v} m/s>", [*args.overrides, *friction_overrides(v, mu)])
                     for v in speeds for mu in frictions]
    except ScenarioError as exc:
        print("\n".join(str(p) for p in exc.problems), file=sys.stderr)
        return 2
    requests = [RunRequest(s, args.out, args.plant, None, False, args.controllers) for s in scenarios]
    summaries = run_batch(requests, args.jobs)
    if len(summaries) < len(requests):   # interrupted: the runs not made count as failed
        summaries += [{"name": r.scenario.name, "passed": False, "metrics": {}, "status": "interrupted"}
                      for r in requests[len(summaries):]]
    steady = [run_steady_speed_mps(s.get("run_dir"), s.get("status") != "completed") for s in summaries]
    result = sweep_result(speeds, frictions, summaries, steady)
    if args.json:
        print(json.dumps(sweep_json(result), indent=1))
    else:
        print(format_sweep(result))
    return 0

"""`ismpc run [FILE...]`: run scenarios (the embedded default when none); exit 0 all passed, 1 a
criterion failed, 2 invalid input (nothing simulated)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ismpc.orchestrator.executors import EXECUTOR_HELP, ExecutorError, executor_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="*", metavar="FILE",
                        help="scenario YAML files (none: the embedded HRP-4 flat walk)")
    parser.add_argument("--plant", choices=("pybullet", "model"), default="pybullet",
                        help="pybullet (physics, default) or model (the MPC's point-mass VH-IP model)")
    parser.add_argument("--controllers", choices=("fmu", "inprocess"), default="fmu",
                        help="fmu (default): co-simulate planner.fmu, mpc.fmu, kinematics.fmu and estimator.fmu with "
                             "FMPy; inprocess: call the same cores directly (same trajectory, faster)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="override a scenario key after reading each file (value read as YAML)")
    parser.add_argument("--out", default="runs", help="folder of the run outputs (default: runs)")
    parser.add_argument("--jobs", type=int, default=1, help="scenarios run in parallel processes")
    parser.add_argument("--executor", type=executor_argument, default="local", help=EXECUTOR_HELP)
    parser.add_argument("--junit", metavar="FILE", help="write a JUnit XML report")
    parser.add_argument("--json", action="store_true", help="print the summaries as JSON")
    parser.add_argument("--gui", action="store_true", help="show the PyBullet window")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    parser.add_argument("--video", action="store_true",
                        help="render each run's video.mp4 beside its plots (as `ismpc video` does)")


def run(args: argparse.Namespace) -> int:
    from ismpc.orchestrator.batch import RunRequest, format_table, run_batch, write_junit
    from ismpc.orchestrator.scenario.default import DEFAULT_SCENARIO_YAML
    from ismpc.orchestrator.scenario.load import ScenarioError, load_scenario, parse_scenario

    if args.jobs < 1:
        print("ismpc run: --jobs must be >= 1", file=sys.stderr)
        return 2
    scenarios, problems = [], []
    sources = args.files or [None]
    for src in sources:
        try:
            if src is None:
                scenarios.append(parse_scenario(DEFAULT_SCENARIO_YAML, "<default scenario>", args.overrides,
                                                default_name="hrp4-walk-flat"))
            else:
                scenarios.append(load_scenario(src, args.overrides))
        except ScenarioError as exc:
            problems.extend(exc.problems)
    if problems:
        for p in problems:
            print(p, file=sys.stderr)
        print("ismpc run: invalid input, nothing simulated", file=sys.stderr)
        return 2
    names = [s.name for s in scenarios]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        print(f"ismpc run: several scenarios are named {dup}: their outputs would collide in "
              f"{args.out}/<name>; give them distinct `name:` keys", file=sys.stderr)
        return 2
    requests = [RunRequest(s, args.out, args.plant, True if args.gui else None, not args.no_plots,
                           args.controllers, video=args.video) for s in scenarios]
    try:
        summaries = run_batch(requests, args.jobs, executor=args.executor)
    except ExecutorError as exc:
        print(f"ismpc run: {exc}; nothing simulated", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ismpc run: interrupted; the runs so far left their logs and summaries", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(summaries, indent=1, default=str))
    else:
        print(format_table(summaries))
        for s in summaries:
            print(f"{s['name']}: outputs in {s['run_dir']}/ (summary.json, log.mcap"
                  f"{', *.png' if s.get('plots') else ''}{', ' + Path(s['video']).name if s.get('video') else ''})")
    if args.junit:
        write_junit(args.junit, summaries)
    return 0 if all(s["passed"] for s in summaries) else 1

"""`ismpc robustness FILE...`: run each scenario under a set of perturbations and print the pass
rates (per scenario, per perturbation, overall); exit 0 every scenario reaches --min-pass-rate,
1 one does not, 2 invalid input (nothing simulated)."""
from __future__ import annotations

import argparse
import json
import sys

from ismpc.orchestrator.executors import EXECUTOR_HELP, executor_argument


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="*", metavar="FILE", help="scenario YAML files")
    parser.add_argument("--perturbations", default="default", metavar="NAME",
                        help="a set (default, quick) or comma-separated perturbation names; --list shows them")
    parser.add_argument("--list", action="store_true", help="print the perturbation sets and exit")
    parser.add_argument("--min-pass-rate", type=float, default=0.95, metavar="X",
                        help="pass rate in [0, 1] every scenario must reach for exit 0 (default 0.95)")
    parser.add_argument("--jobs", type=int, default=1, help="runs in parallel (processes or Dask workers)")
    parser.add_argument("--executor", type=executor_argument, default="local", help=EXECUTOR_HELP)
    parser.add_argument("--plant", choices=("pybullet", "model"), default="pybullet",
                        help="pybullet (physics, default) or model (the MPC's point-mass model, which "
                             "most plant perturbations do not change)")
    parser.add_argument("--controllers", choices=("fmu", "inprocess"), default="fmu",
                        help="fmu (default) or inprocess (the same cores called directly, faster)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="override a scenario key of every run (before the perturbation's own)")
    parser.add_argument("--out", default="runs/robustness",
                        help="folder of the runs' outputs, DIR/<scenario>--<perturbation> (default: runs/robustness)")
    parser.add_argument("--plots", action="store_true", help="make each run's PNG figures")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def run(args: argparse.Namespace) -> int:
    from ismpc.orchestrator.robustness import SETS, select
    from ismpc.orchestrator.robustness.perturbations import PERTURBATIONS

    if args.list:
        for name, members in SETS.items():
            print(f"{name}: {', '.join(members)}")
        for p in PERTURBATIONS.values():
            print(f"  {p.name}: {' '.join('--set ' + o for o in p.overrides)}  ({p.doc})")
        return 0
    problems = []
    if not args.files:
        problems.append("no scenario FILE given")
    if args.jobs < 1:
        problems.append("--jobs must be >= 1")
    if not 0.0 <= args.min_pass_rate <= 1.0:
        problems.append(f"--min-pass-rate must be in [0, 1], got {args.min_pass_rate:g}")
    try:
        perturbations = select(args.perturbations)
    except ValueError as exc:
        problems.append(f"--perturbations: {exc}")
        perturbations = []
    if problems:
        return _invalid(problems)
    return _bench(args, perturbations)


def _invalid(problems: list[str]) -> int:
    for p in problems:
        print(p, file=sys.stderr)
    print("ismpc robustness: invalid input, nothing simulated", file=sys.stderr)
    return 2


def _bench(args: argparse.Namespace, perturbations) -> int:
    from ismpc.orchestrator.batch import RunRequest, run_batch
    from ismpc.orchestrator.executors import ExecutorError
    from ismpc.orchestrator.robustness.bench import aggregate, exit_code, expand, format_report, run_record

    runs, problems = expand(args.files, perturbations, args.overrides)
    if problems:
        return _invalid(problems)
    requests = [RunRequest(r.run_scenario, args.out, args.plant, None, args.plots, args.controllers)
                for r in runs]
    try:
        summaries = run_batch(requests, args.jobs, executor=args.executor)
    except ExecutorError as exc:
        return _invalid([str(exc)])
    except KeyboardInterrupt:
        print("ismpc robustness: interrupted; the runs so far left their logs and summaries", file=sys.stderr)
        return 1
    if len(summaries) < len(runs):   # a stop request ended the batch: no rates of a partial bench
        print("ismpc robustness: interrupted; no pass rates", file=sys.stderr)
        return 1
    report = aggregate([run_record(r, s) for r, s in zip(runs, summaries)], args.min_pass_rate)
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        print(format_report(report))
        failed = [s for s in summaries if not s["passed"]]
        if failed:
            from ismpc.orchestrator.batch import failing_criterion

            print("\nfailed runs (outputs in " + args.out + "/<run>/):")
            for s in failed:
                print(f"  {s['name']}: {failing_criterion(s) or s.get('status', '')}")
    return exit_code(report)

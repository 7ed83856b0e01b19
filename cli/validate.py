"""`ismpc validate FILE...`: check scenario files; exit 0 when all are valid (warnings about
terrain the robot cannot take or commands beyond its speed range included), 2 otherwise."""
from __future__ import annotations

import argparse

from ismpc.orchestrator.scenario.load import check_file


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help="scenario YAML files")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY.PATH=VALUE",
                        help="override a key after reading each file, e.g. mpc.solver=osqp or "
                             "command[1].vx_mps=0.5 (value read as YAML); repeatable")
    parser.add_argument("-q", "--quiet", action="store_true", help="print problems only")


def run(args: argparse.Namespace) -> int:
    """Print every problem and warning as FILE:LINE: key.path: message; 0 if no problem, 2
    otherwise."""
    failed = 0
    for file in args.files:
        problems, warnings = check_file(file, args.overrides)
        for problem in problems + warnings:
            print(problem)
        if problems:
            failed += 1
        elif not args.quiet:
            print(f"{file}: valid" + (f" ({len(warnings)} warning(s))" if warnings else ""))
    if failed and not args.quiet:
        print(f"{failed} of {len(args.files)} file(s) invalid")
    return 2 if failed else 0

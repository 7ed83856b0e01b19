"""`ismpc build-fmus --out DIR`: write DIR/planner.fmu, DIR/mpc.fmu, DIR/kinematics.fmu,
DIR/estimator.fmu (FMI 2.0 CS)."""
from __future__ import annotations

import sys
from pathlib import Path


def add_arguments(parser) -> None:
    parser.add_argument("--out", type=Path, default=Path("build/fmus"),
                        help="output folder (default: build/fmus)")
    parser.add_argument("--only", choices=("planner", "mpc", "kinematics", "estimator"), action="append",
                        help="build only this FMU (repeatable)")
    parser.add_argument("--no-cache", action="store_true",
                        help="build anew instead of copying the FMUs built before from the same "
                             "sources (kept in $ISMPC_CACHE_DIR/fmus or ~/.cache/ismpc/fmus)")
    parser.add_argument("--markdown", action="store_true",
                        help="also print the variable tables and host requirements (README text)")


def run(args) -> int:
    from ismpc.fmus.fmi.build import build_fmus, fmu_variables_markdown, host_requirements_markdown
    from ismpc.fmus.common.errors import IsmpcError

    kinds = tuple(args.only) if args.only else ("planner", "mpc", "kinematics", "estimator")
    try:
        paths = build_fmus(args.out, kinds, cache=not args.no_cache)
    except IsmpcError as exc:
        print(f"ismpc build-fmus: {exc}", file=sys.stderr)
        return 2
    for path in paths:
        print(path)
    if args.markdown:
        print()
        print(host_requirements_markdown())
        for path in paths:
            print(fmu_variables_markdown(path))
    return 0

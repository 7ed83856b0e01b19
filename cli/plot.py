"""`ismpc plot LOG`: the paper's figures (PNG) from a run log.

Exit codes: 0 figures written; 1 the log holds none of the signals of any
figure; 2 the file is missing or not a valid MCAP log.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", type=Path, help="run log, e.g. runs/<name>/log.mcap")
    parser.add_argument("--out", type=Path, default=None,
                        help="folder for the PNG files (default: the log's folder)")
    parser.add_argument("--recover", action="store_true",
                        help="read a log whose writer was killed (no footer) up to its last complete chunk")


def run(args: argparse.Namespace) -> int:
    from ismpc.orchestrator.log.mcap_log import LogError
    from ismpc.orchestrator.log.plots import make_plots

    notes: list[str] = []
    try:
        paths = make_plots(args.log, args.out, recover=args.recover, on_note=notes.append)
    except LogError as exc:
        print(f"ismpc plot: {exc}", file=sys.stderr)
        return 2
    for note in notes:
        print(f"ismpc plot: {note}", file=sys.stderr)
    for path in paths:
        print(path)
    if not paths:
        print(f"ismpc plot: {args.log} has no signal that a figure needs (/mpc/output, /plant/state)",
              file=sys.stderr)
        return 1
    return 0

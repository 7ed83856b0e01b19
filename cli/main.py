"""`ismpc` command line: one module per subcommand, each with add_arguments(parser) and run(args) -> int."""
from __future__ import annotations

import argparse
import importlib
import sys

# subcommand -> module under ismpc.cli
COMMANDS = {
    "run": "run",
    "validate": "validate",
    "schema": "schema",
    "bench": "bench",
    "build-fmus": "build_fmus",
    "plot": "plot",
    "video": "video",
    "sweep-speed": "sweep_speed",
    "robustness": "robustness",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ismpc", description="IS-MPC humanoid gait generation")
    sub = parser.add_subparsers(dest="command")
    for name, module_name in COMMANDS.items():
        module = importlib.import_module(f"ismpc.cli.{module_name}")
        p = sub.add_parser(name, help=module.__doc__.strip().splitlines()[0] if module.__doc__ else None)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        argv = ["run"]  # `ismpc` alone runs the embedded default scenario
    args = build_parser().parse_args(argv)
    if args.command is None:
        args = build_parser().parse_args(["run", *argv])
    return int(args._run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())

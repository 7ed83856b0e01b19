"""`ismpc schema`: print the JSON Schema of scenario files (or, with --markdown, the key table)."""
from __future__ import annotations

import argparse
import json

from ismpc.orchestrator.scenario.keys import keys_markdown
from ismpc.orchestrator.scenario.schema import scenario_json_schema


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--markdown", action="store_true",
                        help="print the table of scenario keys in markdown instead")


def run(args: argparse.Namespace) -> int:
    if args.markdown:
        print(keys_markdown(), end="")
    else:
        print(json.dumps(scenario_json_schema(), indent=2))
    return 0

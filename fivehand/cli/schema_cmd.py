"""``fivehand schema grasp|job|object``: print the JSON Schema of a file format."""

from __future__ import annotations

import argparse
import json

from .common import add_output_arguments, check_output, emit


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand schema`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "schema",
        help="print the JSON Schema of a file format: grasp | job | object | design",
        description="Print the JSON Schema (draft 2020-12) of a grasp document, a synthesize job file, an "
        "object spec or a design sweep file.",
    )
    p.add_argument("name", metavar="FORMAT", help="grasp | job | object | design")
    add_output_arguments(p, "write to this file (atomically) instead of stdout")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand schema`` with the parsed ``args``; returns the exit code."""
    from ..document.schema import json_schema

    check_output(args.output, args.force)
    emit(json.dumps(json_schema(args.name), indent=2) + "\n", args.output, args.force, args)
    return 0

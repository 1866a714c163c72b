"""``fivehand types``: the grasp types fivehand synthesises, with their definitions."""

from __future__ import annotations

import argparse
import json


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand types`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "types",
        help="list the grasp types (Feix taxonomy) that synthesize can make",
        description=__doc__,
        epilog="Use a name in a job file: grasps: {type: tripod, count: 5}, or type: all.",
    )
    p.add_argument("name", nargs="?", help="one type's full template (default: the table of all)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand types`` with the parsed ``args``; returns the exit code."""
    from ..grasp_types import grasp_type, grasp_types

    types = [grasp_type(args.name)] if args.name else list(grasp_types().values())
    if args.json:
        print(json.dumps([t.to_dict() for t in types], indent=2))
        return 0
    for t in types:
        touch = ", ".join(f"{p} {r}" for p, r in t.contacts.items() if r != "none")
        lo, hi = t.width
        print(f"{t.feix:>2}  {t.name:<20} {t.title} ({t.power}, {t.opposition} opposition, thumb {t.thumb})")
        print(f"    {t.definition}")
        print(f"    touch: {touch}; objects: {'/'.join(t.shapes)}, {lo:g}-{hi:g} HL wide")
    return 0

"""``fivehand info``: segment lengths, joint table, DoF, mass and neutral tips."""

from __future__ import annotations

import argparse
import json

from .common import add_hand_arguments, hand_parameters


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand info`` to the subcommands ``sub``."""
    p = sub.add_parser("info", help="print a hand's dimensions and joints", description=__doc__)
    add_hand_arguments(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand info`` with the parsed ``args``; returns the exit code."""
    from ..hand.hand import load_hand
    from ..report.info import format_info, hand_info

    info = hand_info(load_hand(hand_parameters(args)))
    print(json.dumps(info, indent=2) if args.json else format_info(info), end="" if not args.json else "\n")
    return 0

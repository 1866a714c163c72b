"""``fivehand srdf``: write the hand's SRDF (planning groups, named poses, disabled collision pairs)."""

from __future__ import annotations

import argparse

from .common import add_hand_arguments, add_output_arguments, check_output, emit, hand_parameters


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand srdf`` to the subcommands ``sub``."""
    p = sub.add_parser("srdf", help="write the SRDF of a hand (MoveIt, Pinocchio)", description=__doc__)
    add_hand_arguments(p)
    add_output_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand srdf`` with the parsed ``args``; returns the exit code."""
    from ..export.mjcf import to_text
    from ..export.srdf import build_srdf

    check_output(args.output, args.force)
    emit(to_text(build_srdf(hand_parameters(args))), args.output, args.force, args)
    return 0

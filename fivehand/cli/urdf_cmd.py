"""``fivehand urdf``: render the hand's URDF to a file or stdout."""

from __future__ import annotations

import argparse

from .common import add_hand_arguments, add_output_arguments, check_output, emit, hand_parameters


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand urdf`` to the subcommands ``sub``."""
    p = sub.add_parser("urdf", help="write the URDF of a hand", description=__doc__)
    add_hand_arguments(p)
    add_output_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand urdf`` with the parsed ``args``; returns the exit code."""
    from ..hand.render import render_urdf

    check_output(args.output, args.force)
    emit(render_urdf(hand_parameters(args)), args.output, args.force, args)
    return 0

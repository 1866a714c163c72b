"""Helpers shared by the CLI sub-commands: hand arguments and safe output."""

from __future__ import annotations

import argparse
import sys

from ..atomic import OutputError, write_text_atomic

__all__ = ["OutputError", "add_hand_arguments", "emit", "hand_parameters", "write_text_atomic"]


def add_hand_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--hl --hb --side --proportions`` (validated later by HandParameters)."""
    parser.add_argument("--hl", default="0.19", help="hand length HL in metres (default 0.19)")
    parser.add_argument("--hb", default="0.09", help="hand breadth HB in metres (default 0.09)")
    parser.add_argument("--side", default="right", help="right | left (default right)")
    parser.add_argument(
        "--proportions", default="paper", help="paper | buchholz (default paper)"
    )


def hand_parameters(args: argparse.Namespace):
    """The validated :class:`~fivehand.HandParameters` named by the hand arguments."""
    from ..parameters import HandParameters

    return HandParameters(hl=args.hl, hb=args.hb, side=args.side, proportions=args.proportions)


def emit(text: str, output: str | None) -> None:
    """Write ``text`` to ``output`` atomically, or to stdout when ``output`` is None or '-'."""
    if output in (None, "-"):
        sys.stdout.write(text)
        if not text.endswith("\n"):
            sys.stdout.write("\n")
    else:
        write_text_atomic(output, text)

"""Helpers shared by the CLI sub-commands: hand arguments and safe output."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

from ..errors import FivehandError


class OutputError(FivehandError):
    """An output path cannot be written."""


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


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file and ``os.replace``.

    Either the whole file appears or nothing does: a failure or an interrupt
    never leaves a half-written output behind.
    """
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"cannot write {str(path)!r}: directory {str(parent)!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        # mkstemp creates 0600 files; outputs get the usual mode (0666 less umask).
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def emit(text: str, output: str | None) -> None:
    """Write ``text`` to ``output`` atomically, or to stdout when ``output`` is None or '-'."""
    if output in (None, "-"):
        sys.stdout.write(text)
        if not text.endswith("\n"):
            sys.stdout.write("\n")
    else:
        write_text_atomic(output, text)

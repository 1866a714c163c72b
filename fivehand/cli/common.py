"""Helpers shared by the CLI sub-commands: hand arguments and safe output.

One convention for every command that writes files: stdout carries only the data asked for
(the URDF without ``-o``, a table, ``--json``); each file or folder written is reported as one
line ``wrote PATH`` (a folder as ``wrote DIR/: ...``) on **stderr**, and ``--quiet`` leaves those
lines (and progress bars) out. Errors go to stderr whatever ``--quiet`` says.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from typing import TYPE_CHECKING

from .._util.atomic import OutputError, check_target, write_text_atomic

if TYPE_CHECKING:
    from ..hand.parameters import HandParameters

__all__ = [
    "OutputError",
    "add_batch_arguments",
    "add_force_argument",
    "add_hand_arguments",
    "add_output_arguments",
    "add_quiet_argument",
    "add_runner_arguments",
    "check_output",
    "emit",
    "hand_parameters",
    "interrupted",
    "report_failures",
    "workers_count",
    "wrote",
    "write_text_atomic",
]


def add_hand_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the hand's flags (validated later by HandParameters, see :func:`hand_parameters`).

    ``--hl --hb --side --proportions --radius-scale --density``: every field of
    :class:`~fivehand.HandParameters`, so each command that builds a hand
    accepts all of them.
    """
    group = parser.add_argument_group("hand")
    group.add_argument("--hl", default="0.19", help="hand length HL in metres (default 0.19)")
    group.add_argument("--hb", default="0.09", help="hand breadth HB in metres (default 0.09)")
    group.add_argument("--side", default="right", help="right | left (default right)")
    group.add_argument("--proportions", default="paper", help="paper | buchholz (default paper)")
    group.add_argument("--radius-scale", default="1.0", help="scale on the collision radii (default 1)")
    group.add_argument(
        "--density", default="1100", help="density of the links in kg/m^3 for the inertias (default 1100)"
    )


def hand_parameters(args: argparse.Namespace) -> HandParameters:
    """The validated :class:`~fivehand.HandParameters` named by the hand arguments."""
    from ..hand.parameters import HandParameters

    return HandParameters(
        hl=args.hl,
        hb=args.hb,
        side=args.side,
        proportions=args.proportions,
        radius_scale=args.radius_scale,
        density=args.density,
    )


def add_batch_arguments(parser: argparse.ArgumentParser, unit: str = "jobs") -> None:
    """Add the batch runner's flags ``--out --workers --scheduler --resume`` (``synthesize``, ``design``).

    ``unit`` names what ``--resume`` skips.
    """
    parser.add_argument("--out", required=True, help="results folder (created if missing)")
    add_runner_arguments(parser, unit)


def add_runner_arguments(parser: argparse.ArgumentParser, unit: str = "jobs", where: str = "--out") -> None:
    """Add ``--workers --scheduler --resume``: the batch runner's flags but ``--out``.

    ``simulate DIR`` writes into DIR; ``unit`` names what ``--resume`` skips, ``where`` the
    folder it finishes.
    """
    parser.add_argument("--workers", default=None, help="local worker processes (default: all cores)")
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="tcp://HOST:PORT",
        help="run on this Dask scheduler instead (needs pip install fivehand[dask])",
    )
    parser.add_argument("--resume", action="store_true", help=f"finish a run in {where}, skipping finished {unit}")


def workers_count(text: str | None) -> int | None:
    """The value of ``--workers``: None (all cores) or an integer >= 1 (InvalidParameter otherwise)."""
    from .._util.errors import InvalidParameter

    if text is None:
        return None
    try:
        n = int(text)
    except ValueError:
        raise InvalidParameter("--workers", text, "an integer >= 1") from None
    if n < 1:
        raise InvalidParameter("--workers", text, "an integer >= 1")
    return n


def add_force_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--force``: replace an output that is a symbolic link (the link itself)."""
    parser.add_argument(
        "--force",
        action="store_true",
        help="replace the output even if it is a symbolic link (never a directory or device)",
    )


def check_output(output: str | None, force: bool = False) -> None:
    """Refuse, before any work, an output that may not be written (:func:`fivehand._util.atomic.check_target`)."""
    if output is not None and output != "-":
        check_target(output, force)


def add_output_arguments(
    parser: argparse.ArgumentParser, help_text: str = "output file (default: stdout)", required: bool = False
) -> None:
    """Add the flags of a command that writes one file: ``-o/--output``, ``--force`` and ``--quiet``.

    Args:
        parser: The command's parser.
        help_text: The help of ``-o/--output``.
        required: Whether ``-o/--output`` must be given (else the output goes to stdout).
    """
    if required:
        parser.add_argument("-o", "--output", required=True, help=help_text)
    else:
        parser.add_argument("-o", "--output", default=None, help=help_text)
    add_force_argument(parser)
    add_quiet_argument(parser)


def add_quiet_argument(parser: argparse.ArgumentParser, progress: bool = False) -> None:
    """Add ``--quiet``: no ``wrote PATH`` lines on stderr (and no progress bar, with ``progress``)."""
    parser.add_argument(
        "--quiet",
        action="store_true",
        help="no 'wrote PATH' lines" + (" and no progress bar" if progress else "") + " (errors still go to stderr)",
    )


def wrote(args: argparse.Namespace, what: object) -> None:
    """Report a file (or ``"DIR/: summary"``) written: ``wrote WHAT`` on stderr, unless ``--quiet``."""
    if not getattr(args, "quiet", False):
        print(f"wrote {what}", file=sys.stderr)


def emit(text: str, output: str | None, force: bool = False, args: argparse.Namespace | None = None) -> None:
    """Write ``text`` to ``output`` atomically, or to stdout when ``output`` is None or '-'.

    A file written is reported with :func:`wrote` when ``args`` are given.
    """
    if output is None or output == "-":
        sys.stdout.write(text)
        if not text.endswith("\n"):
            sys.stdout.write("\n")
    else:
        write_text_atomic(output, text, force)
        if args is not None:
            wrote(args, output)


#: Failures listed one by one at the end of a batch command, at most.
FAILED_LISTED = 5


def interrupted(command: str, what: str, folder: object) -> int:
    """Say on stderr that a resumable run was stopped by Ctrl-C, and what it kept.

    Args:
        command: The sub-command, e.g. ``"synthesize"``.
        what: What was kept, the words before ``kept in``, e.g. ``"3 of 8 jobs finished and"``.
        folder: The results folder.

    Returns:
        The exit status of an interrupted run, 130.
    """
    print(f"fivehand {command}: interrupted: {what} kept in {folder} (rerun with --resume to finish)", file=sys.stderr)
    return 130


def report_failures(command: str, failed: Mapping[str, str], what: str, item: str = "") -> int:
    """List the first :data:`FAILED_LISTED` failures of a batch run and their count on stderr.

    Args:
        command: The sub-command, e.g. ``"synthesize"``.
        failed: ``key -> error`` of the tasks that raised (a summary's ``failed``).
        what: The count's noun phrase, e.g. ``"of 8 jobs"`` (after the number of failures).
        item: The word before each key, with its space, e.g. ``"job "``; ``""`` when the keys say it.

    Returns:
        The exit status of a run with failures, 1.
    """
    for key, error in list(failed.items())[:FAILED_LISTED]:
        print(f"fivehand {command}: {item}{key} failed: {error}", file=sys.stderr)
    print(
        f"fivehand {command}: {len(failed)} {what} failed; the others are kept (rerun with --resume to retry)",
        file=sys.stderr,
    )
    return 1

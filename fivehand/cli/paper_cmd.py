"""``fivehand paper --out DIR``: the seed paper's section 5 reproduced (report + Fig. 6a/6b)."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import OutputError, add_quiet_argument, wrote


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand paper`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "paper",
        help="reproduce the paper's force-closure examples (report.md, Fig. 6a/6b PNGs)",
        description="Write report.md and the Fig. 6a/6b PNGs of the paper's section 5 into DIR.",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created if missing)")
    add_quiet_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand paper`` with the parsed ``args``; returns the exit code."""
    from ..paper.grasp_examples import write_paper

    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create output directory {str(out)!r}: {exc.strerror}") from None
    for path in write_paper(out):
        wrote(args, path)
    return 0

"""``fivehand report --out DIR``: the demo report (``DIR/index.html``), optionally a PNG of it."""

from __future__ import annotations

import argparse
import sys

from .common import add_hand_arguments, add_quiet_argument, hand_parameters, wrote


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand report`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "report",
        help="write an HTML report: 3-D view, info table, figures, files",
        description="Write DIR/index.html: the hand in 3-D, its info table, the workspace "
        "and paper figures, the best synthesised grasps (--synthesis), a design "
        "study (--design) and links to the URDF and JSON files.",
    )
    add_hand_arguments(p)
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created if missing)")
    p.add_argument("--screenshot", metavar="PNG", help="also save a 1000x700 PNG of the page (needs chromium)")
    p.add_argument("--no-figures", action="store_true", help="skip the workspace and paper sections")
    p.add_argument("--synthesis", metavar="DIR", help="a 'fivehand synthesize' results folder to summarise")
    p.add_argument("--design", metavar="DIR", help="a 'fivehand design' results folder to summarise")
    p.add_argument(
        "--full-clouds",
        action="store_true",
        help="keep every workspace sample in workspace/clouds.npz (tens of MB; default: a subset)",
    )
    add_quiet_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand report`` with the parsed ``args``; returns the exit code."""
    from ..hand.hand import load_hand
    from ..report.page import screenshot_report, write_report
    from ..viewer.browser import BrowserError

    index = write_report(
        args.out,
        load_hand(hand_parameters(args)),
        figures=not args.no_figures,
        synthesis=args.synthesis,
        design=args.design,
        full_clouds=args.full_clouds,
    )
    wrote(args, index)
    if args.screenshot:
        try:
            wrote(args, screenshot_report(index, args.screenshot))
        except BrowserError as exc:  # the report itself is fine: say so, do not fail the demo
            print(f"fivehand report: warning: no screenshot: {exc}", file=sys.stderr)
    return 0

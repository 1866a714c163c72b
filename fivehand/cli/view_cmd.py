"""``fivehand view``: the hand in meshcat, served on this machine or saved as HTML.

Without ``--html`` it serves the scene on 127.0.0.1 (``--host`` to change),
prints the URL and serves until Ctrl-C. With ``--html OUT`` it writes one
self-contained page (no network needed to open it) and exits. ``--grasp`` takes
a grasp document (docs/grasp-document.md; :mod:`fivehand.document.grasp`)
and draws the document's own hand: hand flags that disagree with it are an
error. ``--q`` takes a configuration by joint name (:mod:`fivehand.document.configuration`).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import Field, asdict, fields
from typing import TYPE_CHECKING, Any

from .common import add_force_argument, add_hand_arguments, add_quiet_argument, check_output, wrote

if TYPE_CHECKING:
    from ..document.grasp import Grasp
    from ..hand.parameters import HandParameters
    from ..viewer import Scene


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand view`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "view",
        help="show the hand in a 3-D meshcat viewer (server or HTML file)",
        description=__doc__.split("\n\n")[1],
    )
    add_hand_arguments(p)
    # No default: a flag not given takes the --grasp document's value (else HandParameters' default).
    p.set_defaults(**{f.name: None for f in _hand_fields()})
    which = p.add_mutually_exclusive_group()
    which.add_argument("--pose", help="named pose: open | fist | pinch | power (default open)")
    which.add_argument("--q", metavar="FILE", help="JSON configuration: {joint: angle [rad]}")
    p.add_argument("--grasp", metavar="FILE", help="grasp document (fivehand-grasp/1): its hand, q, object, contacts")
    p.add_argument("--geometry", default="visual", help="visual | collision (default visual)")
    p.add_argument("--workspace", action="store_true", help="add fingertip clouds, one colour per finger")
    p.add_argument("--no-cones", action="store_true", help="with --grasp: leave out the friction cones")
    p.add_argument("--no-forces", action="store_true", help="with --grasp: leave out the force arrows")
    p.add_argument(
        "--camera",
        default="iso",
        metavar="VIEW",
        help="front | side | top | iso: the view the camera frames the scene from (default iso)",
    )
    p.add_argument("--host", default="127.0.0.1", help="interface to serve on (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=None, help="web port (default: first free from 7000)")
    p.add_argument("--html", metavar="OUT", help="write a self-contained HTML page and exit")
    add_force_argument(p)
    add_quiet_argument(p)
    p.set_defaults(func=run)


def _hand_fields() -> tuple[Field[Any], ...]:
    from ..hand.parameters import HandParameters

    return fields(HandParameters)


def view_hand_parameters(args: argparse.Namespace, grasp: Grasp | None = None) -> HandParameters:
    """The hand to draw: the document's, with explicit hand flags that must agree with it.

    Raises:
        InvalidParameter: a flag (e.g. ``--hl``) disagrees with the document's hand, naming both values.
    """
    from .._util.errors import InvalidParameter
    from ..hand.parameters import HandParameters

    given = {f.name: getattr(args, f.name) for f in _hand_fields() if getattr(args, f.name, None) is not None}
    if grasp is None or grasp.hand is None:
        return HandParameters(**given)
    doc = asdict(grasp.hand)
    flags = asdict(HandParameters(**{**doc, **given}))  # the flags' values, validated
    for name in given:
        if flags[name] != doc[name]:
            flag = "--" + name.replace("_", "-")
            raise InvalidParameter(
                flag,
                flags[name],
                f"{doc[name]!r}, the hand of {args.grasp}",
                hint=f"omit {flag} to draw the document's hand",
            )
    return grasp.hand


def build_scene(args: argparse.Namespace) -> Scene:
    """The :class:`~fivehand.viewer.Scene` the arguments describe."""
    from .._util.errors import InvalidParameter
    from ..document.configuration import load_configuration
    from ..document.grasp import Grasp
    from ..hand.hand import load_hand
    from ..hand.poses import pose_q
    from ..viewer import Scene
    from ..viewer.clouds import sample_tip_clouds

    grasp = Grasp.load(args.grasp) if args.grasp else None
    hand = load_hand(view_hand_parameters(args, grasp))
    if args.q:
        q = load_configuration(hand, args.q)
    elif args.pose:
        q = pose_q(hand, args.pose)
    elif grasp is not None and grasp.q is not None:
        q = grasp.q
    else:
        q = pose_q(hand, "open")
    if args.port is not None and not 0 < args.port < 65536:
        raise InvalidParameter("--port", args.port, "[1, 65535]")
    scene = Scene(camera=args.camera)
    scene.show_hand(hand, q, geometry=args.geometry)
    if grasp is not None:
        scene.show_grasp(grasp, forces=not args.no_forces, cones=not args.no_cones)
    if args.workspace:
        scene.show_workspace(sample_tip_clouds(hand))
    return scene


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand view`` with the parsed ``args``; returns the exit code."""
    from .._util.atomic import write_text_atomic
    from ..viewer import serve
    from ..viewer.window import check_host, is_loopback

    if args.html:
        check_output(args.html, args.force)
    else:
        check_host(args.host)  # before any work: a bad host is named as such
    scene = build_scene(args)
    if args.html:
        write_text_atomic(args.html, scene.static_html(), args.force)
        wrote(args, args.html)
        return 0
    if not is_loopback(args.host):
        print(
            f"fivehand view: warning: serving on {args.host} without authentication: anyone who can reach this "
            "machine's ports can see the scene (--host 127.0.0.1 keeps it on this machine)",
            file=sys.stderr,
        )
    serve(scene.vis.window, host=args.host, port=args.port)
    return 0

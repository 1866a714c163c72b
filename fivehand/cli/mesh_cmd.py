"""``fivehand mesh``: write the hand's geometry at a pose as STL, GLB or OBJ (metres, wrist frame)."""

from __future__ import annotations

import argparse

from .common import add_hand_arguments, add_output_arguments, check_output, hand_parameters, wrote


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand mesh`` to the subcommands ``sub``."""
    p = sub.add_parser("mesh", help="write the hand as a mesh (STL, GLB, OBJ)", description=__doc__)
    add_hand_arguments(p)
    p.add_argument("--format", default=None, help="stl | glb | obj (default: from the output's suffix)")
    p.add_argument("--pose", default=None, help="open | fist | pinch | power (default: the flat hand)")
    add_output_arguments(p, "output file", required=True)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand mesh`` with the parsed ``args``; returns the exit code."""
    from ..export.mesh import export_mesh, format_of
    from ..hand.hand import load_hand
    from ..hand.poses import fitted_pose_angles, pose_angles

    fmt = format_of(args.output, args.format)
    check_output(args.output, args.force)
    hand = load_hand(hand_parameters(args))
    q = None
    if args.pose is not None:
        pose_angles(args.pose)  # an unknown pose name fails before any work
        q = hand.q_from_angles(fitted_pose_angles(hand, args.pose))
    export_mesh(args.output, hand, q, fmt, force=args.force)
    wrote(args, args.output)
    return 0

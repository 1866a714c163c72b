"""``fivehand mjcf``: write the hand as a MuJoCo model (MJCF), optionally with a scene."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import add_force_argument, add_hand_arguments, add_quiet_argument, check_output, emit, hand_parameters


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand mjcf`` to the subcommands ``sub``."""
    p = sub.add_parser("mjcf", help="write the hand as a MuJoCo model (MJCF)", description=__doc__)
    add_hand_arguments(p)
    p.add_argument("--tau-max", default=None, help="actuator force limit in N m (default: the URDF effort, 1)")
    p.add_argument("--coupling", default=None, help="dip_pip: DIP = ratio x PIP on the long fingers (default none)")
    p.add_argument("--coupling-ratio", default="0.6666666666666666", help="DIP/PIP ratio of --coupling (default 2/3)")
    p.add_argument("--timestep", default="0.002", help="integration step in s (default 0.002)")
    p.add_argument("-o", "--output", default=None, help="output file (default: stdout)")
    p.add_argument(
        "--scene",
        action="store_true",
        help="also write scene_<name>.xml beside the output: floor and lights, including the hand",
    )
    add_force_argument(p)
    add_quiet_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand mjcf`` with the parsed ``args``; returns the exit code."""
    from .._util.errors import InvalidParameter
    from ..export.mjcf import MjcfOptions, build_mjcf, scene_string, to_text

    if args.scene and args.output in (None, "-"):
        raise InvalidParameter("--output", args.output, "a file path (--scene writes the scene beside it)")
    check_output(args.output, args.force)
    scene = None if not args.scene else Path(args.output).with_name(f"scene_{Path(args.output).stem}.xml")
    if scene is not None:
        check_output(str(scene), args.force)
    params = hand_parameters(args)
    options = MjcfOptions(
        tau_max=args.tau_max, coupling=args.coupling, coupling_ratio=args.coupling_ratio, timestep=args.timestep
    )
    emit(to_text(build_mjcf(params, options)), args.output, args.force, args)
    if scene is not None:
        emit(scene_string(Path(args.output).name, params), str(scene), args.force, args)
    return 0

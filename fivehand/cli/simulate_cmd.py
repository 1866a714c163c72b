"""``fivehand simulate DOC [--json] [--html OUT] [--quiet]``: the MuJoCo hold test of a grasp document.

The document's hand is fixed in the world, its servos squeeze the object
(about 1 mm past each loaded contact), then the object is pulled with its
weight along +x, -x, +y, -y, +z, -z of the wrist frame for 2 s each; a
direction holds when the object moves less than 2 cm and turns less than
15 deg. Prints one line per direction and the counts (``--json``: the whole
result), with ``--html OUT`` also a self-contained page replaying the motion.
Needs MuJoCo (``pip install fivehand[sim]``). Exit 0 when the test ran,
whatever it found; 2 for a bad document or a missing MuJoCo.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from .common import add_force_argument, check_output, emit


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate", help="MuJoCo hold test of a grasp document (pulled along +-x, +-y, +-z)",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("grasp", metavar="DOC.json", help="grasp document with a hand, q and an object")
    p.add_argument("--json", action="store_true", help="print the result as JSON instead of a table")
    p.add_argument("--html", metavar="OUT", help="also write a self-contained HTML replay of the motion")
    add_force_argument(p)
    p.add_argument("--quiet", action="store_true", help="print nothing (errors still go to stderr)")
    p.set_defaults(func=run)


def table(d: dict) -> str:
    """A readable table of :meth:`fivehand.sim.HoldResult.to_dict`."""
    lines = [f"{'pull':<8} {'force [N]':>9} {'held':>5} {'moved [mm]':>11} {'turned [deg]':>13} {'time [s]':>9}"]
    runs = list(d["axes"])
    if d["gravity"] is not None and d["gravity"]["label"] == "gravity":
        runs.append(d["gravity"])
    for r in runs:
        lines.append(f"{r['label']:<8} {r['force']:9.3f} {'yes' if r['held'] else 'no':>5} "
                     f"{1000 * r['translation']:11.2f} {r['rotation_deg']:13.2f} {r['seconds']:9.2f}")
    g = d["gravity"]
    along = "no gravity" if g is None else \
        f"{'held' if g['held'] else 'not held'} along gravity ({_direction(g)})"
    lines += ["", f"held in {d['hold_count']} of 6 directions; {along}"]
    return "\n".join(lines) + "\n"


def _direction(run: dict) -> str:
    if run["label"] != "gravity":
        return run["label"]
    return "[" + ", ".join(f"{x:.3g}" for x in run["direction"]) + "]"


def run(args: argparse.Namespace) -> int:
    from ..document.grasp import Grasp
    from ..sim import hold_test
    from ..sim.engine import mujoco_module
    from ..sim.replay import REPLAY_FPS, replay_scene

    from ..document.read import DocumentError
    from ..errors import InvalidParameter
    from ..sim.scene import check_simulable

    mujoco_module("fivehand simulate")  # a missing MuJoCo fails before any work
    check_output(args.html, args.force)
    grasp = Grasp.load(args.grasp)
    try:
        check_simulable(grasp)
    except InvalidParameter as exc:
        raise DocumentError(args.grasp, str(exc)) from None
    if not args.quiet and not args.json:
        print(f"simulating {args.grasp}: 6 pulls of 2 s ...", file=sys.stderr, flush=True)
    result = hold_test(grasp, record_fps=REPLAY_FPS if args.html else None)
    if args.html:
        from ..atomic import write_text_atomic

        write_text_atomic(args.html, replay_scene(grasp, result).static_html(), args.force)
    if args.quiet:
        return 0
    d = result.to_dict()
    emit(json.dumps(_finite(d), indent=2) + "\n" if args.json else table(d), None)
    if args.html:
        print(f"wrote {args.html}", file=sys.stderr)
    return 0


def _finite(value):
    """JSON-safe: infinities (a run that diverged) as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value

"""``fivehand simulate``: the MuJoCo hold test of a grasp document, or of every grasp document of a results folder.

``fivehand simulate DOC [--json] [--html OUT] [--preset NAME] [--quiet]`` or ``fivehand simulate DIR [--workers N]
[--scheduler tcp://HOST:PORT] [--resume] [--quiet]``.

The document's hand is fixed in the world and its servos execute the
document's plan (pregrasp, grasp, squeeze; computed first for a document
without one), then the object is pulled with its weight along +x, -x, +y,
-y, +z, -z of the wrist frame for 2 s each; a direction holds when the
object moves less than 2 cm and turns less than 15 deg. ``--preset
dexgraspbench`` uses DexGraspBench's settings instead: condim 4 with
torsional friction, a pull of 10 m/s^2 x m, 5 cm / 15 deg. A pull ends early,
held, once the object has come to rest in the grip; ``--full-pull`` pulls
for the whole 2 s (DOC only). Prints one line per direction and the counts (``--json``: the whole
result), with ``--html OUT`` also a self-contained page replaying the motion.
Needs MuJoCo (``pip install fivehand[sim]``). Exit 0 when the test ran,
whatever it found; 2 for a bad document or a missing MuJoCo.

With DIR, a folder written by ``fivehand synthesize``: every grasp of its
finished jobs, on all local cores (``--workers N`` processes) or on the Dask
cluster at ``--scheduler``, with a progress bar on a terminal. Each result is
written atomically as it finishes, as ``sim/<job_id>-<k>.json`` beside
``grasps/<job_id>-<k>.json``; ``results.csv`` gains the columns
sim_hold_gravity, sim_hold_6 and sim_held_px ... sim_held_mz (0/1), and
``sim_summary.csv`` the hold rates per object and grasp kind, which are also
printed. A folder that already holds hold tests is refused unless
``--resume`` is given, which tests only the grasps without one. Exit codes:
0 done, 1 some grasps failed (the rest are kept), 2 bad input (nothing
written), 130 interrupted (finished results kept).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .common import (
    add_force_argument,
    add_runner_arguments,
    check_output,
    emit,
    interrupted,
    report_failures,
    workers_count,
)

#: The hold-test settings ``--preset`` chooses from.
PRESETS = ("fivehand", "dexgraspbench")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand simulate`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "simulate",
        help="MuJoCo hold test of a grasp document (pulled along +-x, +-y, +-z)",
        description=__doc__.split("\n\n", 2)[2],  # the text after the summary and the synopsis
    )
    p.add_argument(
        "grasp",
        metavar="DOC.json|DIR",
        help="grasp document with a hand, q and an object, or a folder written by fivehand synthesize",
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON instead of a table (DOC only)")
    p.add_argument("--html", metavar="OUT", help="also write a self-contained HTML replay of the motion (DOC only)")
    p.add_argument(
        "--preset",
        choices=PRESETS,
        default="fivehand",
        help="the protocol and physics: fivehand's (default) or DexGraspBench's (DOC only)",
    )
    p.add_argument(
        "--full-pull",
        action="store_true",
        help="pull for the whole 2 s, not ending a run once the object is at rest (DOC only)",
    )
    add_force_argument(p)
    add_runner_arguments(p, "grasps (DIR only)", where="DIR")
    p.add_argument("--quiet", action="store_true", help="print nothing (errors still go to stderr)")
    p.set_defaults(func=run)


def table(d: dict) -> str:
    """A readable table of :meth:`fivehand.sim.HoldResult.to_dict`."""
    lines = [f"{'pull':<8} {'force [N]':>9} {'held':>5} {'moved [mm]':>11} {'turned [deg]':>13} {'time [s]':>9}"]
    runs = list(d["axes"])
    if d["gravity"] is not None and d["gravity"]["label"] == "gravity":
        runs.append(d["gravity"])
    for r in runs:
        lines.append(
            f"{r['label']:<8} {r['force']:9.3f} {'yes' if r['held'] else 'no':>5} "
            f"{1000 * r['translation']:11.2f} {r['rotation_deg']:13.2f} {r['seconds']:9.2f}"
        )
    g = d["gravity"]
    along = "no gravity" if g is None else f"{'held' if g['held'] else 'not held'} along gravity ({_direction(g)})"
    lines += ["", f"held in {d['hold_count']} of 6 directions; {along}"]
    return "\n".join(lines) + "\n"


def _direction(run: dict) -> str:
    if run["label"] != "gravity":
        return run["label"]
    return "[" + ", ".join(f"{x:.3g}" for x in run["direction"]) + "]"


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand simulate`` with the parsed ``args``; returns the exit code."""
    from .._util.errors import InvalidParameter
    from ..document.grasp import Grasp
    from ..document.read import DocumentError
    from ..sim import hold_test
    from ..sim.engine import mujoco_module
    from ..sim.replay import REPLAY_FPS, replay_scene
    from ..sim.scene import check_simulable

    mujoco_module("fivehand simulate")  # a missing MuJoCo fails before any work
    if Path(args.grasp).is_dir():
        return run_folder(args)
    for flag, value in (("--workers", args.workers), ("--scheduler", args.scheduler), ("--resume", args.resume)):
        if value not in (None, False):
            raise InvalidParameter(
                flag,
                value,
                "only with a results folder (fivehand simulate DIR)",
                hint=f"{args.grasp} is a grasp document",
            )
    check_output(args.html, args.force)
    grasp = Grasp.load(args.grasp)
    try:
        check_simulable(grasp)
    except InvalidParameter as exc:
        raise DocumentError(args.grasp, str(exc)) from None
    if not args.quiet and not args.json:
        print(f"simulating {args.grasp}: 6 pulls of 2 s ...", file=sys.stderr, flush=True)
    protocol = physics = None
    if args.preset == "dexgraspbench":
        import numpy as np

        from ..sim import HoldProtocol, PhysicsSettings

        g = 0.0 if grasp.gravity is None else float(np.linalg.norm(grasp.gravity))
        protocol, physics = HoldProtocol.dexgraspbench(g if g > 0 else 9.81), PhysicsSettings.dexgraspbench()
    if args.full_pull:
        from dataclasses import replace

        from ..sim import HoldProtocol

        protocol = replace(HoldProtocol() if protocol is None else protocol, rest_speed=None)
    result = hold_test(grasp, protocol, physics, record_fps=REPLAY_FPS if args.html else None)
    if args.html:
        from .._util.atomic import write_text_atomic

        write_text_atomic(args.html, replay_scene(grasp, result).static_html(), args.force)
    if args.quiet:
        return 0
    d = result.to_dict()
    from ..synthesis.batch.store import json_safe

    emit(json.dumps(json_safe(d), indent=2) + "\n" if args.json else table(d), None)
    if args.html:
        print(f"wrote {args.html}", file=sys.stderr)
    return 0


def run_folder(args: argparse.Namespace) -> int:
    """``fivehand simulate DIR``: :func:`fivehand.synthesis.batch.simulate.run_simulations` on the folder."""
    from .._util.errors import InvalidParameter
    from ..synthesis.batch.simulate import rates_table, run_simulations

    for flag, value in (
        ("--json", args.json),
        ("--html", args.html),
        ("--force", args.force),
        ("--preset", None if args.preset == "fivehand" else args.preset),
        ("--full-pull", args.full_pull),
    ):
        if value not in (None, False):
            raise InvalidParameter(
                flag, value, "only with a grasp document (fivehand simulate DOC.json)", hint=f"{args.grasp} is a folder"
            )
    workers = workers_count(args.workers)
    try:
        summary = run_simulations(
            args.grasp, workers=workers, scheduler=args.scheduler, resume=args.resume, progress=not args.quiet
        )
    except KeyboardInterrupt:
        kept = len(list((Path(args.grasp) / "sim").glob("*.json")))
        return interrupted("simulate", f"{kept} grasps tested and", args.grasp)
    if not args.quiet:
        sys.stdout.write(rates_table(summary.rates))
        skipped = f", {summary.skipped} tested before" if summary.skipped else ""
        print(
            f"wrote {summary.out_dir}/: {summary.total} grasps ({summary.done} tested{skipped}); sim/, "
            f"results.csv, sim_summary.csv ({summary.seconds:.1f} s)"
        )
    if summary.unfinished:
        print(
            f"fivehand simulate: {summary.unfinished} of {summary.jobs} jobs of {args.grasp} are not finished: "
            "their grasps are not tested (finish them with fivehand synthesize JOBFILE --out DIR --resume, "
            "then simulate DIR --resume)",
            file=sys.stderr,
        )
    if summary.failed:
        return report_failures("simulate", summary.failed, f"of {summary.total} grasps", "grasp ")
    return 0

"""``fivehand analyze DOC [--json]``: force closure, ε, optimal forces and joint torques of a grasp document."""

from __future__ import annotations

import argparse
import json

from .common import add_output_arguments, check_output, emit


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand analyze`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "analyze",
        help="force closure, Ferrari-Canny epsilon, optimal forces and joint torques of a grasp document",
        description="Analyse a grasp document (fivehand-grasp/1, e.g. one that 'fivehand synthesize' wrote, or a "
        "bare-contact file such as examples/grasps/box_tripod.json). With a hand and q it adds the "
        "joint torques tau = J^T f and their check against tau_max.",
    )
    p.add_argument("grasp", metavar="DOC.json", help="grasp document")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    add_output_arguments(p, "write to this file (atomically) instead of stdout")
    p.set_defaults(func=run)


def _num(value: float | None, fmt: str, unit: str = "") -> str:
    """``value`` formatted, or "n/a" when it is None (e.g. no cone margin for frictionless contacts)."""
    return "n/a" if value is None else f"{value:{fmt}}{unit}"


def table(d: dict) -> str:
    """A readable text table of an analysis dictionary (:meth:`DocumentAnalysis.as_dict`)."""
    lines = [
        f"force closure        {'yes' if d['force_closure'] else 'no'}",
        f"rank                 {d['rank']}",
        f"epsilon (L1)         {d['epsilon']:.6g}",
        f"GWS volume           {d['volume']:.6g}",
        f"force QP status      {d['status']}" + (f"  ({d['reason']})" if d["reason"] else ""),
    ]
    if d["status"] in ("solved", "max_iter", "inaccurate"):
        lines += [
            f"total normal force   {_num(d['total_normal_force'], '.6g', ' N')}",
            f"equilibrium residual {_num(d['equilibrium_residual'], '.3e')}",
            f"smallest cone margin {_num(d['cone_margin'], '.3e', ' N')}",
            "",
            "contact  normal [N]   force [N]",
        ]
        for i, (fn, f) in enumerate(zip(d["normal_forces"], d["forces"], strict=False)):
            lines.append(f"{i:>7d}  {_num(fn, '>10.6f')}   [" + ", ".join(_num(v, " .6f") for v in f) + "]")
    torques = d.get("joint_torques")
    if torques is not None:
        check = {None: "", True: "  (within tau_max)", False: "  (EXCEEDS tau_max)"}[d["within_tau_max"]]
        lines += [
            "",
            f"max |tau|            {d['max_abs_torque']:.6g} N m"
            + (f" of tau_max {d['tau_max']:g} N m" if d["tau_max"] is not None else "")
            + check,
            "joint              tau [N m]",
        ]
        lines += [f"{j:<18} {t: .6f}" for j, t in torques.items() if abs(t) >= 5e-7]  # those that show
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand analyze`` with the parsed ``args``; returns the exit code."""
    from ..document.analyze import analyze_document
    from ..document.grasp import Grasp

    check_output(args.output, args.force)
    d = analyze_document(Grasp.load(args.grasp)).as_dict()
    emit(json.dumps(d, indent=2) + "\n" if args.json else table(d), args.output, args.force, args)
    return 0

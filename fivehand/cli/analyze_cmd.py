"""``fivehand analyze GRASP.json [--json]``: force closure, ε and optimal contact forces."""

from __future__ import annotations

import argparse
import json

from .common import emit


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "analyze",
        help="force closure, Ferrari-Canny epsilon and optimal forces of a grasp file",
        description="Analyse the grasp described in a JSON file (see fivehand.grasp.grasp_file).",
    )
    p.add_argument("grasp", metavar="GRASP.json", help="grasp description file")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("-o", "--output", default=None, help="write to this file (atomically) instead of stdout")
    p.set_defaults(func=run)


def table(d: dict) -> str:
    """A readable text table of an analysis dictionary."""
    lines = [
        f"force closure        {'yes' if d['force_closure'] else 'no'}",
        f"rank                 {d['rank']}",
        f"epsilon (L1)         {d['epsilon']:.6g}",
        f"GWS volume           {d['volume']:.6g}",
        f"force QP status      {d['status']}" + (f"  ({d['reason']})" if d["reason"] else ""),
    ]
    if d["status"] in ("solved", "max_iter", "inaccurate"):
        lines += [
            f"total normal force   {d['total_normal_force']:.6g} N",
            f"equilibrium residual {d['equilibrium_residual']:.3e}",
            f"smallest cone margin {d['cone_margin']:.3e} N",
            "",
            "contact  normal [N]   force [N]",
        ]
        for i, (fn, f) in enumerate(zip(d["normal_forces"], d["forces"])):
            lines.append(f"{i:>7d}  {fn:>10.6f}   [" + ", ".join(f"{v: .6f}" for v in f) + "]")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    from ..grasp.analysis import analyze_grasp
    from ..grasp.grasp_file import load_grasp

    d = analyze_grasp(load_grasp(args.grasp)).as_dict()
    emit(json.dumps(d, indent=2) + "\n" if args.json else table(d), args.output)
    return 0

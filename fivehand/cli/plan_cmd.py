"""``fivehand plan DOC [-o OUT] [--quiet]``: the execution plan of a grasp document, and its check.

Computes the plan (pregrasp, grasp and squeeze servo targets, :mod:`fivehand.execution`)
of a document with a hand, q, an object and mu, and the compliant check of its
squeeze under the test loads (no simulator): one line per load with the
predicted friction margin and torque ratio on stderr. Writes the document with
its plan (``fivehand-grasp/2``) to OUT, or to stdout without ``-o``; this is how
a ``fivehand-grasp/1`` document is upgraded. A document that already has a plan
gets it recomputed. Exit 0 when the plan was written, whatever the check found.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

from .common import add_output_arguments, check_output, emit


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``fivehand plan`` to the subcommands ``subparsers``."""
    p = subparsers.add_parser(
        "plan",
        help="execution plan of a grasp document (pregrasp, grasp, squeeze) and its check",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("grasp", metavar="DOC.json", help="grasp document with a hand, q, an object and mu")
    add_output_arguments(p, "output document (default: stdout)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand plan`` with the parsed ``args``; returns the exit code."""
    from .._util.errors import InvalidParameter
    from ..document.grasp import Grasp
    from ..document.read import DocumentError
    from ..execution import plan_grasp

    check_output(args.output, args.force)
    grasp = Grasp.load(args.grasp)
    try:
        planned = plan_grasp(replace(grasp, plan=None))
    except InvalidParameter as exc:
        raise DocumentError(args.grasp, str(exc)) from None
    doc = replace(grasp, plan=planned.plan, metrics={**grasp.metrics, **planned.metrics()})
    emit(doc.to_json(), args.output, args.force, args)
    if not args.quiet:
        for load in planned.prediction.loads:
            print(
                f"{load.label:<8} margin {load.margin:6.3f}  torque ratio {load.torque_ratio:5.3f}  "
                f"{'holds' if load.holds else 'fails'}",
                file=sys.stderr,
            )
        print(
            f"predicted to {'hold' if planned.prediction.holds else 'fail'}; squeeze normal force "
            f"{planned.squeeze_normal_force:.3g} N",
            file=sys.stderr,
        )
    return 0

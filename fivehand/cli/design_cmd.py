"""``fivehand design``: a kinematic design study over hand sizes and proportions, resumably.

Reads SWEEP.yaml (format in :mod:`fivehand.design.sweep`; ``fivehand schema
design``), checks every field and the output folder before any work, then
measures every hand (workspace hulls, opposition workspaces, Kapandji score,
envelope, tip span, pad gap, mass) and runs grasp synthesis for every
(hand, object, mu, seed), on all local cores (``--workers N``) or the Dask
cluster at ``--scheduler``. Writes into ``--out DIR`` (layout in
:mod:`fivehand.design.store`): ``design.csv`` (one row per hand x object x
mu, each grasp metric with its spread over seeds), ``seeds.csv``,
``summary.json``, ``figures/`` (heat maps over HL x HB/HL, the Pareto front)
and ``synthesis/`` (every grasp as a grasp document).

With ``--optimize METRIC`` it searches the sweep's ``optimize`` box of HL and
HB/HL for the best METRIC instead (the sweep's hands are not run), and
reports the best design against the reference percentile hand on fresh
seeds, saying whether the difference is within the seed noise.

A folder that already holds results is refused unless ``--resume`` is given,
which finishes the same sweep, skipping finished work. Exit codes: 0 done,
1 some tasks failed (the rest are kept), 2 bad input (nothing written),
130 interrupted (finished work kept).
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from .common import add_batch_arguments, add_quiet_argument, interrupted, report_failures, workers_count, wrote

if TYPE_CHECKING:
    from ..design.sweep import Sweep
    from ..design.table import DesignTable


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand design`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "design",
        help="design study: hand sizes x objects x mu x seeds, or --optimize a metric",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("sweep", metavar="SWEEP.yaml", help="sweep file (YAML or JSON)")
    add_batch_arguments(p, "work")
    p.add_argument(
        "--optimize",
        default=None,
        metavar="METRIC",
        help="search the sweep's optimize box of HL and HB/HL for the best METRIC",
    )
    p.add_argument("--no-figures", action="store_true", help="skip the heat maps and the Pareto front")
    add_quiet_argument(p, progress=True)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand design`` with the parsed ``args``; returns the exit code."""
    from ..design.sweep import load_sweep

    sweep = load_sweep(args.sweep)
    workers = workers_count(args.workers)
    try:
        if args.optimize is not None:
            return _optimize(args, sweep, workers)
        return _sweep(args, sweep, workers)
    except KeyboardInterrupt:
        return interrupted("design", "finished work is", args.out)


def _sweep(args: argparse.Namespace, sweep: Sweep, workers: int | None) -> int:
    from ..design.runner import run_design

    summary = run_design(
        sweep,
        args.out,
        workers=workers,
        scheduler=args.scheduler,
        resume=args.resume,
        progress=not args.quiet,
        figures=not args.no_figures,
    )
    _print_table(summary.table)
    skipped = f", {summary.skipped} finished before" if summary.skipped else ""
    wrote(
        args,
        f"{summary.out_dir}/: {summary.hands} hands, {summary.runs} synthesis runs "
        f"({summary.done} tasks run{skipped}); design.csv, seeds.csv, summary.json, figures/, synthesis/ "
        f"({summary.seconds:.1f} s)",
    )
    if summary.failed:
        return report_failures("design", summary.failed, "tasks")
    return 0


def _optimize(args: argparse.Namespace, sweep: Sweep, workers: int | None) -> int:
    from ..design.optimize import optimize_design

    result = optimize_design(
        sweep,
        args.optimize,
        args.out,
        workers=workers,
        scheduler=args.scheduler,
        resume=args.resume,
        progress=not args.quiet,
    )
    print(result.verdict)
    wrote(args, f"{args.out}/: optimize.json, optimize.csv, optimize.png ({len(result.evaluations)} designs)")
    return 0


def _print_table(table: DesignTable | None) -> None:
    """Per hand: the kinematic headline numbers and each grasp metric's mean ± std over seeds and objects."""
    if table is None:
        return
    names = ["success_rate", "best_epsilon", "force_ratio"]
    print(
        f"{'hand':<18} {'HL':>6} {'HB/HL':>6} {'mass kg':>7} {'Kapandji':>8} {'pad gap':>7}  "
        + "  ".join(f"{n:>17}" for n in names)
    )
    for hand in table.sweep.hands:
        kin = table.kinematics.get(hand.hand_id)
        head = f"{hand.label[:18]:<18} {hand.params.hl:6.3f} {hand.ratio:6.3f} " + (
            f"{kin.mass_kg:7.3f} {kin.kapandji_score:>6}/10 {100 * kin.pad_gap_m:5.1f}cm"
            if kin
            else f"{'-':>7} {'-':>8} {'-':>7}"
        )
        cells = []
        for n in names:
            s = table.hand_summary(n, hand)
            cells.append(f"{s['mean']:>8.3g} ± {s['std']:<6.2g}" if s["n"] else f"{'-':>17}")
        print(head + "  " + "  ".join(cells))

"""``fivehand synthesize``: run a job file of grasp syntheses, resumably, locally or on Dask.

Reads JOBS.yaml (format in :mod:`fivehand.synthesis.batch.jobfile`), checks every field
and the output folder before any work, then runs the jobs on all local cores
(``--workers N`` processes) or on the Dask cluster at ``--scheduler``, with a
progress bar on stderr. Writes into ``--out DIR`` (layout in
:mod:`fivehand.synthesis.batch.store`): ``jobs/<job_id>.json`` per finished job,
``grasps/<job_id>-<k>.json`` per grasp (``fivehand view --grasp`` replays it),
``results.csv`` (one row per grasp) and ``jobs.csv`` (one row per job).

A folder that already holds results is refused unless ``--resume`` is given,
which finishes the same job file's run, skipping finished jobs. Exit codes:
0 done, 1 some jobs failed (the rest are kept), 2 bad input (nothing written),
130 interrupted (finished jobs kept).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import add_batch_arguments, add_quiet_argument, interrupted, report_failures, workers_count, wrote

#: Jobs listed in the closing table at most.
TABLE_ROWS = 20


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``fivehand synthesize`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "synthesize",
        help="batch grasp synthesis from a job file (local cores or a Dask cluster)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("jobs", metavar="JOBS.yaml", help="job file (YAML or JSON)")
    add_batch_arguments(p, "jobs")
    p.add_argument(
        "--simulate",
        action="store_true",
        help="MuJoCo hold test of every grasp, as 'simulate: true' in the job file (pip install fivehand[sim])",
    )
    add_quiet_argument(p, progress=True)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``fivehand synthesize`` with the parsed ``args``; returns the exit code."""
    from ..synthesis.batch import load_job_file
    from ..synthesis.batch.runner import run_jobs

    job_list = load_job_file(args.jobs)
    if args.simulate:
        job_list = job_list.with_simulate()
    if any(j.simulate for j in job_list.jobs):
        from ..sim.engine import mujoco_module

        mujoco_module("the hold test (simulate)")  # a missing MuJoCo stops the run before any work
    workers = workers_count(args.workers)
    try:
        summary = run_jobs(
            job_list, args.out, workers=workers, scheduler=args.scheduler, resume=args.resume, progress=not args.quiet
        )
    except KeyboardInterrupt:
        kept = len(list((Path(args.out) / "jobs").glob("*.json")))
        return interrupted("synthesize", f"{kept} of {len(job_list)} jobs finished and", args.out)
    _print_table(summary.out_dir)
    skipped = f", {summary.skipped} finished before" if summary.skipped else ""
    wrote(
        args,
        f"{summary.out_dir}/: {summary.total} jobs ({summary.done} run{skipped}), {summary.grasps} grasps; "
        f"results.csv, jobs.csv, grasps/ ({summary.seconds:.1f} s)",
    )
    if summary.failed:
        return report_failures("synthesize", summary.failed, f"of {summary.total} jobs", "job ")
    return 0


def _print_table(out: Path) -> None:
    """One line per job from jobs.csv: object, hand, mu, grasps found, best score, reason."""
    import csv

    with open(out / "jobs.csv", newline="", encoding="utf-8") as fh:
        jobs = list(csv.DictReader(fh))
    with open(out / "results.csv", newline="", encoding="utf-8") as fh:
        best: dict[str, dict[str, str]] = {}
        for row in csv.DictReader(fh):
            best.setdefault(row["job_id"], row)
    print(f"{'object':<14} {'HL':>6} {'HB':>6} {'mu':>5} {'kind':<9} {'found':>5} {'best score':>10} {'epsilon':>8}")
    for row in jobs[:TABLE_ROWS]:
        top = best.get(row["job_id"])
        want = row.get("type_wanted") or row["kind_wanted"]  # a grasp type, else the kind
        wanted = f"{int(row['n_grasps']):<2}" if want != "all" else "* "  # type all: count per type (reason: total)
        score = f"{float(top['score']):10.4g}" if top else f"{'-':>10}"
        eps = f"{float(top['epsilon']):8.4g}" if top else f"{'-':>8}"
        line = (
            f"{row['object'][:14]:<14} {float(row['hl']):6.3f} {float(row['hb']):6.3f} {float(row['mu']):5.2f} "
            f"{want:<9} {int(row['n_found']):>2}/{wanted} {score} {eps}"
        )
        print(line + (f"  ({row['reason']})" if row["reason"] else ""))
    if len(jobs) > TABLE_ROWS:
        print(f"... {len(jobs) - TABLE_ROWS} more jobs in jobs.csv")

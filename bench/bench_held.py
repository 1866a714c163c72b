"""Throughput of held grasps: valid and simulation-verified grasps per second, side by side.

One job set (default ``bench/jobs/held.yaml``: six primitives x the default hand x mu in
{0.5, 1}, 2 grasps each; or ``--jobs FILE``), three ways of getting grasps that hold, each on
1 process, 2 processes (``run_jobs(workers=W)``, what ``--workers W`` runs) and a Dask
``LocalCluster`` of 2 single-threaded worker processes (``--scheduler``):

* **synthesis alone**: ``fivehand synthesize``; its grasps are valid, not tested;
* **simulate: true**: the hold test inside the synthesiser (a grasp that does not hold
  along gravity is rejected and the search goes on), as ``fivehand synthesize --simulate``;
* **synthesize, then simulate DIR**: the folder of synthesis alone, then
  ``fivehand simulate DIR`` (:func:`fivehand.synthesis.batch.simulate.run_simulations`) on it.

Each configuration runs ``--rounds`` times (default 3), the configurations of a round one
after another, so that the shared machine's load falls on all of them. Per run: wall time,
valid grasps, held grasps (held along the job's gravity, -z; ``simulate: true`` keeps only
those), the 1-minute load average before and after, and the cores obtained ((CPU time of
this process, its reaped children and its live descendants, the Dask workers) / wall). The
summary gives medians, valid and held grasps per second, the speed-up 1 -> 2 processes
(median 1-process wall / median 2-process wall) and the share of time in synthesis and in
simulation: for ``simulate: true`` the hold tests' share of the workers' job time (timed in
each worker around ``fivehand.synthesis.synthesize._simulated_hold``), for the two-stage
path each stage's share of the wall time. The Dask cluster starts once, before the first
round (not timed); the workers' first jobs are.

``--quick`` (a minute or two on 2 cores): one round, and of each object only its first job
(held.yaml: mu = 0.5), so 6 jobs of 2 grasps.

Run: .venv/bin/python bench/bench_held.py [--quick] [--jobs FILE] [--rounds R] [--only synthesis,simulate,two-stage]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import psutil
from bench_synthesis import ceiling  # the machine's ceiling, measured as the synthesis bench does

from fivehand.synthesis.batch import load_job_file
from fivehand.synthesis.batch.jobfile import JobList
from fivehand.synthesis.batch.runner import run_jobs
from fivehand.synthesis.batch.simulate import run_simulations

ROOT = Path(__file__).resolve().parents[1]
#: Where each configuration runs: local processes (run_jobs' workers) or the Dask LocalCluster.
WHERE = ("1 process", "2 processes", "dask")
#: The machine's ceiling before each round (bench_synthesis.ceiling).
CEILINGS: list[float] = []
#: File the workers append "sim_seconds job_seconds" lines to (timed_synthesize).
TIMES_ENV = "FIVEHAND_BENCH_HELD_TIMES"


def timed_synthesize(job):
    """``synthesize(job)``, appending to $FIVEHAND_BENCH_HELD_TIMES the seconds spent in the hold tests
    and in the whole job (one line, one ``write`` on an O_APPEND file: lines of processes never mix)."""
    import sys

    import fivehand.synthesis.synthesize  # noqa: F401  (the package re-exports the function under its name)

    mod = sys.modules["fivehand.synthesis.synthesize"]
    if not hasattr(mod._simulated_hold, "spent"):
        inner = mod._simulated_hold

        def timed(doc, worst_axis):
            t = time.perf_counter()
            try:
                return inner(doc, worst_axis)
            finally:
                timed.spent += time.perf_counter() - t

        timed.spent = 0.0
        mod._simulated_hold = timed
    mod._simulated_hold.spent = 0.0
    t0 = time.perf_counter()
    result = mod.synthesize(job)
    total = time.perf_counter() - t0
    path = os.environ.get(TIMES_ENV)
    if path:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, f"{mod._simulated_hold.spent!r} {total!r}\n".encode())
        finally:
            os.close(fd)
    return result


def cpu_seconds() -> float:
    """CPU time [s] of this process, its reaped children and its live descendants."""
    me = psutil.Process()
    a, b = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    live = 0.0
    for p in me.children(recursive=True):
        try:
            t = p.cpu_times()
            live += t.user + t.system
        except psutil.Error:
            pass
    return a.ru_utime + a.ru_stime + b.ru_utime + b.ru_stime + live


@dataclass
class Run:
    mode: str
    where: str
    wall: float
    valid: int
    held: int | None
    load0: float
    load1: float
    cores: float
    shares: dict = field(default_factory=dict)


def held_of(out: Path) -> int:
    """Grasps of the folder's results.csv held along gravity."""
    import csv

    with open(out / "results.csv", newline="") as fh:
        return sum(r.get("sim_hold_gravity") == "1" for r in csv.DictReader(fh))


def checked(summary):
    """``summary`` of a run in which nothing failed (a bench of failed jobs measures nothing)."""
    if summary.failed:
        raise SystemExit(f"{len(summary.failed)} failed: {next(iter(summary.failed.values()))}")
    return summary


def one_run(mode: str, where: str, jobs, sim_jobs, address: str | None) -> Run:
    kw = {"scheduler": address} if where == "dask" else {"workers": int(where[0])}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        times = Path(os.environ[TIMES_ENV])  # set before the Dask workers start: they inherit it
        times.unlink(missing_ok=True)
        load0, cpu0, t0 = os.getloadavg()[0], cpu_seconds(), time.perf_counter()
        shares = {}
        if mode == "synthesis":
            valid = checked(run_jobs(jobs, out, progress=False, **kw)).grasps
            held = None
        elif mode == "simulate: true":
            valid = checked(run_jobs(sim_jobs, out, synthesize_fn=timed_synthesize, progress=False, **kw)).grasps
            held = held_of(out)
        else:
            valid = checked(run_jobs(jobs, out, progress=False, **kw)).grasps
            t1 = time.perf_counter()
            checked(run_simulations(out, progress=False, **kw))
            t2 = time.perf_counter()
            held = held_of(out)
            shares = {"synthesis": (t1 - t0) / (t2 - t0), "simulation": (t2 - t1) / (t2 - t0)}
        wall = time.perf_counter() - t0
        cores = (cpu_seconds() - cpu0) / wall
        if mode == "simulate: true" and times.exists():
            pairs = [tuple(map(float, line.split())) for line in times.read_text().splitlines() if line]
            sim, total = sum(p[0] for p in pairs), sum(p[1] for p in pairs)
            shares = {"synthesis": 1 - sim / total, "simulation": sim / total}
    run = Run(mode, where, wall, valid, held, load0, os.getloadavg()[0], cores, shares)
    rate = f"{held / wall:6.2f} held/s" if held is not None else " " * 14
    share = f"  simulation {100 * shares['simulation']:4.1f} %" if shares else ""
    print(
        f"  {mode:<22} {where:<6} {wall:7.2f} s  {valid:3d} valid {valid / wall:6.2f}/s  "
        f"{'-' if held is None else held:>3} held {rate}  load {load0:4.2f} -> {run.load1:4.2f}  "
        f"cores {cores:4.2f}{share}",
        flush=True,
    )
    return run


def first_job_per_object(job_list: JobList) -> JobList:
    """The first job of each object of ``job_list`` (``--quick``), in its order."""
    first: dict[str, object] = {}
    for job in job_list.jobs:
        first.setdefault(job_list.names[job.job_id], job)
    jobs = tuple(first.values())
    return JobList(job_list.path, jobs, {j.job_id: job_list.names[j.job_id] for j in jobs})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", default=str(ROOT / "bench" / "jobs" / "held.yaml"), help="job file")
    ap.add_argument("--rounds", type=int, default=3, help="runs of every configuration (medians of them)")
    ap.add_argument(
        "--only",
        default="synthesis,simulate,two-stage",
        help="comma-separated modes among synthesis, simulate, two-stage",
    )
    ap.add_argument("--quick", action="store_true", help="one round, the first job of each object only")
    args = ap.parse_args()
    if args.quick:
        args.rounds = 1
    import distributed

    from fivehand.synthesis.synthesize import warm_up

    job_list = load_job_file(args.jobs)
    if args.quick:
        job_list = first_job_per_object(job_list)
    jobs, sim_jobs = job_list, job_list.with_simulate()
    names = {"synthesis": "synthesis", "simulate": "simulate: true", "two-stage": "synthesize + simulate DIR"}
    modes = [names[m] for m in args.only.split(",")]
    warm_up(sim_jobs.jobs)  # as run_jobs does for the default synthesiser: forked workers inherit the hand, MuJoCo
    print(
        f"{len(jobs)} jobs of {args.jobs}; {os.cpu_count()} CPUs; {args.rounds} rounds; "
        f"load average {os.getloadavg()[0]:.2f}",
        flush=True,
    )
    runs: list[Run] = []
    scratch = tempfile.TemporaryDirectory()
    os.environ[TIMES_ENV] = str(Path(scratch.name) / "times.txt")
    with (
        scratch,
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
        ) as cluster,
    ):
        address = cluster.scheduler_address
        for k in range(args.rounds):
            CEILINGS.append(ceiling())
            print(f"round {k + 1}: machine ceiling {CEILINGS[-1]:.2f}x", flush=True)
            for mode in modes:
                for where in WHERE:
                    runs.append(one_run(mode, where, jobs, sim_jobs, address))
    summarise(runs, modes, args.rounds)


def summarise(runs: list[Run], modes: list[str], rounds: int) -> None:
    loads = [x for r in runs for x in (r.load0, r.load1)]
    print(
        f"\nmedians of {rounds} rounds; load average {min(loads):.2f}-{max(loads):.2f}; machine ceiling "
        f"{statistics.median(CEILINGS):.2f}x (a pure-CPU loop on 2 processes over 1, before each round)\n"
    )
    print(
        "| path | where | valid | held | wall [s] | valid grasps/s | held grasps/s | cores obtained | "
        "held per CPU-s | time in synthesis / simulation |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    walls = {}
    for mode in modes:
        for where in WHERE:
            sel = [r for r in runs if r.mode == mode and r.where == where]
            if not sel:
                continue
            wall = statistics.median(r.wall for r in sel)
            walls[(mode, where)] = wall
            valid = statistics.median(r.valid for r in sel)
            held = None if sel[0].held is None else statistics.median(r.held for r in sel)
            cores = statistics.median(r.cores for r in sel)
            shares = (
                "–"
                if not sel[0].shares
                else f"{100 * statistics.median(r.shares['synthesis'] for r in sel):.0f} % / "
                f"{100 * statistics.median(r.shares['simulation'] for r in sel):.0f} %"
            )
            print(
                f"| {mode} | {where} | {valid:g} | {'–' if held is None else f'{held:g}'} | {wall:.2f} | "
                f"{statistics.median(r.valid / r.wall for r in sel):.2f} | "
                f"{'–' if held is None else f'{statistics.median(r.held / r.wall for r in sel):.2f}'} | "
                f"{cores:.2f} | "
                f"{'–' if held is None else f'{statistics.median(r.held / (r.wall * r.cores) for r in sel):.2f}'} | "
                f"{shares} |"
            )
    print()
    for mode in modes:
        if (mode, "1 process") in walls and (mode, "2 processes") in walls:
            print(
                f"{mode}: speed-up 1 -> 2 processes {walls[(mode, '1 process')] / walls[(mode, '2 processes')]:.2f}x"
                + (
                    f", 1 process -> Dask (2 workers) {walls[(mode, '1 process')] / walls[(mode, 'dask')]:.2f}x"
                    if (mode, "dask") in walls
                    else ""
                )
            )


if __name__ == "__main__":
    main()

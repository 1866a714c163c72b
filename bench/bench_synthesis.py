"""Grasp-synthesis throughput: valid grasps per second on 1 and 2 processes, and the 2-process speed-up.

Jobs: the primitives (sphere, box, cylinder, the paper's pyramid, a prism) x
(precision, power) on the default hand (HL 0.19 m, HB 0.09 m), mu = 0.6, 10
grasps wanted, <= 100 candidates, seeds 0..R-1 (``--repeats R``); or the jobs of
``--jobs FILE`` (a job file). Two paths, each run 1 process / 2 processes
**alternately** (``--pairs P`` pairs, >= 3), so that outside load on the shared
machine falls on both:

* **user's path**: ``fivehand.synthesis.batch.runner.run_jobs(jobs, DIR, workers=W)`` (what
  ``fivehand synthesize --workers W`` runs): pool start, the workers' first-job
  set-up, pickling, the results folder and its tables all counted;
* **kernel**: ``synthesize`` in this process vs a fork pool of 2 warmed workers
  (``map``, chunksize 1), synthesis alone.

Each run prints its wall time, valid grasps/s, the 1-minute load average before
and after, and the CPU cores it obtained: (CPU time of this process and its
children) / wall. The summary gives medians and the speed-up (median 1-process
time / median 2-process time). Valid = passed the synthesiser's full verification.
Beside it, the **machine's ceiling** at the same moments: the speed-up of a pure
Python loop (no I/O, no shared state) on 1 vs 2 processes, run before each pair.
With other sessions busy, Linux's autogroup scheduling shares the CPUs by
session, so a second process may gain nothing whatever it runs.

Run: .venv/bin/python bench/bench_synthesis.py [--repeats R] [--pairs P] [--jobs FILE] [--path user|kernel|both]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import resource
import statistics
import tempfile
import time

from fivehand import HandParameters
from fivehand.synthesis import SynthesisJob, synthesize

OBJECTS = {
    "sphere r 3 cm": {"type": "sphere", "radius": 0.03, "mass": 0.1},
    "box 5x4x6 cm": {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.1},
    "cylinder r 2.5 h 8 cm": {"type": "cylinder", "radius": 0.025, "height": 0.08, "mass": 0.1},
    "pyramid b 5 h 5 cm": {"type": "pyramid", "base_side": 0.05, "height": 0.05, "mass": 0.1},
    "prism 4/4/4 x 7 cm": {"type": "prism", "sides": [0.04, 0.04, 0.04], "length": 0.07, "mass": 0.1},
}
KINDS = ("precision", "power")


def jobs(repeats: int) -> list[SynthesisJob]:
    return [
        SynthesisJob(HandParameters(), spec, mu=0.6, kind=kind, count=10, seed=seed, max_attempts=100)
        for seed in range(repeats)
        for spec in OBJECTS.values()
        for kind in KINDS
    ]


def warm(_=None) -> None:
    synthesize(SynthesisJob(HandParameters(), OBJECTS["sphere r 3 cm"], mu=0.6, count=1, seed=99))


def run(job: SynthesisJob) -> tuple[str, str, int, int, float]:
    r = synthesize(job)
    return job.object_spec["type"], job.kind, len(r.grasps), r.attempts, r.seconds


def cpu_seconds() -> float:
    """CPU time [s] of this process and its finished children."""
    a, b = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return a.ru_utime + a.ru_stime + b.ru_utime + b.ru_stime


def measured(label: str, fn) -> dict:
    """Run ``fn() -> valid grasps``; its wall time, grasps/s, load averages and cores obtained."""
    load0, cpu0, t0 = os.getloadavg()[0], cpu_seconds(), time.perf_counter()
    valid = fn()
    wall = time.perf_counter() - t0
    row = {
        "label": label,
        "wall": wall,
        "valid": valid,
        "rate": valid / wall,
        "load0": load0,
        "load1": os.getloadavg()[0],
        "cores": (cpu_seconds() - cpu0) / wall,
    }
    print(
        f"  {label:<22} {wall:7.2f} s  {valid:4d} valid  {row['rate']:6.1f} grasps/s  "
        f"load {load0:4.2f} -> {row['load1']:4.2f}  cores obtained {row['cores']:4.2f}",
        flush=True,
    )
    return row


def user_path(todo, workers: int) -> int:
    from fivehand.synthesis.batch.runner import run_jobs

    with tempfile.TemporaryDirectory() as out:
        return run_jobs(todo, out, workers=workers, progress=False).grasps


def kernel_serial(todo) -> int:
    return sum(run(j)[2] for j in todo)


def kernel_pool(todo) -> int:
    with mp.get_context("fork").Pool(2) as pool:
        pool.map(warm, range(2))  # warm-up not timed: measured() wraps only the map below
        t = time.perf_counter()
        rows = pool.map(run, todo, chunksize=1)
        kernel_pool.seconds = time.perf_counter() - t
    return sum(r[2] for r in rows)


def _burn(n: int) -> int:
    s = 0
    for i in range(n):
        s += i * i
    return s


def ceiling() -> float:
    """Speed-up of a pure CPU loop (4 equal tasks) on 2 processes over 1, right now."""
    walls = []
    for w in (1, 2):
        t = time.perf_counter()
        with mp.get_context("fork").Pool(w) as pool:
            pool.map(_burn, [3_000_000] * 4, chunksize=1)
        walls.append(time.perf_counter() - t)
    return walls[0] / walls[1]


def summary(name: str, ones: list[dict], twos: list[dict], ceilings: list[float]) -> None:
    t1, t2 = statistics.median(r["wall"] for r in ones), statistics.median(r["wall"] for r in twos)
    r1, r2 = statistics.median(r["rate"] for r in ones), statistics.median(r["rate"] for r in twos)
    loads = [r[k] for r in ones + twos for k in ("load0", "load1")]
    c2 = statistics.median(r["cores"] for r in twos)
    print(
        f"{name}: 1 process {r1:.1f} grasps/s, 2 processes {r2:.1f} grasps/s (medians of {len(ones)}); "
        f"speed-up {t1 / t2:.2f}x; load average {min(loads):.2f}-{max(loads):.2f}; "
        f"2-process runs obtained {c2:.2f} cores; machine ceiling {statistics.median(ceilings):.2f}x "
        f"(pure-CPU loop, medians of {len(ceilings)})"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2, help="seeds per (object, kind)")
    ap.add_argument("--pairs", type=int, default=3, help="alternating (1 process, 2 processes) pairs, >= 3")
    ap.add_argument("--jobs", default=None, help="a job file instead of the primitives")
    ap.add_argument("--path", default="both", choices=("user", "kernel", "both"))
    args = ap.parse_args()
    if args.jobs:
        from fivehand.synthesis.batch import load_job_file

        todo = list(load_job_file(args.jobs).jobs)
    else:
        todo = jobs(args.repeats)
    autogroup = "/proc/sys/kernel/sched_autogroup_enabled"
    print(
        f"{len(todo)} jobs; {os.cpu_count()} CPUs; autogroup scheduling "
        f"{open(autogroup).read().strip() if os.path.exists(autogroup) else 'n/a'}"
    )

    if args.path in ("kernel", "both"):
        t = time.perf_counter()
        warm()
        print(f"warm-up (hand, clouds, first job): {time.perf_counter() - t:.2f} s")
        rows = [run(j) for j in todo]
        print(f"\n{'object':10s} {'kind':10s} {'valid':>6s} {'tried':>6s} {'success':>8s} {'grasps/s':>9s}")
        for name in sorted({r[0] for r in rows}):
            for kind in KINDS:
                sel = [r for r in rows if r[0] == name and r[1] == kind]
                v, a, s = sum(r[2] for r in sel), sum(r[3] for r in sel), sum(r[4] for r in sel)
                if sel:
                    print(f"{name:10s} {kind:10s} {v:6d} {a:6d} {v / max(a, 1):8.1%} {v / max(s, 1e-9):9.1f}")
        valid, attempts = sum(r[2] for r in rows), sum(r[3] for r in rows)
        print(f"success {valid}/{attempts} = {valid / max(attempts, 1):.1%}\n\nkernel (synthesis alone):")
        ones, twos, ceilings = [], [], []
        for _ in range(args.pairs):
            ceilings.append(ceiling())
            ones.append(measured("1 process (in-process)", lambda: kernel_serial(todo)))
            row = measured("2 processes (pool)", lambda: kernel_pool(todo))
            row["wall"] = kernel_pool.seconds  # the map only, warm workers
            row["rate"] = row["valid"] / row["wall"]
            twos.append(row)
        summary("kernel", ones, twos, ceilings)

    if args.path in ("user", "both"):
        print("\nuser's path (run_jobs, as fivehand synthesize --workers W):")
        ones, twos, ceilings = [], [], []
        for _ in range(args.pairs):
            ceilings.append(ceiling())
            ones.append(measured("--workers 1", lambda: user_path(todo, 1)))
            twos.append(measured("--workers 2", lambda: user_path(todo, 2)))
        summary("user's path", ones, twos, ceilings)


if __name__ == "__main__":
    main()

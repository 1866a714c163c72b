"""Where a simulation-verified held grasp's time goes: the attempts that ended held, and the others.

Runs a job file (default ``bench/jobs/held.yaml``) with ``simulate: true`` on one process,
``--rounds`` times (default 3), and times every attempt of the search from the call of its
candidate generator to the next attempt's (or the end of the search). An attempt *ended held*
when its hold test kept it; every other attempt ended in a rejection (no candidate, not verified,
``plan_not_held``, ``sim_not_held``, a duplicate). Each stage of an attempt is timed around its
call in ``fivehand.synthesis.synthesize``.

Prints, per held grasp: the cost of the attempts that ended held, stage by stage; the cost of
every other attempt; and the time outside the attempts (object model, surface samples, the BLAS
limit). The first sum is what a held grasp costs with no rejected attempt at all: a floor on the
synthesiser's rate for this protocol and these checks, whatever the candidate generator, and
the rate two processes would reach at it (at the speed-up ``--speedup`` a second process gives,
default 1.75x, measured by ``bench_held.py``).

Run: .venv/bin/python bench/bench_held_budget.py [--jobs FILE] [--rounds R] [--speedup S]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: The candidate generators (an attempt starts at their call) and the stages timed within one.
GENERATORS = ("power_candidate", "precision_candidate", "side_candidate")
STAGES = (
    "verify_grasp",
    "plan_squeeze",
    "with_pregrasp",
    "contact_epsilon",
    "compliance_columns",
    "_document",
    "replace",
    "_simulated_hold",
)
#: What each timed call is, in the printed table.
LABELS = {
    "candidate": "candidate (pre-shape, placement, closing)",
    "verify_grasp": "verification",
    "plan_squeeze": "execution plan and its check",
    "with_pregrasp": "pregrasp",
    "contact_epsilon": "ε (the wrench hull's Qhull)",
    "compliance_columns": "compliance columns",
    "_document": "document",
    "replace": "document updates (re-checked)",
    "_simulated_hold": "hold test (scene, close, pulls)",
}


@dataclass
class Attempt:
    start: float
    end: float | None = None
    held: bool = False
    stages: Counter = field(default_factory=Counter)


def instrument(mod) -> list[Attempt]:
    """Wrap the synthesiser's generators and stages in ``mod``; returns the list the attempts go to."""
    attempts: list[Attempt] = []

    def generator(name):
        inner = getattr(mod, name)

        def timed(*a, **k):
            if attempts and attempts[-1].end is None:
                attempts[-1].end = time.perf_counter()
            attempts.append(Attempt(time.perf_counter()))
            t = time.perf_counter()
            try:
                return inner(*a, **k)
            finally:
                attempts[-1].stages["candidate"] += time.perf_counter() - t

        setattr(mod, name, timed)

    def stage(name):
        inner = getattr(mod, name)

        def timed(*a, **k):
            t = time.perf_counter()
            out = inner(*a, **k)
            if attempts:  # a document built outside the search (none today) is not an attempt's
                attempts[-1].stages[name] += time.perf_counter() - t
                if name == "_simulated_hold" and out is not None:
                    attempts[-1].held = True
            return out

        setattr(mod, name, timed)

    search = mod._search

    def timed_search(*a, **k):
        try:
            return search(*a, **k)
        finally:
            if attempts and attempts[-1].end is None:
                attempts[-1].end = time.perf_counter()

    for name in GENERATORS:
        generator(name)
    for name in STAGES:
        stage(name)
    mod._search = timed_search
    return attempts


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", default=str(ROOT / "bench" / "jobs" / "held.yaml"))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--speedup", type=float, default=1.75, help="what a second process gives [x]")
    args = ap.parse_args(argv)

    import fivehand.synthesis.synthesize  # noqa: F401  (the package re-exports the function under its name)
    from fivehand.synthesis.batch import load_job_file

    mod = sys.modules["fivehand.synthesis.synthesize"]
    jobs = list(load_job_file(args.jobs).with_simulate().jobs)
    mod.warm_up(jobs)
    attempts = instrument(mod)
    held = 0
    t0 = time.perf_counter()
    for _ in range(args.rounds):
        for job in jobs:
            held += len(mod.synthesize(job).grasps)
    wall = time.perf_counter() - t0
    if not held:
        print("no held grasp: nothing to divide by")
        return 1
    kept = [a for a in attempts if a.held]
    other = [a for a in attempts if not a.held]
    spent = sum(a.end - a.start for a in attempts)
    kept_s = sum(a.end - a.start for a in kept)
    stages = Counter()
    for a in kept:
        stages.update(a.stages)

    def ms(seconds: float) -> str:
        return f"{1e3 * seconds / held:.1f}"

    print(
        f"{len(jobs)} jobs of {args.jobs} x {args.rounds} rounds, simulate: true, 1 process: "
        f"{held} held grasps in {len(attempts)} attempts, {wall:.1f} s, {ms(wall)} ms per held grasp\n"
    )
    print("| per held grasp | ms |\n|---|---|")
    print(f"| **the attempts that ended held** ({len(kept)}) | **{ms(kept_s)}** |")
    for name, seconds in stages.most_common():
        print(f"| · {LABELS.get(name, name)} | {ms(seconds)} |")
    print(f"| · the rest of those attempts | {ms(kept_s - sum(stages.values()))} |")
    print(f"| every other attempt ({len(other)}) | {ms(spent - kept_s)} |")
    print(f"| outside the attempts (object model, samples, BLAS limit) | {ms(wall - spent)} |")
    print(f"| **all** | **{ms(wall)}** |")
    floor = (kept_s + wall - spent) / held
    print(
        f"\nWith no rejected attempt, a held grasp would cost {1e3 * floor:.0f} ms on one process: "
        f"{1 / floor:.1f} held/s, {args.speedup / floor:.1f} held/s on 2 processes at {args.speedup:.2f}x."
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

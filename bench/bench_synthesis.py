"""Grasp-synthesis throughput: valid force-closure grasps per second, per core and on 2 cores.

Jobs: the primitives (sphere, box, cylinder, the paper's pyramid, a prism) ×
(precision, power) on the default hand (HL 0.19 m, HB 0.09 m), μ = 0.6,
10 grasps wanted, seeds 0..R-1. "Per core": all jobs in one process after a
warm-up job (the hand and its fingertip clouds are built once per process).
"2 cores": the same jobs over a ``multiprocessing`` pool of 2 workers, each
warmed up first. Success rate = valid grasps / candidates attempted.

Run: .venv/bin/python bench/bench_synthesis.py [--repeats R]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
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
    return [SynthesisJob(HandParameters(), spec, mu=0.6, kind=kind, n_grasps=10, seed=seed, max_attempts=100)
            for seed in range(repeats) for spec in OBJECTS.values() for kind in KINDS]


def warm(_=None) -> None:
    synthesize(SynthesisJob(HandParameters(), OBJECTS["sphere r 3 cm"], mu=0.6, n_grasps=1, seed=99))


def run(job: SynthesisJob) -> tuple[str, str, int, int, float]:
    r = synthesize(job)
    return job.object_spec["type"], job.kind, len(r.grasps), r.attempts, r.seconds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2, help="seeds per (object, kind)")
    args = ap.parse_args()
    todo = jobs(args.repeats)

    t = time.perf_counter()
    warm()
    print(f"warm-up (hand, clouds, first job): {time.perf_counter() - t:.2f} s")
    t = time.perf_counter()
    rows = [run(j) for j in todo]
    serial = time.perf_counter() - t
    valid = sum(r[2] for r in rows)
    attempts = sum(r[3] for r in rows)
    print(f"\n{'object':10s} {'kind':10s} {'valid':>6s} {'tried':>6s} {'success':>8s} {'grasps/s':>9s}")
    for name in {r[0] for r in rows}:
        for kind in KINDS:
            sel = [r for r in rows if r[0] == name and r[1] == kind]
            v, a, s = sum(r[2] for r in sel), sum(r[3] for r in sel), sum(r[4] for r in sel)
            print(f"{name:10s} {kind:10s} {v:6d} {a:6d} {v / max(a, 1):8.1%} {v / s:9.1f}")
    print(f"\n1 core : {valid} valid grasps in {serial:.2f} s = {valid / serial:.1f} grasps/s; "
          f"success {valid}/{attempts} = {valid / attempts:.1%}")

    with mp.get_context("fork").Pool(2) as pool:
        pool.map(warm, range(2))
        t = time.perf_counter()
        rows2 = pool.map(run, todo, chunksize=1)
        par = time.perf_counter() - t
    valid2 = sum(r[2] for r in rows2)
    print(f"2 cores: {valid2} valid grasps in {par:.2f} s = {valid2 / par:.1f} grasps/s "
          f"(target >= 20; speed-up {serial / par:.2f}x; same grasps: {valid2 == valid})")


if __name__ == "__main__":
    main()

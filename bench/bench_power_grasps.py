"""Power-grasp synthesis: success rate and how often the palm carries the object.

Jobs: the primitives of ``bench_synthesis.py`` (sphere, box, cylinder, the
paper's pyramid, a prism), power grasps only, default hand (HL 0.19 m,
HB 0.09 m), mu = 0.6, 10 grasps wanted, at most 100 candidates, seeds 0..R-1.
Success = valid grasps / candidates tried. "Palm" = valid grasps with at least
one contact on the palm (the wrist link or a long-finger metacarpal), and the
mean number of palm contacts per valid grasp.

Run: .venv/bin/python bench/bench_power_grasps.py [--repeats R]
"""

from __future__ import annotations

import argparse
import time

from bench_synthesis import OBJECTS  # the same primitives (bench/ is on sys.path when run as a script)

from fivehand import HandParameters
from fivehand.hand.self_collision import PALM_PAD_LINKS
from fivehand.synthesis import SynthesisJob, synthesize


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2, help="seeds per object")
    args = ap.parse_args()
    print(f"{'object':22s} {'valid':>6s} {'tried':>6s} {'success':>8s} {'with palm':>10s} {'palm/grasp':>11s}")
    total_valid = total_tried = total_palm = total_palm_contacts = 0
    t = time.perf_counter()
    for name, spec in OBJECTS.items():
        valid = tried = with_palm = palm_contacts = 0
        for seed in range(args.repeats):
            r = synthesize(
                SynthesisJob(HandParameters(), spec, mu=0.6, kind="power", count=10, seed=seed, max_attempts=100)
            )
            valid += len(r.grasps)
            tried += r.attempts
            for g in r.grasps:
                n = sum(c.link in PALM_PAD_LINKS for c in g.contacts)
                with_palm += n > 0
                palm_contacts += n
        print(
            f"{name:22s} {valid:6d} {tried:6d} {100 * valid / max(tried, 1):7.1f}% "
            f"{with_palm:10d} {palm_contacts / max(valid, 1):11.2f}"
        )
        total_valid += valid
        total_tried += tried
        total_palm += with_palm
        total_palm_contacts += palm_contacts
    print(
        f"{'all':22s} {total_valid:6d} {total_tried:6d} {100 * total_valid / max(total_tried, 1):7.1f}% "
        f"{total_palm:10d} {total_palm_contacts / max(total_valid, 1):11.2f}"
    )
    print(f"{time.perf_counter() - t:.1f} s")


if __name__ == "__main__":
    main()

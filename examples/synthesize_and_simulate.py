"""Synthesize -> simulate: find a power grasp of a ball, then test in MuJoCo that the hand holds it.

    python examples/synthesize_and_simulate.py [--radius 0.03] [--mu 0.8] [--seed 0] [--out out/hold]

Synthesis picks contacts on the hand's links and the ball, solves the hand's configuration and checks force
closure, the contact forces and the joint torques. The hold test then squeezes the ball in MuJoCo and pulls
it along each of the six axes with its weight; the grasp holds along an axis when the ball moves less than
the protocol's thresholds (docs/hold-test.md). Writes the grasp document OUT/ball_grasp.json (try
``fivehand simulate OUT/ball_grasp.json --html replay.html``) and needs MuJoCo (``pip install fivehand[sim]``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import fivehand
from fivehand.sim import hold_test


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radius", type=float, default=0.03, help="ball radius [m]")
    ap.add_argument("--mass", type=float, default=0.1, help="ball mass [kg]")
    ap.add_argument("--mu", type=float, default=0.8, help="friction coefficient")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=Path("out/hold"), help="output folder")
    args = ap.parse_args(argv)

    ball = {"type": "sphere", "radius": args.radius, "mass": args.mass}
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(), ball, mu=args.mu, kind="power", count=1, seed=args.seed, max_attempts=100
    )
    result = fivehand.synthesize(job)
    if not result.grasps:
        print(f"no grasp found: {result.reason}")
        return 1
    grasp = result.grasps[0]
    print(
        f"synthesised a {grasp.kind} grasp in {result.attempts} attempts: {len(grasp.contacts)} contacts, "
        f"epsilon {grasp.metrics['epsilon']:.3f}"
    )
    args.out.mkdir(parents=True, exist_ok=True)
    doc = args.out / "ball_grasp.json"
    grasp.save(doc)
    print(f"wrote {doc}")

    hold = hold_test(grasp)
    print("pull  held  largest move [mm]  turn [deg]")
    for run in hold.axes:
        print(
            f"{run.label:>4}  {'yes' if run.held else 'no ':<4}  {run.translation * 1e3:17.2f}  "
            f"{run.rotation * 57.29578:10.1f}"
        )
    print(
        f"held along gravity: {hold.held_gravity}; held {hold.hold_count} of 6 pulls "
        f"({hold.wall_seconds:.1f} s of wall time)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

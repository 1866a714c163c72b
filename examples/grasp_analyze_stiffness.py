"""A grasp -> analyze -> stiffness: synthesise a grasp of a box, save it as a grasp document, then read the
document back and analyse it as ``fivehand analyze`` and ``fivehand stiffness`` do.

    python examples/grasp_analyze_stiffness.py [DOC.json] [--attempts 100] [--out out/grasp]

Without DOC it synthesises a precision grasp of a 5 x 3 x 3 cm box of 100 g (mu 0.8, seed 0) and writes it to
OUT/box_grasp.json; with DOC (a grasp document with hand and q, e.g. one that ``fivehand synthesize`` wrote)
it analyses that one. Analysis: force closure, the Ferrari-Canny quality epsilon, the least contact forces
that hold the object against gravity and the joint torques they need. Stiffness: the grasp's stiffness at the
object's centre of mass (contact pads and joint servos as springs, ``docs/compliance.md``) and how far the
object moves under a 1 N push down.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import fivehand
from fivehand.compliance.document import compliance_report, grasp_compliance
from fivehand.document.analyze import analyze_document

BOX = {"type": "box", "size": [0.05, 0.03, 0.03], "mass": 0.1}


def synthesize_box_grasp(attempts: int) -> fivehand.Grasp:
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(hl=0.19, hb=0.09),
        BOX,
        mu=0.8,
        kind="precision",
        count=1,
        seed=0,
        max_attempts=attempts,
    )
    result = fivehand.synthesize(job)
    if not result.grasps:
        raise SystemExit(f"no grasp in {attempts} attempts ({result.reason}): give more --attempts")
    return result.grasps[0]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("doc", nargs="?", type=Path, help="a grasp document with hand and q (default: synthesise one)")
    ap.add_argument("--attempts", type=int, default=100, help="synthesis attempts without DOC")
    ap.add_argument("--out", type=Path, default=Path("out/grasp"), help="output folder without DOC")
    args = ap.parse_args(argv)

    if args.doc is None:
        args.out.mkdir(parents=True, exist_ok=True)
        args.doc = args.out / "box_grasp.json"
        synthesize_box_grasp(args.attempts).save(args.doc)
        print(f"wrote {args.doc}")
    grasp = fivehand.Grasp.load(args.doc)
    hand = grasp.load_hand()
    print(
        f"{args.doc}: {len(grasp.contacts)} contacts on links "
        + ", ".join(c.link for c in grasp.contacts)
        + f", contact model {grasp.contact_model}, mu {grasp.mu}"
    )

    a = analyze_document(grasp)
    d = a.as_dict()
    print(f"force closure {d['force_closure']}, epsilon {d['epsilon']:.3f}, force QP {d['status']}")
    if d["status"] == "solved":
        print(
            f"least total normal force {d['total_normal_force']:.2f} N for a weight of "
            f"{d['metrics']['weight']:.2f} N, per contact " + ", ".join(f"{f:.2f}" for f in d["normal_forces"])
        )
    if a.max_torque is not None:
        print(f"largest joint torque {a.max_torque:.3f} N m of tau_max {grasp.tau_max} N m")

    analysis = grasp_compliance(grasp, hand=hand)
    report = compliance_report(analysis, grasp, hand=hand, wrench=[0, 0, -1.0, 0, 0, 0])
    k = np.array(report["translational_stiffness"])
    print(f"principal translational stiffnesses {k.round(0)} N/m (weakest {report['stiffness_min']:.0f} N/m)")
    move = np.array(report["response"]["translation"]) * 1e3
    print(f"under 1 N down the object's centre moves {move.round(4)} mm; residuals small: {analysis.check()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

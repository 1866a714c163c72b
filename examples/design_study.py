"""Design study: which hand size grasps a set of objects best? Two hands, two objects, a few seeds.

    python examples/design_study.py [--seeds 3] [--attempts 40] [--grid 6] [--workers 2] [--out out/design]

For each hand (the ANSUR II 5th-percentile woman's, and a large one given by its HL and HB) it measures the
kinematics (workspace volumes, the thumb's opposition, the mass) and runs grasp synthesis on a box and a
cylinder with every seed, then prints per hand the success rate (verified grasps per attempt), the best
Ferrari-Canny epsilon and the least total normal force over the weight, each the mean over the seeds. OUT holds
design.csv, seeds.csv, summary.json and the figures (docs/design-study.md); the same
study as a file: ``fivehand design SWEEP.yaml --out OUT`` (examples/design/percentile_hands.yaml).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from fivehand.design import expand_sweep, run_design


def sweep_spec(seeds: int, attempts: int, grid: int) -> dict:
    """The study, as a sweep file would hold it (lengths in metres, masses in kg)."""
    return {
        "hands": {
            "percentiles": {"sex": ["female"], "p": [5]},
            "explicit": [{"name": "large", "hl": 0.205, "hb": 0.095}],
        },
        "objects": [
            {"name": "box", "type": "box", "size": [0.06, 0.04, 0.04], "mass": 0.1},
            {"name": "cylinder", "type": "cylinder", "radius": 0.03, "height": 0.12, "mass": 0.25},
        ],
        "mu": 0.5,
        "seeds": seeds,
        "grasps": {"kind": "any", "count": 2, "max_attempts": attempts},
        "kinematics": {"grid": grid},
        "pareto": ["mass_kg", "success_rate"],
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="synthesis seeds per hand, object and mu")
    ap.add_argument("--attempts", type=int, default=40, help="synthesis attempts per run")
    ap.add_argument("--grid", type=int, default=6, help="workspace grid intervals per joint")
    ap.add_argument("--workers", type=int, default=None, help="processes (default all cores)")
    ap.add_argument("--no-figures", action="store_true", help="skip the heat maps and the Pareto front")
    ap.add_argument("--out", type=Path, default=Path("out/design"), help="results folder (a new one, or --resume)")
    ap.add_argument("--resume", action="store_true", help="finish a run of the same study in OUT")
    args = ap.parse_args(argv)

    # expand_sweep anchors relative mesh paths at the given path: here, the working directory
    sweep = expand_sweep(sweep_spec(args.seeds, args.attempts, args.grid), Path.cwd() / "design_study.yaml")
    print(
        f"{len(sweep.hands)} hands x {len(sweep.objects)} objects x {len(sweep.seeds)} seeds: "
        f"{len(sweep.jobs)} synthesis runs"
    )
    summary = run_design(
        sweep, args.out, workers=args.workers, resume=args.resume, progress=False, figures=not args.no_figures
    )
    if summary.failed:
        for task, error in summary.failed.items():
            print(f"failed: {task}: {error}")
        return 1
    table = summary.table
    print(f"wrote {summary.out_dir}/ ({summary.done} tasks in {summary.seconds:.1f} s)")
    print("hand          HL [m]  HB [m]  mass [kg]  success rate  best epsilon  force / weight")
    for hand in sweep.hands:
        cells = [
            table.hand_summary(m, hand)["mean"] for m in ("mass_kg", "success_rate", "best_epsilon", "force_ratio")
        ]
        print(
            f"{hand.label:<12}  {hand.params.hl:6.3f}  {hand.params.hb:6.3f}  {cells[0]:9.3f}  "
            f"{cells[1]:12.2f}  {cells[2]:12.3f}  {cells[3]:14.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

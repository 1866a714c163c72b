"""Workspace: sample every finger's joint ranges, measure the fingertip clouds and draw the paper's Fig. 2.

    python examples/workspace.py [--hl 0.19] [--hb 0.09] [--grid 8] [--out out/workspace]

Prints each finger's workspace volume (convex hull of its fingertip cloud), the whole hand's, the largest
ball inside it (the envelope) and the thumb's reach to each fingertip; writes OUT/fig2_workspace.png.
``--grid N`` divides every joint range into N intervals (the paper's scheme; 8 takes a few seconds, 4 is
instant). ``fivehand workspace`` does the same from the command line and also writes the clouds.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import fivehand
from fivehand.kinematics import WorkspaceSampling, compute_workspace


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hl", type=float, default=0.19, help="hand length [m]")
    ap.add_argument("--hb", type=float, default=0.09, help="hand breadth [m]")
    ap.add_argument("--grid", type=int, default=8, help="intervals per joint")
    ap.add_argument("--out", type=Path, default=Path("out/workspace"), help="output folder")
    args = ap.parse_args(argv)

    hand = fivehand.load_hand(hl=args.hl, hb=args.hb)
    ws = compute_workspace(hand, WorkspaceSampling("grid", args.grid))
    print(f"sampled {sum(len(c) for c in ws.clouds.values())} configurations in {ws.seconds:.2f} s")
    print("finger   points   volume [cm^3]")
    for finger, volume in ws.finger_volumes_cm3.items():
        print(f"{finger:<8} {len(ws.clouds[finger]):>6}   {volume:10.1f}")
    print(f"whole hand        {ws.hand_volume_cm3:10.1f}")
    print(
        f"envelope: a ball of {ws.envelope.diameter * 100:.1f} cm fits inside the whole-hand hull, "
        f"centre {ws.envelope.centre.round(3)} m"
    )
    for finger, d in ws.tip_distances.items():
        print(f"thumb tip to {finger} tip: {d.smallest * 100:.1f} to {d.largest * 100:.1f} cm")

    import matplotlib

    matplotlib.use("Agg")
    from fivehand.paper.workspace_figures import figure_workspace

    args.out.mkdir(parents=True, exist_ok=True)
    png = args.out / "fig2_workspace.png"
    figure_workspace(ws, hand).savefig(png)
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Hand -> URDF and MJCF: render a hand of your size, check that Pinocchio and MuJoCo load it, write the files.

    python examples/hand_to_urdf_mjcf.py [--hl 0.19] [--hb 0.09] [--side right] [--out out/hand]

Writes OUT/fivehand_SIDE.urdf, OUT/fivehand_SIDE.xml (the MJCF) and OUT/scene_fivehand_SIDE.xml (floor and
lights around the hand; open it with ``python -m mujoco.viewer --mjcf OUT/scene_fivehand_right.xml``). The
command line does the same with ``fivehand urdf -o`` and ``fivehand mjcf --scene -o``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import fivehand
from fivehand.export.mjcf import scene_string


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hl", type=float, default=0.19, help="hand length [m]")
    ap.add_argument("--hb", type=float, default=0.09, help="hand breadth [m]")
    ap.add_argument("--side", default="right", choices=("right", "left"))
    ap.add_argument("--out", type=Path, default=Path("out/hand"), help="output folder")
    args = ap.parse_args(argv)

    hand = fivehand.load_hand(hl=args.hl, hb=args.hb, side=args.side)  # renders the xacro, builds Pinocchio models
    print(
        f"{hand.model.name}: {hand.model.nq} joints, {hand.model.nframes} frames, "
        f"{len(hand.collision_model.geometryObjects)} collision bodies"
    )
    tip = hand.tip_positions(hand.q_neutral())["middle"]
    print(
        f"middle fingertip of the flat hand: {tip.round(4)} m (wrist frame; HL = {args.hl} m), "
        f"mass {hand.total_mass:.3f} kg"
    )

    args.out.mkdir(parents=True, exist_ok=True)
    name = f"fivehand_{args.side}"
    urdf = args.out / f"{name}.urdf"
    urdf.write_text(hand.urdf)
    mjcf = args.out / f"{name}.xml"
    mjcf.write_text(fivehand.mjcf_string(hl=args.hl, hb=args.hb, side=args.side))
    scene = args.out / f"scene_{name}.xml"
    scene.write_text(scene_string(mjcf.name, hand.params))
    for path in (urdf, mjcf, scene):
        print(f"wrote {path}")

    try:
        import mujoco
    except ImportError:
        print("MuJoCo is not installed (pip install fivehand[sim]): the MJCF was not loaded")
        return 0
    model = mujoco.MjModel.from_xml_path(str(scene))
    print(
        f"MuJoCo loads the scene: {model.nq} joints, {model.nu} actuators, keyframes "
        + ", ".join(model.key(i).name for i in range(model.nkey))
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

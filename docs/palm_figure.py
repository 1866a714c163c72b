"""Draw docs/palm.png: the palm (carpal block + metacarpal pads) at the neutral pose, seen
along z, and the index finger resting on it in the fist pose (side view).

Run: .venv/bin/python docs/palm_figure.py
"""

from __future__ import annotations

from pathlib import Path

import coal
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pinocchio as pin  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402
from scipy.spatial import ConvexHull  # noqa: E402

import fivehand  # noqa: E402
from fivehand.hand.poses import pose_q  # noqa: E402

OUT = Path(__file__).resolve().parent / "palm.png"
PALM = {"wrist", "index_metacarpal", "middle_metacarpal", "ring_metacarpal", "little_metacarpal"}


def surface_points(geom, M: pin.SE3, n: int = 24) -> np.ndarray:
    """Points on a primitive's surface (or its corners), in the wrist frame (k, 3)."""
    if isinstance(geom, coal.Box):
        h = np.asarray(geom.halfSide)
        local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    else:
        u = np.random.default_rng(0).normal(size=(n * n, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        r = geom.radius
        if isinstance(geom, coal.Cylinder):
            ends = np.array([[0, 0, -geom.halfLength], [0, 0, geom.halfLength]])
            local = np.concatenate([e + r * u for e in ends])  # hull of the two end spheres
        else:
            local = r * u
    return local @ M.rotation.T + M.translation


def draw(ax, hand, q, axes, links=None, alpha_other=0.35):
    cm = hand.collision_model
    data, gdata = hand.model.createData(), pin.GeometryData(cm)
    pin.updateGeometryPlacements(hand.model, data, cm, gdata, q)
    for k, g in enumerate(cm.geometryObjects):
        link = g.name.rsplit("_", 1)[0]
        if links is not None and not any(link.startswith(p) for p in links):
            continue
        pts = surface_points(g.geometry, gdata.oMg[k])[:, axes] * 1e3
        hull = pts[ConvexHull(pts).vertices]
        pad = link in PALM and isinstance(g.geometry, coal.Box)
        ax.add_patch(
            Polygon(
                hull,
                closed=True,
                facecolor="#d9a07a" if pad else "#b8c4d6",
                edgecolor="#6b3d1f" if pad else "#4a5a70",
                lw=0.8,
                alpha=0.85 if pad else alpha_other,
                zorder=2 if pad else 1,
            )
        )


def main() -> None:
    hand = fivehand.load_hand()
    hl, hb = hand.params.hl, hand.params.hb
    fig, (top, side) = plt.subplots(1, 2, figsize=(11, 4.8), gridspec_kw={"width_ratios": [1.25, 1]})
    draw(top, hand, hand.q_neutral(), [0, 1])
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, hand.q_neutral())
    for f in ("index", "middle", "ring", "little"):
        mcp = data.oMi[hand.model.getJointId(f"{f}_mcp_abd")].translation * 1e3
        top.plot(*mcp[:2], "k+", ms=7, zorder=3)
    top.set_title(
        f"right hand seen along -z (from the back), neutral pose (HL {hl * 1e3:.0f} mm, HB {hb * 1e3:.0f} mm)\n"
        "carpal block + one pad per metacarpal (brown), MCP centres (+)",
        fontsize=9,
    )
    top.set_xlabel("x [mm] (distal)")
    top.set_ylabel("y [mm] (radial)")
    top.set_aspect("equal")
    top.autoscale_view()
    draw(side, hand, pose_q(hand, "fist"), [0, 2], links=("wrist", "index_"), alpha_other=0.6)
    side.axhline(-0.2 * hb * 1e3, color="#6b3d1f", ls="--", lw=0.8)
    side.text(22, -0.2 * hb * 1e3 + 1.5, "palmar face, 0.2 HB below the metacarpals", fontsize=8, color="#6b3d1f")
    side.set_title("fist pose, index finger (side view):\nits pad rests on the index pad (gap 0.3 mm)", fontsize=9)
    side.set_xlabel("x [mm] (distal)")
    side.set_ylabel("z [mm] (dorsal)")
    side.set_aspect("equal")
    side.autoscale_view()
    fig.tight_layout()
    fig.savefig(OUT, dpi=110)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()

"""The paper's workspace figures, drawn with matplotlib (no display needed).

* :func:`figure_workspace` - Fig. 2: the five fingertip clouds in 3-D, one
  colour per finger, the wrist origin, and the hand at its neutral pose as
  line segments through the joint centres.
* :func:`figure_hull` - Fig. 3: the whole-hand convex hull projected on the
  palm plane (x-y), with the tip-span circle (its diameter is the tip span,
  the largest thumb-finger tip distance) and the envelope ball's circle.

Both return a ``matplotlib.figure.Figure`` (not pyplot-managed); save it with
``fig.savefig(path)``. Axes are in centimetres.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon
from scipy.spatial import ConvexHull

from ..hand.names import FINGERS
from ..kinematics.workspace import Workspace

if TYPE_CHECKING:
    from ..hand.hand import Hand

#: One colour per finger (thumb, index, middle, ring, little).
FINGER_COLOURS: dict[str, str] = dict(
    zip(FINGERS, ("#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd"), strict=False)
)
CM = 100.0


def skeleton(hand: Hand, q: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Per finger, the polyline wrist -> carpal base -> joint centres -> tip, (m, 3) [m]."""
    model = hand.model
    q = hand.q_neutral() if q is None else hand.check_configuration(q)
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    out = {}
    for f in FINGERS:
        pts = [np.zeros(3), data.oMf[model.getFrameId(f"{f}_metacarpal", pin.FrameType.BODY)].translation]
        for jid in hand.finger_joint_ids[f]:
            pts.append(data.oMi[jid].translation)
        pts.append(data.oMf[hand.tip_frame_ids[f]].translation)
        line = [pts[0]]
        for p in pts[1:]:
            if np.linalg.norm(p - line[-1]) > 1e-9:  # 2-DoF joints share a centre
                line.append(p)
        out[f] = np.array(line)
    return out


def _thin(points: np.ndarray, max_points: int, rng: np.random.Generator) -> np.ndarray:
    if len(points) <= max_points:
        return points
    return points[rng.choice(len(points), max_points, replace=False)]


def figure_workspace(workspace: Workspace, hand: Hand, max_points: int = 4000, seed: int = 0) -> Figure:
    """Fig. 2: fingertip clouds (at most ``max_points`` drawn per finger, seeded) and the neutral hand."""
    import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3-D projection)

    rng = np.random.default_rng(seed)
    fig = Figure(figsize=(8, 7), dpi=110)
    ax = fig.add_subplot(projection="3d")
    for f in FINGERS:
        p = _thin(workspace.clouds[f], max_points, rng) * CM
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=1.5, alpha=0.35, color=FINGER_COLOURS[f], label=f)
    for line in skeleton(hand).values():
        line = line * CM
        ax.plot(line[:, 0], line[:, 1], line[:, 2], "-o", color="k", lw=1.5, ms=2.5)
    ax.scatter([0], [0], [0], s=60, marker="*", color="k", label="wrist (origin)")
    ax.set_xlabel("x distal [cm]")
    ax.set_ylabel("y radial [cm]")
    ax.set_zlabel("z dorsal [cm]")
    ax.set_box_aspect(np.ptp(np.concatenate(list(workspace.clouds.values())), axis=0))
    ax.set_title(f"Fingertip workspace ({_sampling_text(workspace)})")
    legend = ax.legend(loc="upper left", fontsize=8)
    for handle in legend.legend_handles:
        handle.set_sizes([25.0])
        handle.set_alpha(1.0)
    ax.view_init(elev=22, azim=-62)
    return fig


def figure_hull(workspace: Workspace, hand: Hand | None = None) -> Figure:
    """Fig. 3: the hand hull on the palm plane, the tip-span circle and the envelope circle."""
    fig = Figure(figsize=(7, 7), dpi=110)
    ax = fig.add_subplot()
    hull_xy = workspace.hand_hull.points[workspace.hand_hull.vertices][:, :2] * CM
    outline = hull_xy[ConvexHull(hull_xy).vertices]
    ax.add_patch(Polygon(outline, closed=True, facecolor="0.9", edgecolor="k", lw=1.5, label="hand hull (projected)"))
    for f in FINGERS:
        pts = workspace.clouds[f][workspace.hulls[f].vertices][:, :2] * CM
        ring = pts[ConvexHull(pts).vertices]
        ax.add_patch(Polygon(ring, closed=True, fill=False, edgecolor=FINGER_COLOURS[f], lw=1.0, label=f))
    best = workspace.tip_span
    centre = best.largest_pair.mean(axis=0)[:2] * CM
    ax.add_patch(
        Circle(
            centre,
            best.largest * CM / 2,
            fill=False,
            ls=":",
            lw=2,
            color="k",
            label=f"tip span, thumb-{best.finger} {best.largest * CM:.1f} cm",
        )
    )
    ax.plot(*(best.largest_pair[:, :2] * CM).T, "k:", lw=1)
    env = workspace.envelope
    env_x, env_y = env.centre[:2] * CM
    ax.add_patch(
        Circle(
            (env_x, env_y),
            env.diameter * CM / 2,
            fill=False,
            ls="--",
            lw=1.5,
            color="tab:blue",
            label=f"largest enveloped ball {env.diameter * CM:.1f} cm",
        )
    )
    if hand is not None:
        for line in skeleton(hand).values():
            ax.plot(*(line[:, :2] * CM).T, "-o", color="0.3", lw=1, ms=2)
    ax.plot([0], [0], "k*", ms=10)
    ax.set_aspect("equal")
    ax.autoscale_view()
    lo = np.minimum(outline.min(axis=0), centre - best.largest * CM / 2)
    hi = np.maximum(outline.max(axis=0), centre + best.largest * CM / 2)
    ax.set_xlim(lo[0] - 1, hi[0] + 1)
    ax.set_ylim(lo[1] - 1, hi[1] + 1)
    ax.set_xlabel("x distal [cm]")
    ax.set_ylabel("y radial [cm]")
    ax.set_title(f"Convex hull of the hand on the palm plane: {workspace.hand_volume_cm3:.0f} cm$^3$")
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(True, lw=0.3)
    return fig


def _sampling_text(w: Workspace) -> str:
    s = w.sampling
    return f"grid, {s.n} intervals per joint" if s.scheme == "grid" else f"{s.n} uniform samples, seed {s.seed}"

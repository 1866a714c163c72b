"""The hand's workspace: fingertip clouds, convex hulls, tip distances and span, envelope.

:func:`compute_workspace` samples every finger (:class:`WorkspaceSampling`),
evaluates the tips with the vectorised :class:`FingerChain`, and measures:

* each finger's fingertip cloud and the volume of its convex hull [cm^3];
* the hull of the whole hand: of the union of the five clouds (Fig. 3);
* the **thumb-finger tip distances** of each finger: the largest and the
  smallest distance [m] between the thumb's tip point and that finger's tip
  point over the sampled configurations (the two chains move independently,
  so every pair of samples is reachable at once). The smallest is an upper
  bound on the true minimum, tightening as the sampling refines. The largest
  over all fingers is the hand's **tip span** (docs/hand-model.md, "Measures
  of hand size"; not the synthesis' pad gap, which is measured between pad
  surfaces);
* the **envelope**: the largest object the hand can envelop, defined here as
  the largest ball contained in the whole-hand hull (its Chebyshev ball,
  found by a linear programme on the hull's facet inequalities). Every
  direction out of that ball meets the fingertips' reach, so the ball can be
  surrounded by the fingertips; a larger ball cannot fit inside their
  envelope. Reported as its diameter [m] and centre.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import linprog
from scipy.spatial import ConvexHull, cKDTree

from .._util.errors import FivehandError
from ..hand.names import FINGERS
from .finger_chain import FingerChain, hand_chains
from .sampling import WorkspaceSampling

if TYPE_CHECKING:
    from ..hand.hand import Hand

M3_TO_CM3 = 1e6
#: Fingers whose tip distance to the thumb is measured.
OPPOSED: tuple[str, ...] = tuple(f for f in FINGERS if f != "thumb")

Progress = Callable[[int, int], None]


class WorkspaceError(FivehandError):
    """A workspace quantity cannot be computed (e.g. a degenerate, flat cloud)."""


@dataclass(frozen=True, eq=False)
class TipDistance:
    """The thumb-finger tip distances of one finger over the workspace.

    Attributes:
        finger: The opposing finger.
        largest, smallest: Distances [m].
        largest_pair, smallest_pair: shape (2, 3) [m]: (thumb tip, fingertip)
            positions realising them.
    """

    finger: str
    largest: float
    smallest: float
    largest_pair: np.ndarray
    smallest_pair: np.ndarray


@dataclass(frozen=True, eq=False)
class Envelope:
    """The largest ball inside the whole-hand hull: diameter [m], centre (3,) [m]."""

    diameter: float
    centre: np.ndarray


@dataclass(frozen=True, eq=False)
class Workspace:
    """Result of :func:`compute_workspace`. Lengths [m], volumes [cm^3].

    Attributes:
        sampling: The scheme used.
        clouds: ``{finger: (N_f, 3)}`` fingertip positions in the wrist frame.
        hulls: ``{finger: scipy ConvexHull}`` of each cloud.
        hand_hull: ConvexHull of the union of the clouds.
        tip_distances: ``{finger: TipDistance}`` for index, middle, ring, little.
        envelope: The :class:`Envelope`.
        seconds: Wall time taken [s].
    """

    sampling: WorkspaceSampling
    clouds: Mapping[str, np.ndarray]
    hulls: Mapping[str, ConvexHull]
    hand_hull: ConvexHull
    tip_distances: Mapping[str, TipDistance]
    envelope: Envelope
    seconds: float = field(default=0.0)

    @property
    def finger_volumes_cm3(self) -> dict[str, float]:
        """Hull volume of each finger's cloud [cm^3]."""
        return {f: float(h.volume * M3_TO_CM3) for f, h in self.hulls.items()}

    @property
    def hand_volume_cm3(self) -> float:
        """Volume of the whole-hand hull [cm^3]."""
        return float(self.hand_hull.volume * M3_TO_CM3)

    @property
    def tip_span(self) -> TipDistance:
        """The finger with the largest thumb-finger tip distance: ``.largest`` is the tip span [m]."""
        return max(self.tip_distances.values(), key=lambda d: d.largest)

    @property
    def sample_counts(self) -> dict[str, int]:
        """Number of fingertip samples per finger."""
        return {f: len(c) for f, c in self.clouds.items()}

    def hull_residual(self) -> float:
        """Largest signed distance [m] of a sample outside the hand hull (<= ~1e-12 when sound).

        Checks the vertices of every finger's hull: the hand hull is convex,
        so holding them it holds every sample of every finger.
        """
        A, b = self.hand_hull.equations[:, :3], self.hand_hull.equations[:, 3]
        return max(float(np.max(c[self.hulls[f].vertices] @ A.T + b)) for f, c in self.clouds.items())

    def envelope_residual(self) -> float:
        """Largest amount [m] by which the envelope ball leaves the hand hull (<= ~1e-9 when sound)."""
        A, b = self.hand_hull.equations[:, :3], self.hand_hull.equations[:, 3]
        return float(np.max(A @ self.envelope.centre + b + self.envelope.diameter / 2))

    def summary(self) -> dict:
        """JSON-ready numbers: volumes [cm^3], tip distances, tip span and envelope [m], counts, seconds."""
        return {
            "sampling": {"scheme": self.sampling.scheme, "n": self.sampling.n, "seed": self.sampling.seed},
            "sample_counts": self.sample_counts,
            "finger_hull_volume_cm3": self.finger_volumes_cm3,
            "hand_hull_volume_cm3": self.hand_volume_cm3,
            "tip_distances_m": {
                f: {"largest": d.largest, "smallest": d.smallest} for f, d in self.tip_distances.items()
            },
            "tip_span_m": self.tip_span.largest,
            "tip_span": {
                "definition": "largest distance between the thumb's tip point and another finger's tip point",
                "finger": self.tip_span.finger,
            },
            "envelope": {
                "definition": "diameter of the largest ball inside the convex hull of all fingertip positions",
                "diameter_m": self.envelope.diameter,
                "centre_m": self.envelope.centre.tolist(),
            },
            "seconds": self.seconds,
        }


def fingertip_cloud(chain: FingerChain, sampling: WorkspaceSampling, progress: Progress | None = None) -> np.ndarray:
    """Tip positions of ``chain`` over ``sampling``, shape (N, 3) [m], wrist frame."""
    total = sampling.count(chain.dof)
    out = np.empty((total, 3))
    done = 0
    for C, S in sampling.trig_chunks(chain):
        m = C.shape[1]
        out[done : done + m] = chain.tip_from_trig(C, S).T
        done += m
        if progress is not None:
            progress(m, total)
    return out


def hull(points: np.ndarray, name: str) -> ConvexHull:
    """ConvexHull of ``points`` (N, 3); WorkspaceError when they are flat or too few."""
    from scipy.spatial import QhullError

    try:
        return ConvexHull(points)
    except (QhullError, ValueError) as exc:
        raise WorkspaceError(f"the {name} cloud has no 3-D convex hull ({len(points)} points): {exc}") from None


def tip_distance(
    thumb: np.ndarray, thumb_hull: ConvexHull, tips: np.ndarray, tips_hull: ConvexHull, finger: str
) -> TipDistance:
    """Largest and smallest thumb-to-``finger`` tip distance over two clouds (N, 3)."""
    a = thumb[thumb_hull.vertices]
    b = tips[tips_hull.vertices]
    d2 = ((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)  # the largest is at hull vertices
    i, j = np.unravel_index(np.argmax(d2), d2.shape)
    tree = cKDTree(tips)
    # Far query points make a nearest-neighbour search slow: bound it by the
    # best distance of a thinned subset first (exact: the bound is attained).
    bound = float(np.min(tree.query(thumb[:: max(1, len(thumb) // 1000)])[0]))
    dist, k = tree.query(thumb, distance_upper_bound=bound * (1.0 + 1e-9) + 1e-15)
    m = int(np.argmin(dist))
    return TipDistance(
        finger,
        float(np.sqrt(d2[i, j])),
        float(dist[m]),
        np.stack([a[i], b[j]]),
        np.stack([thumb[m], tips[k[m]]]),
    )


def largest_inscribed_ball(h: ConvexHull) -> Envelope:
    """The Chebyshev ball of a 3-D hull: max r s.t. a_i . c + b_i + r <= 0 (unit normals a_i)."""
    A, b = h.equations[:, :3], h.equations[:, 3]
    res = linprog(
        c=[0.0, 0.0, 0.0, -1.0],
        A_ub=np.hstack([A, np.ones((len(A), 1))]),
        b_ub=-b,
        bounds=[(None, None)] * 3 + [(0.0, None)],
        method="highs",
    )
    if res.status != 0:
        raise WorkspaceError(f"the inscribed-ball LP failed: {res.message}")
    return Envelope(2.0 * float(res.x[3]), np.asarray(res.x[:3], dtype=float))


def compute_workspace(
    hand: Hand, sampling: WorkspaceSampling | None = None, progress: Progress | None = None
) -> Workspace:
    """Sample every finger of ``hand`` and measure its workspace.

    Args:
        hand: The hand.
        sampling: Default: the paper's grid with 8 intervals per joint.
        progress: Called as ``progress(new, total_all_fingers)`` after each chunk.
    """
    sampling = WorkspaceSampling() if sampling is None else sampling
    t0 = time.perf_counter()
    chains = hand_chains(hand)
    sampling.check_size([c.dof for c in chains.values()])
    total = sum(sampling.count(c.dof) for c in chains.values())
    report = None if progress is None else (lambda m, _t: progress(m, total))
    clouds = {f: fingertip_cloud(chains[f], sampling, report) for f in FINGERS}
    hulls = {f: hull(clouds[f], f) for f in FINGERS}
    # The hull of the union is the hull of the union of the hulls' vertices.
    hand_hull = hull(np.concatenate([clouds[f][hulls[f].vertices] for f in FINGERS]), "whole-hand")
    distances = {f: tip_distance(clouds["thumb"], hulls["thumb"], clouds[f], hulls[f], f) for f in OPPOSED}
    envelope = largest_inscribed_ball(hand_hull)
    return Workspace(sampling, clouds, hulls, hand_hull, distances, envelope, time.perf_counter() - t0)

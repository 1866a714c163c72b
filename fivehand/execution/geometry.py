"""The hand's geometry as the plan needs it: contact gaps and a collision-free pregrasp.

Shapes are the synthesiser's contact shapes (:mod:`fivehand.synthesis.hand_model`:
capsules, spheres and the palm boxes, the hand's collision geometry), distances
those of :mod:`fivehand.synthesis.distances`. Lengths in m, wrist frame.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    import pinocchio as pin

    from ..synthesis.hand_model import ContactShape, SynthesisHand
    from ..synthesis.object_model import ObjectModel

#: Largest gap [m] a contact's squeeze closes (a document's contacts lie within 1 mm).
MAX_GAP = 0.002


def point_shape_distance(shape: ContactShape, M: pin.SE3, point: npt.ArrayLike) -> float:
    """Signed distance [m] from ``point`` (3,) to a contact shape posed at ``M`` (a ``pinocchio.SE3``)."""
    local = M.rotation.T @ (np.asarray(point, dtype=float) - M.translation)
    if shape.kind == "sphere":
        return float(np.linalg.norm(local) - shape.radius)
    if shape.kind == "capsule":  # axis z, half length half_length
        axial = float(np.clip(local[2], -shape.half_length, shape.half_length))
        return float(np.linalg.norm(local - [0.0, 0.0, axial]) - shape.radius)
    excess = np.abs(local) - np.asarray(shape.half_sides, dtype=float)
    return float(np.linalg.norm(np.maximum(excess, 0.0)) + min(float(np.max(excess)), 0.0))


def contact_gaps(sh: SynthesisHand, data: pin.Data, links: Sequence[str], points: np.ndarray) -> np.ndarray:
    """Each contact point's signed distance (m,) [m] to its link's shapes at ``data.oMi``.

    Clipped to +-:data:`MAX_GAP` (0 for a link without shapes).
    """
    out = np.zeros(len(links))
    for k, (link, p) in enumerate(zip(links, points, strict=False)):
        ds = [point_shape_distance(s, sh.shape_transform(data, s), p) for s in sh.shapes if s.link == link]
        out[k] = min(ds) if ds else 0.0
    return np.clip(out, -MAX_GAP, MAX_GAP)


def pregrasp_state(
    sh: SynthesisHand,
    om: ObjectModel,
    object_pose: npt.ArrayLike,
    q: np.ndarray,
    back: np.ndarray,
    movable: np.ndarray,
    links: Sequence[str],
    scales: Sequence[float],
    geometry_data: pin.GeometryData | None = None,
) -> tuple[np.ndarray, float]:
    """The first collision-free ``q + s back`` over ``scales``, and its clearance [m].

    The first ``q + s back`` (clipped to the limits) over ``scales`` at which no shape is deeper
    in the object than at ``q`` and no registered self-collision pair collides, and the smallest
    distance [m] from the object to a shape of a movable contact's link there; ``(q, 0.0)`` when none is.
    ``geometry_data``: the hand's collision ``pinocchio.GeometryData`` to reuse as scratch (made
    when None).
    """
    import pinocchio as pin

    from ..synthesis.distances import coal_transform, min_distance

    hand = sh.hand
    model = hand.model
    data = model.createData()
    gdata = pin.GeometryData(hand.collision_model) if geometry_data is None else geometry_data
    Tc = coal_transform(np.asarray(object_pose, dtype=float))
    pin.forwardKinematics(model, data, q)
    # the deepest shape (exact when inside the object; shapes clear of it are skipped)
    floor = min(0.0, min_distance(sh, data, sh.shapes, om, Tc, within=0.0)[0]) - 1e-6
    moved = {link for link, mv in zip(links, movable, strict=False) if mv}
    moved_shapes = [shape for shape in sh.shapes if shape.link in moved]
    for s in scales:
        qp = np.clip(q + s * back, hand.lower, hand.upper)
        if pin.computeCollisions(model, data, hand.collision_model, gdata, qp, True):
            continue
        # computeCollisions ran the forward kinematics at qp
        if min_distance(sh, data, sh.shapes, om, Tc, within=floor)[0] < floor:
            continue
        near = min_distance(sh, data, moved_shapes, om, Tc)[0] if moved_shapes else 0.0
        return qp, float(near)
    return np.asarray(q, dtype=float).copy(), 0.0

"""Contact Jacobians of points on the hand, expressed in the wrist frame.

For a point p fixed on a link, ``J`` maps joint velocities to the velocity of
the point, written in wrist axes (Pinocchio's ``LOCAL_WORLD_ALIGNED`` at p):

    v_p = J_lin qdot,       J_lin = J_v(o) - [p - o]_x J_w

where o is the origin of the link's parent joint, J_v(o), J_w are its linear
and angular Jacobians and [r]_x the cross-product matrix. The spatial
Jacobian stacks [J_lin; J_w] (linear first, as Pinocchio does).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .._util.linalg import skew
from .._util.validation import choice
from .points import LinkPoint, PointLike, joint_anchor, link_points_at

if TYPE_CHECKING:
    from ..hand.hand import Hand

#: ``"linear"``: 3 x 25 point-velocity Jacobian; ``"spatial"``: 6 x 25, [linear; angular].
JACOBIAN_KINDS: tuple[str, ...] = ("linear", "spatial")


def point_jacobian(
    hand: Hand, q: np.ndarray, point: PointLike, kind: str = "linear", point_frame: str = "link"
) -> np.ndarray:
    """Jacobian of one link point at configuration ``q`` (25,) [rad].

    Args:
        hand: The hand.
        q: The configuration, shape (25,) [rad].
        point: A :class:`~fivehand.kinematics.LinkPoint`, a link name (its
            origin), or ``(link, offset)`` with the offset [m] in the link frame.
        kind: ``"linear"`` -> shape (3, 25) [m/rad]; ``"spatial"`` -> (6, 25),
            rows 3-5 the angular part [rad/rad].
        point_frame: ``"link"`` (default): the offset is in the link frame;
            ``"wrist"``: the offset is the point's position in the wrist frame at ``q``.
    """
    return hand_jacobian(hand, q, [point], kind, point_frame)


def hand_jacobian(
    hand: Hand, q: np.ndarray, points: Iterable[PointLike], kind: str = "linear", point_frame: str = "link"
) -> np.ndarray:
    """Stacked Jacobian of k link points, shape (3k, 25) or (6k, 25), wrist axes.

    Block i (rows ``3i:3i+3``, or ``6i:6i+6`` for ``"spatial"``) belongs to
    ``points[i]``; columns follow Pinocchio's q order. ``point_frame`` as in
    :func:`point_jacobian`.
    """
    kind = choice("kind", kind, JACOBIAN_KINDS)
    q = hand.check_configuration(q)
    data = hand.model.createData()
    pin.computeJointJacobians(hand.model, data, q)
    link_points = link_points_at(hand.model, data, points, point_frame)
    return jacobian_from_data(hand.model, data, link_points, kind)


def jacobian_from_data(
    model: pin.Model, data: pin.Data, points: Sequence[LinkPoint], kind: str = "linear"
) -> np.ndarray:
    """As :func:`hand_jacobian`, with ``computeJointJacobians`` already run on ``data``.

    ``points`` must be :class:`~fivehand.kinematics.LinkPoint` s.
    """
    rows = 3 if kind == "linear" else 6
    J = np.zeros((rows * len(points), model.nv))
    for k, p in enumerate(points):
        joint, local = joint_anchor(model, p)
        Jj = pin.getJointJacobian(model, data, joint, pin.LOCAL_WORLD_ALIGNED)
        oMi = data.oMi[joint]
        r = oMi.rotation @ local
        block = J[rows * k : rows * k + rows]
        block[:3] = Jj[:3] - skew(r) @ Jj[3:]
        if rows == 6:
            block[3:] = Jj[3:]
    return J

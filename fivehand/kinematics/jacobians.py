"""Jacobians of points fixed on the hand's links, in wrist axes: the one place they are computed.

For a point p fixed on a link, ``J`` maps joint velocities to the velocity of
the point, written in wrist axes (Pinocchio's ``LOCAL_WORLD_ALIGNED`` at p).
From Pinocchio's joint Jacobian in the WORLD convention, [v_O; ω] (v_O: the
velocity of the link's point that sits at the wrist origin),

    v_p = v_O + ω × p = [I, −[p]×] [v_O; ω],

restricted to the joints that support the link. The spatial Jacobian stacks
[J_lin; J_ω] (linear first, as Pinocchio does). Every Jacobian of fivehand
(IK, grasp verification, execution plans, the compliant model, its batched
form) comes from :func:`point_jacobians_from_world`.
"""

from __future__ import annotations

import functools
import threading
import weakref
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .._util.linalg import SKEW_MAP
from .._util.validation import choice
from ..hand.tables import hand_table, link_supports
from .points import POINT_FRAMES, LinkPoint, PointLike, as_link_point, link_frame_id

if TYPE_CHECKING:
    from ..hand.hand import Hand

#: ``"linear"``: 3 x 25 point-velocity Jacobian; ``"spatial"``: 6 x 25, [linear; angular].
JACOBIAN_KINDS: tuple[str, ...] = ("linear", "spatial")

_LOCAL = threading.local()
_EYE3 = np.eye(3)


def pinocchio_data(hand: Hand) -> pin.Data:
    """A Pinocchio ``Data`` of ``hand``'s model, one per hand and thread, kept for reuse."""
    cache = getattr(_LOCAL, "data", None)
    if cache is None:
        cache = _LOCAL.data = weakref.WeakKeyDictionary()
    data = cache.get(hand)
    if data is None:  # createData is costly: keep one
        data = cache[hand] = hand.model.createData()
    return data


def support_rows(hand: Hand, links: Sequence[str]) -> np.ndarray:
    """(3m, nv) read-only: 1 where a joint moves the link of row k's point (each link's mask thrice)."""
    key = tuple(links)
    cache = hand_table(hand, "row_masks")
    rows = cache.get(key)
    if rows is None:
        supports = link_supports(hand)
        rows = np.repeat(np.array([supports[link] for link in key], dtype=float).reshape(-1, hand.model.nv), 3, axis=0)
        rows.setflags(write=False)
        if len(cache) < 4096:
            cache[key] = rows
    return rows


@functools.lru_cache(maxsize=64)
def _point_velocity_map(m: int) -> tuple[np.ndarray, np.ndarray]:
    """(A0 (18m,), K (3m, 18m)) with (P.ravel() @ K + A0).reshape(m, 3, 6) = [I, −[p_i]×]."""
    A0: np.ndarray = np.zeros((m, 3, 6))
    A0[:, :, :3] = _EYE3
    K: np.ndarray = np.zeros((m, 3, m, 3, 6))
    skew = SKEW_MAP.reshape(3, 3, 3)
    for i in range(m):
        K[i, :, i, :, 3:] = -skew
    A0, K = A0.reshape(-1), K.reshape(3 * m, 18 * m)
    A0.setflags(write=False)
    K.setflags(write=False)
    return A0, K


def point_jacobians_from_world(
    Jw: np.ndarray, P: np.ndarray, rows: np.ndarray, angular: bool = True
) -> tuple[np.ndarray, np.ndarray | None]:
    """Point Jacobians from the WORLD joint Jacobian: the formula of this module, batched.

    Args:
        Jw: [v_O; ω] Jacobian, shape (..., 6, nv) (Pinocchio's ``data.J`` after
            ``computeJointJacobians``).
        P: The points in the wrist frame, shape (..., m, 3) [m].
        rows: :func:`support_rows` of the points' links, shape (3m, nv).
        angular: Also return the links' angular Jacobians.

    Returns:
        ``(J_lin, J_ang)``, each shape (..., 3m, nv): point velocity [m/rad] and
        link angular velocity [rad/rad]; ``J_ang`` is ``None`` if not ``angular``.
    """
    m = P.shape[-2]
    A0, K = _point_velocity_map(m)
    A = P.reshape(P.shape[:-2] + (3 * m,)) @ K
    A += A0
    J_lin = (A.reshape(A.shape[:-1] + (3 * m, 6)) @ Jw) * rows
    if not angular:
        return J_lin, None
    J_ang = np.tile(Jw[..., 3:, :], (m, 1)) * rows
    return J_lin, J_ang


def link_point_jacobians(
    hand: Hand, q: np.ndarray, links: Sequence[str], P: np.ndarray, angular: bool = True
) -> tuple[np.ndarray, np.ndarray | None]:
    """Jacobians (3m, 25) of points ``P`` (m, 3) [m, wrist frame] fixed on ``links`` at ``q`` (unchecked).

    See :func:`point_jacobians_from_world`; with ``angular=False`` the second result is ``None``.
    """
    data = pinocchio_data(hand)
    pin.computeJointJacobians(hand.model, data, q)
    return point_jacobians_from_world(data.J, P, support_rows(hand, links), angular)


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
    choice("point_frame", point_frame, POINT_FRAMES)
    q = hand.check_configuration(q)
    data = hand.model.createData()  # not pinocchio_data's: a caller may hold views into that one
    pin.computeJointJacobians(hand.model, data, q)  # also the joint placements oMi
    link_points = [as_link_point(p) for p in points]
    if point_frame == "wrist":
        for p in link_points:
            link_frame_id(hand.model, p.link)  # UnknownName listing the links
        P = np.array([p.offset for p in link_points]).reshape(-1, 3)
    else:
        P = wrist_positions(hand.model, data, link_points)
    return _stacked(hand, data, [p.link for p in link_points], P, kind)


def wrist_positions(model: pin.Model, data: pin.Data, points: Sequence[LinkPoint]) -> np.ndarray:
    """Wrist-frame positions (k, 3) [m] of link points at the joint placements ``data.oMi``."""
    out = np.empty((len(points), 3))
    for k, p in enumerate(points):
        frame = model.frames[link_frame_id(model, p.link)]
        out[k] = (data.oMi[frame.parentJoint] * frame.placement).act(p.offset)
    return out


def jacobian_from_data(hand: Hand, data: pin.Data, points: Sequence[LinkPoint], kind: str = "linear") -> np.ndarray:
    """As :func:`hand_jacobian`, with ``computeJointJacobians`` already run on ``data``.

    ``data`` is a ``Data`` of ``hand.model``; ``points`` are :class:`~fivehand.kinematics.LinkPoint` s.
    """
    return _stacked(hand, data, [p.link for p in points], wrist_positions(hand.model, data, points), kind)


def _stacked(hand: Hand, data: pin.Data, links: Sequence[str], P: np.ndarray, kind: str) -> np.ndarray:
    J_lin, J_ang = point_jacobians_from_world(data.J, P, support_rows(hand, links), angular=kind == "spatial")
    if J_ang is None:
        return J_lin
    k, nv = len(links), J_lin.shape[1]
    return np.concatenate([J_lin.reshape(k, 3, nv), J_ang.reshape(k, 3, nv)], axis=1).reshape(6 * k, nv)

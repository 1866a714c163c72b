"""Forward kinematics: tip placements and positions of link points for a configuration.

All positions are in the wrist frame [m]. Configurations ``q`` are shape (25,)
in Pinocchio's order (see :attr:`fivehand.Hand.q_index`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..hand.names import FINGERS
from .points import LinkPoint, PointLike, as_link_point, joint_anchor

if TYPE_CHECKING:
    from ..hand.hand import Hand


class TipKinematics:
    """Fast repeated evaluation of the five fingertip positions.

    Holds one Pinocchio ``Data`` and runs ``forwardKinematics`` followed by
    ``updateFramePlacement`` on the five tip frames only. Not thread-safe
    (one ``Data``); make one per thread.

    Examples:
        >>> fk = TipKinematics(hand)
        >>> fk(hand.q_neutral()).shape      # rows in FINGERS order
        (5, 3)
    """

    def __init__(self, hand: Hand) -> None:
        self.hand = hand
        self._model = hand.model
        self._data = hand.model.createData()
        self._ids = tuple(hand.tip_frame_ids[f] for f in FINGERS)

    def __call__(self, q: np.ndarray) -> np.ndarray:
        """Tip positions [m], shape (5, 3), rows in ``FINGERS`` order (a new array).

        ``q`` must be a float array of shape (25,) (not checked, for speed;
        use :func:`tip_positions` for a checked call).
        """
        model, data, update = self._model, self._data, pin.updateFramePlacement
        pin.forwardKinematics(model, data, q)
        return np.array([update(model, data, fid).translation for fid in self._ids])


def tip_positions(hand: Hand, q: np.ndarray) -> np.ndarray:
    """Fingertip positions [m] in the wrist frame, shape (5, 3), rows in ``FINGERS`` order."""
    return TipKinematics(hand)(hand.check_configuration(q))


def tip_placements(hand: Hand, q: np.ndarray) -> dict[str, pin.SE3]:
    """Fingertip frames in the wrist frame: ``{finger: pin.SE3}`` (x along the distal segment)."""
    q = hand.check_configuration(q)
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    return {f: pin.updateFramePlacement(hand.model, data, hand.tip_frame_ids[f]).copy() for f in FINGERS}


def point_positions(hand: Hand, q: np.ndarray, points: Iterable[PointLike]) -> np.ndarray:
    """Positions [m] in the wrist frame of link points, shape (k, 3).

    Args:
        hand: The hand.
        q: The configuration, shape (25,) [rad].
        points: Each a :class:`~fivehand.kinematics.LinkPoint`, a link name,
            or a ``(link, offset in the link frame)`` pair.
    """
    q = hand.check_configuration(q)
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    return point_positions_from_data(hand.model, data, [as_link_point(p) for p in points])


def point_positions_from_data(model: pin.Model, data: pin.Data, points: Sequence[LinkPoint]) -> np.ndarray:
    """As :func:`point_positions`, with ``data.oMi`` already computed for the configuration."""
    out = np.empty((len(points), 3))
    for k, p in enumerate(points):
        joint, local = joint_anchor(model, p)
        out[k] = data.oMi[joint].act(local)
    return out

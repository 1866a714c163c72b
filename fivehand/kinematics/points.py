"""Points fixed on the hand's links: the contact points of grasps and IK targets.

A :class:`LinkPoint` is a link name (or a ``{finger}_tip`` frame) and an
offset [m] expressed in **that link's frame**. A point known in the wrist
frame at a configuration ``q`` is turned into one with
:func:`link_point_from_wrist`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, TypeAlias, cast

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from .._util.errors import InvalidParameter, UnknownName
from .._util.validation import real_number

if TYPE_CHECKING:
    from ..hand.hand import Hand


@dataclass(frozen=True, eq=False)
class LinkPoint:
    """A point rigidly attached to a link.

    Attributes:
        link: Link name, e.g. ``"index_distal"``, or a tip frame ``"index_tip"``.
        offset: shape (3,) [m], the point in the link's frame.
    """

    link: str
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        if not isinstance(self.link, str):
            raise InvalidParameter("link", self.link, "a link name (str)")
        object.__setattr__(self, "offset", vector3("offset", self.offset))


def vector3(name: str, value: npt.ArrayLike) -> np.ndarray:
    """``value`` as a finite float array of shape (3,), else InvalidParameter."""
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter(name, value, "a finite 3-vector [m]") from None
    if v.shape != (3,):
        raise InvalidParameter(f"{name}.shape", v.shape, "(3,)")
    for x in v:
        real_number(name, x)
    return v.copy()


def link_names(model: pin.Model) -> tuple[str, ...]:
    """Names of the links (Pinocchio BODY frames) of ``model``, tip frames included."""
    return tuple(f.name for f in model.frames if f.type == pin.FrameType.BODY)


def link_frame_id(model: pin.Model, link: str) -> int:
    """Pinocchio frame id of the link ``link``; UnknownName listing the links."""
    if isinstance(link, str) and model.existFrame(link, pin.FrameType.BODY):
        return model.getFrameId(link, pin.FrameType.BODY)
    raise UnknownName("link", link, link_names(model))


#: What names a point on a link: a :class:`LinkPoint`, a link name (its origin) or ``(link, offset)``.
PointLike: TypeAlias = "LinkPoint | str | tuple[str, npt.ArrayLike]"


def as_link_point(point: PointLike) -> LinkPoint:
    """A :class:`LinkPoint` from itself, a link name, or a ``(link, offset)`` pair."""
    if isinstance(point, LinkPoint):
        return point
    if isinstance(point, str):
        return LinkPoint(point)
    try:
        link, offset = point
    except (TypeError, ValueError):
        raise InvalidParameter("contact", point, "a LinkPoint, a link name or a (link, offset) pair") from None
    return LinkPoint(link, cast(np.ndarray, offset))  # LinkPoint.__post_init__ makes it an array (vector3)


def joint_anchor(model: pin.Model, point: LinkPoint) -> tuple[int, np.ndarray]:
    """The parent joint of ``point`` 's link and the point in that joint's frame [m]."""
    frame = model.frames[link_frame_id(model, point.link)]
    return frame.parentJoint, frame.placement.act(point.offset)


#: Frames a point's coordinates may be given in.
POINT_FRAMES: tuple[str, ...] = ("link", "wrist")


def link_point_from_wrist(hand: Hand, q: np.ndarray, link: str, p_wrist: npt.ArrayLike) -> LinkPoint:
    """The :class:`LinkPoint` on ``link`` that sits at ``p_wrist`` (3,) [m] at configuration ``q``."""
    q = hand.check_configuration(q)
    fid = link_frame_id(hand.model, link)
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    oMf = pin.updateFramePlacement(hand.model, data, fid)
    return LinkPoint(link, oMf.actInv(vector3("p_wrist", p_wrist)))

"""Whether a grasp is of a given type: its definition checked from the grasp's own data.

A grasp meets a :class:`~.template.GraspType` when (reasons in brackets):

* every part the template requires touches the object, with its distal pad alone where the rule is
  ``pad`` (``<part>_missing``, ``<part>_not_pad``), and no part it excludes does (``<part>_touches``);
* at least ``min_fingers`` of the fingers index-little touch (``too_few_fingers``);
* the thumb is where the type puts it (``thumb_not_abducted``, ``thumb_not_adducted``): abducted
  when the thumb's trapeziometacarpal abduction ``thumb_tm_abd`` is at least
  :data:`THUMB_ABDUCTED` (the thumb swung out of the palm's plane, facing the finger pads),
  adducted when it is at most :data:`THUMB_ADDUCTED` (the thumb alongside the index);
* a digit with the rule ``side`` touches with the radial side of one of its segments other than
  the pad: that contact's inward normal within :data:`SIDE_DEG` of the segment's radial direction
  (:mod:`.sides`; ``<part>_not_side``);
* the fingers' pad contacts are arranged as the type says (``not_row``, ``not_circle``): in a
  ``row`` every two fingers' contact normals are within :data:`ROW_DEG` of each other (the pads
  side by side, pushing one way against the thumb); in a ``circle`` some two are at least
  :data:`CIRCLE_DEG` apart (the pads spread round the object).

Links map to parts by name (:func:`link_part`): ``{digit}_tip`` is that digit's distal pad, the
other links of a digit are its segments, and the wrist and the four finger metacarpals are the palm.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .._util.errors import InvalidParameter
from ..hand.names import FINGERS
from ..hand.self_collision import PALM_PAD_LINKS
from .template import GraspType

#: ``thumb_tm_abd`` [rad] at and above which the thumb is abducted (20 degrees).
THUMB_ABDUCTED = math.radians(20.0)
#: ``thumb_tm_abd`` [rad] at and below which the thumb is adducted (6 degrees).
THUMB_ADDUCTED = math.radians(6.0)
#: Largest angle [deg] between a side contact's inward normal and its segment's radial direction.
SIDE_DEG = 45.0
#: Largest angle [deg] between two fingers' contact normals in a ``row``.
ROW_DEG = 40.0
#: Smallest largest angle [deg] between two fingers' contact normals in a ``circle``.
CIRCLE_DEG = 45.0


def link_part(link: str) -> tuple[str, str]:
    """``(part, segment)`` of a link: ``("index", "pad")`` for ``index_tip``, ``("palm", link)`` for the palm's."""
    if link in PALM_PAD_LINKS:
        return "palm", link
    digit, _, segment = link.partition("_")
    if digit in FINGERS:
        return digit, "pad" if segment == "tip" else segment
    return "palm", link


def type_mismatch(
    gtype: GraspType,
    links: Sequence[str],
    normals: np.ndarray,
    thumb_tm_abd: float,
    radial: np.ndarray | None = None,
) -> str | None:
    """Why a grasp is not of type ``gtype`` (a reason of the module doc), or None when it is.

    Args:
        gtype: The type.
        links: The link of each contact (m,).
        normals: The contacts' unit inward normals, shape (m, 3), any one frame.
        thumb_tm_abd: The grasp's ``thumb_tm_abd`` joint angle [rad].
        radial: The radial direction of each contact's link (m, 3), the frame of ``normals``
            (:func:`.sides.radial_directions`); needed by a type with a ``side`` rule.
    """
    n = np.asarray(normals, dtype=float)
    if n.shape != (len(links), 3):
        raise InvalidParameter("normals.shape", n.shape, f"({len(links)}, 3), one normal per link")
    if radial is not None and np.shape(radial) != (len(links), 3):
        raise InvalidParameter("radial.shape", np.shape(radial), f"({len(links)}, 3), one direction per link")
    touched: dict[str, set[str]] = {}
    for link in links:
        part, segment = link_part(link)
        touched.setdefault(part, set()).add(segment)
    for part, rule in gtype.contacts.items():
        segs = touched.get(part, set())
        if rule in ("pad", "any", "side") and not segs:
            return f"{part}_missing"
        if rule == "side" and not _touches_side(part, links, normals, radial):
            return f"{part}_not_side"
        if rule == "pad" and segs != {"pad"}:
            return f"{part}_not_pad"
        if rule == "none" and segs:
            return f"{part}_touches"
    if sum(f in touched for f in FINGERS[1:]) < gtype.min_fingers:
        return "too_few_fingers"
    if gtype.thumb == "abducted" and not thumb_tm_abd >= THUMB_ABDUCTED:
        return "thumb_not_abducted"
    if gtype.thumb == "adducted" and not thumb_tm_abd <= THUMB_ADDUCTED:
        return "thumb_not_adducted"
    if gtype.arrangement is not None:
        n = np.asarray(normals, dtype=float)
        pads = [k for k, link in enumerate(links) if link_part(link)[0] in FINGERS[1:] and link.endswith("_tip")]
        spread = _largest_angle(n[pads])
        if gtype.arrangement == "row" and spread > ROW_DEG:
            return "not_row"
        if gtype.arrangement == "circle" and spread < CIRCLE_DEG:
            return "not_circle"
    return None


def _touches_side(part: str, links: Sequence[str], normals: np.ndarray, radial: np.ndarray | None) -> bool:
    """Whether a contact of ``part`` off its pad presses along its segment's radial direction."""
    if radial is None:
        return False
    n, r = np.asarray(normals, dtype=float), np.asarray(radial, dtype=float)
    cos = math.cos(math.radians(SIDE_DEG))
    for k, link in enumerate(links):
        if link_part(link)[0] == part and not link.endswith("_tip"):
            norm = np.linalg.norm(n[k]) * np.linalg.norm(r[k])
            if norm > 0 and float(n[k] @ r[k]) / norm >= cos:
                return True
    return False


def _largest_angle(N: np.ndarray) -> float:
    """The largest angle [deg] between two rows of ``N`` (k, 3), 0 for fewer than two."""
    if len(N) < 2:
        return 0.0
    U = N / np.linalg.norm(N, axis=1, keepdims=True)
    return float(np.degrees(np.arccos(np.clip(np.min(U @ U.T), -1.0, 1.0))))

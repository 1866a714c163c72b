"""Per-hand lookup tables the analyses reuse (link -> parent joint, pad radii, default Kq).

Computed once per :class:`fivehand.Hand` (held weakly) and read-only after.
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from .._util.errors import UnknownName
from .actuators import joint_gains

if TYPE_CHECKING:
    from .hand import Hand

_TABLES: weakref.WeakKeyDictionary[Any, dict] = weakref.WeakKeyDictionary()


def _tables(hand: Hand) -> dict:
    t = _TABLES.get(hand)
    if t is None:
        t = _TABLES[hand] = {}
    return t


def hand_table(hand: Hand, name: str) -> dict:
    """A mutable per-hand cache dict ``name`` (for immutable values only)."""
    return _tables(hand).setdefault(name, {})


def link_joints(hand: Hand) -> Mapping[str, int]:
    """``{link: Pinocchio id of its parent joint}`` (0 for the wrist) for every link."""
    t = _tables(hand)
    if "joints" not in t:
        t["joints"] = MappingProxyType(
            {f.name: int(f.parentJoint) for f in hand.model.frames if f.type == pin.FrameType.BODY}
        )
    return t["joints"]


def parent_joint(hand: Hand, link: str) -> int:
    """The parent joint id of ``link``; UnknownName listing the links."""
    joints = link_joints(hand)
    try:
        return joints[link]
    except (KeyError, TypeError):
        raise UnknownName("link", link, tuple(joints)) from None


def link_supports(hand: Hand) -> Mapping[str, np.ndarray]:
    """``{link: mask (nv,)}``, 1.0 on the joints that move the link (its support), else 0."""
    t = _tables(hand)
    if "supports" not in t:
        model = hand.model
        out = {}
        for link, joint in link_joints(hand).items():
            mask = np.zeros(model.nv)
            for j in model.supports[joint]:
                if j > 0:
                    mask[model.idx_vs[j] : model.idx_vs[j] + model.nvs[j]] = 1.0
            mask.setflags(write=False)
            out[link] = mask
        t["supports"] = MappingProxyType(out)
    return t["supports"]


def link_pad_radii(hand: Hand) -> Mapping[str, float | None]:
    """``{link: radius [m]}`` of each link's largest round collision geometry (None if none)."""
    t = _tables(hand)
    if "radii" not in t:
        radii: dict[str, float | None] = dict.fromkeys(link_joints(hand))
        names = [f.name for f in hand.model.frames]
        for g in hand.collision_model.geometryObjects:
            r = getattr(g.geometry, "radius", None)
            name = names[g.parentFrame]
            if r is not None and name in radii:
                radii[name] = max(float(r), radii[name] or 0.0)
        t["radii"] = MappingProxyType(radii)
    return t["radii"]


def default_joint_stiffness(hand: Hand) -> np.ndarray:
    """``joint_gains(hand.params).kp`` as a read-only array (25,) [N m/rad], q order."""
    t = _tables(hand)
    if "kq" not in t:
        kq = joint_gains(hand.params).kp_vector(hand.q_index)
        kq.setflags(write=False)
        t["kq"] = kq
    return t["kq"]

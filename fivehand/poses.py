"""Named hand poses: joint angles that every test and demo can refer to.

Each pose is a ``{joint name: angle in degrees}`` dict; joints not named stay
at 0 (the flat hand). All angles lie within the default joint limits of
``urdf/hand_data.yaml`` (tested).

* ``open``: flat hand, fingers slightly spread;
* ``fist``: every finger and the thumb curled into the palm;
* ``pinch``: thumb tip against the index fingertip (precision pinch);
* ``power``: fingers and thumb wrapped round a cylinder of about 40 mm.
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import Mapping

import numpy as np

from .errors import UnknownName


def _fingers(mcp: float, pip: float, dip: float) -> dict[str, float]:
    return {
        f"{f}_{j}_flex": a for f in ("index", "middle", "ring", "little")
        for j, a in (("mcp", mcp), ("pip", pip), ("dip", dip))
    }


#: ``{pose name: {joint name: angle [deg]}}``.
POSES_DEG: Mapping[str, Mapping[str, float]] = MappingProxyType({
    "open": MappingProxyType({
        "index_mcp_abd": 8.0, "ring_mcp_abd": 5.0, "little_mcp_abd": 12.0,
        "thumb_tm_abd": 20.0,
    }),
    "fist": MappingProxyType({
        **_fingers(85.0, 100.0, 60.0),
        "ring_cmc_flex": 10.0, "little_cmc_flex": 20.0,
        "thumb_tm_abd": 30.0, "thumb_tm_flex": 30.0, "thumb_mcp_flex": 50.0, "thumb_ip_flex": 40.0,
    }),
    "pinch": MappingProxyType({
        "index_mcp_abd": -1.0, "index_mcp_flex": 53.0, "index_pip_flex": 56.0, "index_dip_flex": 25.0,
        **{f"{f}_mcp_flex": 20.0 for f in ("middle", "ring", "little")},
        "thumb_tm_abd": 30.0, "thumb_tm_flex": 6.0, "thumb_mcp_abd": 5.0,
        "thumb_mcp_flex": 14.0, "thumb_ip_flex": 16.0,
    }),
    "power": MappingProxyType({
        **_fingers(55.0, 70.0, 40.0),
        "ring_cmc_flex": 5.0, "little_cmc_flex": 10.0,
        "thumb_tm_abd": 50.0, "thumb_tm_flex": 10.0, "thumb_mcp_flex": 30.0, "thumb_ip_flex": 30.0,
    }),
})

#: Pose names, in the order the docs list them.
POSE_NAMES: tuple[str, ...] = tuple(POSES_DEG)


def pose_angles(name: str) -> dict[str, float]:
    """``{joint name: angle [rad]}`` of the named pose (see :data:`POSE_NAMES`)."""
    if name not in POSES_DEG:
        raise UnknownName("pose", name, POSE_NAMES)
    return {j: math.radians(a) for j, a in POSES_DEG[name].items()}


def pose_q(hand, name: str) -> np.ndarray:
    """Configuration of ``hand`` in the named pose, shape (25,) [rad], Pinocchio order."""
    return hand.q_from_angles(pose_angles(name))

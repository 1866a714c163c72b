"""Named hand poses: joint angles that every test and demo can refer to.

Each pose is a ``{joint name: angle in degrees}`` dict; joints not named stay
at 0 (the flat hand). All angles lie within the default joint limits of
``urdf/hand_data.yaml``, and at each pose no checked pair of links collides
(the default hand, both sides; tested in Pinocchio and in MuJoCo).

* ``open``: flat hand, fingers slightly spread;
* ``fist``: every finger curled onto the palm (its pad within 1 mm of the
  palm slabs), the thumb tip on the middle finger;
* ``pinch``: thumb pad against the index pad (precision pinch);
* ``power``: fingers and thumb wrapped round a cylinder of about 40 mm.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from .._util.errors import InvalidParameter, UnknownName

if TYPE_CHECKING:
    from .hand import Hand

#: The long fingers (a DIP-PIP coupling applies to them).
LONG_FINGERS: tuple[str, ...] = ("index", "middle", "ring", "little")
#: Smallest gap [m] :func:`fitted_pose_angles` keeps between two links checked for collision.
POSE_CLEARANCE = 1e-4


def _fingers(mcp: float, pip: float, dip: float) -> dict[str, float]:
    return {
        f"{f}_{j}_flex": a
        for f in ("index", "middle", "ring", "little")
        for j, a in (("mcp", mcp), ("pip", pip), ("dip", dip))
    }


#: ``{pose name: {joint name: angle [deg]}}``.
POSES_DEG: Mapping[str, Mapping[str, float]] = MappingProxyType(
    {
        "open": MappingProxyType(
            {
                "index_mcp_abd": 8.0,
                "ring_mcp_abd": 5.0,
                "little_mcp_abd": 12.0,
                "thumb_tm_abd": 20.0,
            }
        ),
        # Each finger's DIP is the largest (on a 0.5 deg grid) that keeps its pad
        # off the palm slabs; the thumb tip rests on the middle finger.
        "fist": MappingProxyType(
            {
                "index_mcp_flex": 90.0,
                "index_pip_flex": 110.0,
                "index_dip_flex": 37.5,
                "middle_mcp_flex": 85.0,
                "middle_pip_flex": 105.0,
                "middle_dip_flex": 52.0,
                "ring_cmc_flex": 10.0,
                "ring_mcp_flex": 85.0,
                "ring_pip_flex": 100.0,
                "ring_dip_flex": 55.0,
                "little_cmc_flex": 20.0,
                "little_mcp_abd": -7.0,
                "little_mcp_flex": 80.0,
                "little_pip_flex": 100.0,
                "little_dip_flex": 54.5,
                "thumb_tm_abd": 50.3,
                "thumb_tm_flex": -17.6,
                "thumb_mcp_abd": 9.2,
                "thumb_mcp_flex": 52.3,
                "thumb_ip_flex": 66.5,
            }
        ),
        # The thumb pad meets the index pad (a gap of about 0.3 mm).
        "pinch": MappingProxyType(
            {
                "index_mcp_abd": -1.0,
                "index_mcp_flex": 53.0,
                "index_pip_flex": 56.0,
                "index_dip_flex": 25.0,
                **{f"{f}_mcp_flex": 20.0 for f in ("middle", "ring", "little")},
                "thumb_tm_abd": 26.0,
                "thumb_tm_flex": 1.6,
                "thumb_mcp_abd": 8.9,
                "thumb_mcp_flex": -7.4,
                "thumb_ip_flex": 49.3,
            }
        ),
        "power": MappingProxyType(
            {
                **_fingers(55.0, 70.0, 40.0),
                "ring_cmc_flex": 5.0,
                "little_cmc_flex": 10.0,
                "thumb_tm_abd": 60.0,
                "thumb_tm_flex": 4.4,
                "thumb_mcp_flex": 26.2,
                "thumb_ip_flex": 28.3,
            }
        ),
    }
)

#: Pose names, in the order the docs list them.
POSE_NAMES: tuple[str, ...] = tuple(POSES_DEG)


def pose_angles(name: str) -> dict[str, float]:
    """``{joint name: angle [rad]}`` of the named pose (see :data:`POSE_NAMES`)."""
    if name not in POSES_DEG:
        raise UnknownName("pose", name, POSE_NAMES)
    return {j: math.radians(a) for j, a in POSES_DEG[name].items()}


def pose_q(hand: Hand, name: str) -> np.ndarray:
    """Configuration of ``hand`` in the named pose, shape (25,) [rad], Pinocchio order."""
    return hand.q_from_angles(pose_angles(name))


def fitted_pose_angles(hand: Hand, name: str, dip_pip_ratio: float | None = None) -> dict[str, float]:
    """The named pose on ``hand``, never with two links in contact: ``{joint: angle [rad]}``.

    The poses are set on the default proportions (HB/HL = 0.474). When, on
    ``hand`` (other proportions, or each long finger's DIP set to
    ``dip_pip_ratio`` x its PIP), two links checked for self-collision would
    come closer than :data:`POSE_CLEARANCE`, the pose is scaled toward the flat
    hand: ``s * angles`` with the largest s in [0, 1] found by bisection (to
    1e-3) that keeps them apart. The MJCF keyframes and the SRDF group states
    are these angles.
    """
    angles = dict(pose_angles(name))
    if dip_pip_ratio is not None:
        if not 0.0 <= float(dip_pip_ratio) <= 1.0:
            raise InvalidParameter("dip_pip_ratio", dip_pip_ratio, "[0, 1]")
        for f in LONG_FINGERS:
            angles[f"{f}_dip_flex"] = float(dip_pip_ratio) * angles.get(f"{f}_pip_flex", 0.0)
    if _clearance(hand, angles, 1.0) >= POSE_CLEARANCE:
        return angles
    lo, hi = 0.0, 1.0
    while hi - lo > 1e-3:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _clearance(hand, angles, mid) >= POSE_CLEARANCE else (lo, mid)
    return {j: lo * a for j, a in angles.items()}


def _clearance(hand: Hand, angles: Mapping[str, float], s: float) -> float:
    """Smallest distance [m] between checked link pairs at ``s * angles``."""
    import pinocchio as pin

    q = hand.q_from_angles({j: s * a for j, a in angles.items()})
    data, gdata = hand.model.createData(), pin.GeometryData(hand.collision_model)
    pin.computeDistances(hand.model, data, hand.collision_model, gdata, q)
    return min(r.min_distance for r in gdata.distanceResults)

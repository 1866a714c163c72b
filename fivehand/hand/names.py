"""Names of the fingers, joints and frames of the fivehand hand (docs/hand-model.md)."""

from __future__ import annotations

#: The five digits, radial to ulnar.
FINGERS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "little")

#: Revolute joints of each finger, in chain order (proximal to distal).
FINGER_JOINTS: dict[str, tuple[str, ...]] = {
    "thumb": ("thumb_tm_abd", "thumb_tm_flex", "thumb_mcp_abd", "thumb_mcp_flex", "thumb_ip_flex"),
    "index": ("index_mcp_abd", "index_mcp_flex", "index_pip_flex", "index_dip_flex"),
    "middle": ("middle_mcp_abd", "middle_mcp_flex", "middle_pip_flex", "middle_dip_flex"),
    "ring": (
        "ring_cmc_abd",
        "ring_cmc_flex",
        "ring_mcp_abd",
        "ring_mcp_flex",
        "ring_pip_flex",
        "ring_dip_flex",
    ),
    "little": (
        "little_cmc_abd",
        "little_cmc_flex",
        "little_mcp_abd",
        "little_mcp_flex",
        "little_pip_flex",
        "little_dip_flex",
    ),
}

#: All 25 joints, finger by finger (thumb first), each finger in chain order.
#: This is fivehand's documentation order; Pinocchio's configuration vector
#: orders fingers differently: use ``Hand.q_index`` to map between them.
JOINTS: tuple[str, ...] = tuple(j for f in FINGERS for j in FINGER_JOINTS[f])

#: Segment links of each finger, proximal to distal (the thumb has no middle).
FINGER_SEGMENTS: dict[str, tuple[str, ...]] = {
    "thumb": ("thumb_metacarpal", "thumb_proximal", "thumb_distal"),
    **{
        f: (f"{f}_metacarpal", f"{f}_proximal", f"{f}_middle", f"{f}_distal")
        for f in ("index", "middle", "ring", "little")
    },
}

#: The root link; it carries the palm geometry.
ROOT_LINK = "wrist"

SIDES: tuple[str, ...] = ("right", "left")
PROPORTIONS: tuple[str, ...] = ("paper", "buchholz")


def tip_frame(finger: str) -> str:
    """Name of the fingertip frame of ``finger``: ``{finger}_tip``."""
    return f"{finger}_tip"

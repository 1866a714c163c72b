"""The hand model: parameters, names, DH tables, the URDF, and the :class:`Hand`.

The xacro template is rendered to URDF; the :class:`Hand` holds the Pinocchio models, with its named poses,
joint drives and self-collision rules.

- :mod:`.parameters`: :class:`HandParameters` (HL, HB, side, proportions), ranges, segment lengths;
- :mod:`.names`: finger, joint, segment and frame names;
- :mod:`.dh`: the paper's Eq. 1, per-finger DH tables and their products;
- :mod:`.data`: the template's package data (``hand_data.yaml``);
- :mod:`.render`: xacro → URDF, cached;
- :mod:`.hand`: :class:`Hand`, :func:`load_hand`, :func:`hand_from_urdf`;
- :mod:`.poses`: named poses (``open``, ``power``, …);
- :mod:`.actuators`: the joint-drive model (servo gains, damping, armature);
- :mod:`.self_collision`: which link pairs are checked for self-collision, and why;
- :mod:`.tables`: per-hand lookup tables (link → parent joint and supporting joints, pad radii, default Kq).
"""

from .dh import FingerDH, dh_matrix, finger_dh, hand_dh
from .hand import Hand, hand_from_urdf, load_hand
from .names import FINGER_JOINTS, FINGERS, JOINTS, tip_frame
from .parameters import HB_RANGE, HL_RANGE, RATIO_RANGE, HandParameters, segment_lengths
from .render import render_urdf, urdf_string

__all__ = [
    "FINGERS",
    "FINGER_JOINTS",
    "FingerDH",
    "HB_RANGE",
    "HL_RANGE",
    "Hand",
    "HandParameters",
    "JOINTS",
    "RATIO_RANGE",
    "dh_matrix",
    "finger_dh",
    "hand_dh",
    "hand_from_urdf",
    "load_hand",
    "render_urdf",
    "segment_lengths",
    "tip_frame",
    "urdf_string",
]

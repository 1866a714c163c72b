"""fivehand: design and analyse a parameterised anthropomorphic 5-finger, 25-DoF hand.

Quick start::

    import fivehand
    hand = fivehand.load_hand(hl=0.19, hb=0.09)      # Pinocchio models inside
    urdf = fivehand.urdf_string(hl=0.19, hb=0.09, side="left")
"""

from .dh import FingerDH, dh_matrix, finger_dh, hand_dh
from .errors import FivehandError, InvalidParameter, ModelError, RenderError, UnknownName
from .hand import Hand, hand_from_urdf, load_hand
from .names import FINGER_JOINTS, FINGERS, JOINTS, tip_frame
from .parameters import (
    HB_RANGE,
    HL_RANGE,
    RATIO_RANGE,
    HandParameters,
    segment_lengths,
)
from .render import render_urdf, urdf_string

__version__ = "0.1.0"

__all__ = [
    "FINGERS",
    "FINGER_JOINTS",
    "FingerDH",
    "FivehandError",
    "HB_RANGE",
    "HL_RANGE",
    "Hand",
    "HandParameters",
    "InvalidParameter",
    "JOINTS",
    "ModelError",
    "RATIO_RANGE",
    "RenderError",
    "UnknownName",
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

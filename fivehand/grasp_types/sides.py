"""The radial side of the hand's finger links: the direction a side-opposition contact presses along.

A finger's flexion joints turn about its links' y axes (``docs/hand-model.md``), so a link's y
axis is normal to the finger's flexion plane; for a right hand it points toward the thumb (the
wrist's +y at rest), for a left hand (the mirror image) away from it. The radial direction of a
finger link is therefore its y axis, negated for a left hand. The thumb and the palm have none
(zero).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..hand.names import FINGERS
from ..kinematics.points import link_frame_id
from .definition import link_part

if TYPE_CHECKING:
    from ..hand.hand import Hand


def radial_directions(hand: Hand, data: pin.Data, links: Sequence[str]) -> np.ndarray:
    """Unit radial directions (m, 3), wrist frame, of ``links`` at the joint placements of ``data``.

    ``data`` must hold ``forwardKinematics`` of ``hand.model`` at the configuration of interest;
    rows of thumb and palm links are 0. Raises UnknownName for a link the hand does not have.
    """
    model = hand.model
    sign = 1.0 if hand.params.side == "right" else -1.0
    out = np.zeros((len(links), 3))
    for k, link in enumerate(links):
        frame = model.frames[link_frame_id(model, link)]  # UnknownName listing the links
        if link_part(link)[0] not in FINGERS[1:]:
            continue
        R = data.oMi[frame.parentJoint].rotation @ frame.placement.rotation
        out[k] = sign * R[:, 1]
    return out

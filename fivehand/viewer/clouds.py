"""Quick fingertip clouds for the viewer: random configurations within the limits.

For the measured workspace (hulls, volumes, the paper's Fig. 2-3) use
:mod:`fivehand.kinematics`; this is only a picture of where each tip can go.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..hand.names import FINGERS

if TYPE_CHECKING:
    from ..hand import Hand


def sample_tip_clouds(hand: Hand, n: int = 1500, seed: int = 0) -> dict[str, np.ndarray]:
    """``{finger: (n, 3)}`` fingertip positions [m], wrist frame, of ``n`` random configurations.

    The configurations are drawn uniformly within the joint limits (seeded, deterministic).
    """
    rng = np.random.default_rng(seed)
    qs = rng.uniform(hand.lower, hand.upper, size=(int(n), hand.nq))
    data = hand.model.createData()
    clouds = {f: np.empty((len(qs), 3)) for f in FINGERS}
    for k, q in enumerate(qs):
        pin.framesForwardKinematics(hand.model, data, q)
        for f in FINGERS:
            clouds[f][k] = data.oMf[hand.tip_frame_ids[f]].translation
    return clouds

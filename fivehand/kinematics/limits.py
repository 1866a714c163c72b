"""Joint limits: checks that name the offending joint, and clipping.

Configurations are shape (25,) in Pinocchio's q order [rad]; the limits are
``hand.lower`` / ``hand.upper`` (the URDF's, from ``hand_data.yaml``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._util.errors import NotWithinJointLimits
from .._util.validation import number_in_range
from ..hand.names import JOINTS

if TYPE_CHECKING:
    from ..hand.hand import Hand


@dataclass(frozen=True)
class LimitViolation:
    """One joint outside its limits: name, value, limits [rad], and by how much [rad] (> 0)."""

    joint: str
    value: float
    lower: float
    upper: float

    @property
    def excess(self) -> float:
        """Distance [rad] from ``value`` to the nearest limit."""
        return max(self.lower - self.value, self.value - self.upper)


def limit_violations(hand: Hand, q: np.ndarray, tol: float = 0.0) -> list[LimitViolation]:
    """Joints of ``q`` further than ``tol`` [rad] outside their limits, in ``JOINTS`` order."""
    q = hand.check_configuration(q)
    tol = number_in_range("tol", tol, 0.0, np.pi, "rad")
    lower, upper = hand.lower, hand.upper
    out = []
    for name in JOINTS:
        i = hand.q_index[name]
        if q[i] < lower[i] - tol or q[i] > upper[i] + tol:
            out.append(LimitViolation(name, float(q[i]), float(lower[i]), float(upper[i])))
    return out


def within_limits(hand: Hand, q: np.ndarray, tol: float = 0.0) -> bool:
    """True when every joint of ``q`` is within its limits (to ``tol`` [rad])."""
    return not limit_violations(hand, q, tol)


def check_joint_limits(hand: Hand, q: np.ndarray, tol: float = 0.0) -> np.ndarray:
    """Return ``q`` as (25,) floats, or raise :class:`NotWithinJointLimits` for the first bad joint."""
    bad = limit_violations(hand, q, tol)
    if bad:
        v = bad[0]
        raise NotWithinJointLimits(v.joint, v.value, v.lower, v.upper)
    return hand.check_configuration(q)


def clip_to_limits(hand: Hand, q: np.ndarray) -> np.ndarray:
    """``q`` with every joint clipped into its limits, shape (25,)."""
    return np.clip(hand.check_configuration(q), hand.lower, hand.upper)


def mid_configuration(hand: Hand) -> np.ndarray:
    """The middle of every joint range, shape (25,): a bent, non-singular pose."""
    return 0.5 * (hand.lower + hand.upper)

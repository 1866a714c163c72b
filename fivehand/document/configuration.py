"""The one configuration form in files: joint angles by joint name.

A configuration is ``{"index_mcp_flex": 0.6, "index_pip_flex": 0.8, ...}``,
angles in radians; joints not named are at 0 rad (within every joint's
limits). A list of angles is accepted only beside an explicit ``"order"`` key
naming its joints, ``{"order": ["index_mcp_flex", ...], "q": [0.6, ...]}``: a
bare list is refused, since fivehand's documentation order
(:data:`fivehand.JOINTS`) and Pinocchio's order differ.

A ``--q`` file (``fivehand view --q FILE``) holds a JSON object with a ``q``
key in either form (so a grasp document works as one), or the name -> angle
object itself. In code a configuration is the (25,) vector in Pinocchio's order
(:meth:`fivehand.Hand.q_from_angles`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter, UnknownName
from .._util.validation import number_in_range, real_number
from ..hand.names import JOINTS
from .read import DocumentError, read_value

if TYPE_CHECKING:
    from ..hand import Hand

#: The allowed forms, for messages.
FORMS = '{joint: angle [rad]}, or a list beside "order": [joint names]'


def angles_from(q: Any, order: Any = None, prefix: str = "q") -> dict[str, float]:
    """``{joint: angle}`` [rad] from the file forms (see module doc); names and numbers checked.

    Raises:
        InvalidParameter: a bare list, a list whose length differs from ``order``,
            an unknown or repeated joint name, or a non-number.
    """
    if isinstance(q, Mapping):
        if order is not None:
            raise InvalidParameter("order", order, f"absent when {prefix} is a {{joint: angle}} object")
        pairs = list(q.items())
        names = [f"{prefix}.{j}" for j, _ in pairs]
    elif isinstance(q, list):
        if order is None:
            raise InvalidParameter(
                prefix, f"<a list of {len(q)} angles>", FORMS, hint="a bare list is ambiguous: name the joints"
            )
        if not isinstance(order, list) or not all(isinstance(j, str) for j in order):
            raise InvalidParameter("order", order, "a list of joint names")
        if len(order) != len(q):
            raise InvalidParameter(f"len({prefix})", len(q), f"len(order) = {len(order)} angles")
        pairs = list(zip(order, q, strict=False))
        names = [f"{prefix}[{i}]" for i in range(len(q))]
    else:
        raise InvalidParameter(prefix, q, FORMS)
    angles: dict[str, float] = {}
    for name, (joint, value) in zip(names, pairs, strict=False):
        if joint not in JOINTS:
            raise UnknownName("joint", joint, JOINTS)
        if joint in angles:
            raise InvalidParameter("order", joint, "each joint at most once")
        angles[joint] = real_number(name, value)
    return angles


def q_vector(hand: Hand, angles: Mapping[str, float], prefix: str = "q") -> np.ndarray:
    """Configuration (25,) [rad], Pinocchio order, of ``angles``; each within ``hand``'s limits."""
    lower, upper = hand.lower, hand.upper
    for joint, a in angles.items():
        i = hand.q_index[joint]
        number_in_range(
            f"{prefix}.{joint}",
            a,
            lower[i],
            upper[i],
            "rad",
            hint=f"[{math.degrees(lower[i]):g}, {math.degrees(upper[i]):g}] deg",
        )
    return hand.q_from_angles(dict(angles))


def angles_dict(hand_or_index: Hand | Mapping[str, int], q: npt.ArrayLike) -> dict[str, float]:
    """The file form ``{joint: angle}`` of a (25,) configuration in Pinocchio order, in JOINTS order."""
    index = cast("Mapping[str, int]", getattr(hand_or_index, "q_index", hand_or_index))  # a Hand's or the index
    q = np.asarray(q, dtype=float)
    return {j: float(q[index[j]]) for j in JOINTS}


def load_configuration(hand: Hand, path: str | Path) -> np.ndarray:
    """The configuration of a ``--q`` file (see module doc) for ``hand``, shape (25,) [rad].

    Raises:
        DocumentError: naming the file, and the field and allowed values.
    """
    data = read_value(path)
    try:
        if isinstance(data, Mapping) and "q" in data:
            return q_vector(hand, angles_from(data["q"], data.get("order")))
        if isinstance(data, Mapping):
            return q_vector(hand, angles_from(data))
        return q_vector(hand, angles_from(data))
    except (InvalidParameter, UnknownName) as exc:
        raise DocumentError(path, str(exc)) from None

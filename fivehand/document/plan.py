"""The ``plan`` of a grasp document: how the hand's position servos execute the grasp.

In a file (``fivehand-grasp/2``), joint values by joint name as ``q`` is
(:mod:`.configuration`)::

    "plan": {
      "pregrasp": {"index_mcp_flex": 0.52, ...},   # servo targets before closing [rad]
      "grasp":    {"index_mcp_flex": 0.61, ...},   # the contact pose: the document's q [rad]
      "squeeze":  {"index_mcp_flex": 0.66, ...},   # servo targets that make the grip [rad]
      "kp":       {"index_mcp_flex": 1.2, ...},    # servo stiffness assumed [N m/rad]
      "tau_max": 0.6,                              # servo torque bound assumed [N m], or null
      "contact_stiffness": [10000.0, 10000.0],     # (k_n, k_t) of the contact springs [N/m]
      "forces": [[0.1, -0.2, 1.3], ...]            # f*, one per contact, wrist frame [N]
    }

Joints not named in ``pregrasp``, ``grasp`` or ``squeeze`` are at 0 rad, as in
``q``; ``kp`` names every joint. In code the plan is a
:class:`fivehand.execution.ExecutionPlan` (vectors in Pinocchio's q order).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any, cast

import numpy as np
from pydantic import Field

from .._util.errors import InvalidParameter
from .._util.input_limits import MAX_TAU
from .configuration import angles_dict, angles_from
from .validate import FileModel, ForceComponent, Name

if TYPE_CHECKING:
    from ..execution.plan import ExecutionPlan
    from ..hand import Hand

Angles = Annotated[dict[Name, float], Field(max_length=64, description="{joint: angle [rad]}")]
Gains = Annotated[
    dict[Name, Annotated[float, Field(gt=0, le=1e6)]], Field(max_length=64, description="{joint: kp [N m/rad]}")
]
Stiffness = Annotated[float, Field(gt=0, le=1e9, description="[N/m]")]


class PlanModel(FileModel):
    """A grasp document's ``plan`` (see :mod:`fivehand.document.plan`)."""

    pregrasp: Angles
    grasp: Angles
    squeeze: Angles
    kp: Gains
    tau_max: Annotated[float | None, Field(gt=0, le=MAX_TAU, description="[N m]")] = None
    contact_stiffness: Annotated[list[Stiffness], Field(min_length=2, max_length=2, description="(k_n, k_t) [N/m]")]
    forces: Annotated[
        list[Annotated[list[ForceComponent], Field(min_length=3, max_length=3)]],
        Field(max_length=64, description="f* per contact [N], wrist frame"),
    ]


def plan_dict(hand: Hand, plan: ExecutionPlan) -> dict[str, Any]:
    """The file form of an :class:`~fivehand.execution.ExecutionPlan` of ``hand``."""
    return {
        "pregrasp": angles_dict(hand, plan.pregrasp),
        "grasp": angles_dict(hand, plan.grasp),
        "squeeze": angles_dict(hand, plan.squeeze),
        "kp": angles_dict(hand, plan.kp),
        "tau_max": plan.tau_max,
        "contact_stiffness": [float(x) for x in plan.contact_stiffness],
        "forces": [[float(x) for x in f] for f in plan.forces],
    }


def plan_from(hand: Hand, raw: dict, m: PlanModel) -> ExecutionPlan:
    """The :class:`~fivehand.execution.ExecutionPlan` of a checked ``plan`` for ``hand``.

    ``raw`` is the plan's decoded JSON.

    Raises:
        InvalidParameter: an unknown joint, or a ``kp`` that does not name every joint.
    """
    from ..execution.plan import ExecutionPlan

    vectors = {}
    for key in ("pregrasp", "grasp", "squeeze", "kp"):
        values = angles_from(raw[key], prefix=f"plan.{key}")
        missing = [j for j in hand.q_index if j not in values]
        if missing and key == "kp":
            raise InvalidParameter(
                f"plan.{key}",
                f"<{len(values)} joints>",
                "every joint of the hand",
                hint=f"missing {', '.join(missing[:4])}{' ...' if len(missing) > 4 else ''}",
            )
        v = np.zeros(hand.model.nq)
        for j, a in values.items():
            v[hand.q_index[j]] = a
        vectors[key] = v
    return ExecutionPlan(
        vectors["pregrasp"],
        vectors["grasp"],
        vectors["squeeze"],
        vectors["kp"],
        m.tau_max,
        np.array(m.forces, dtype=float).reshape(-1, 3),
        cast("tuple[float, float]", tuple(m.contact_stiffness)),  # PlanModel: exactly two
    )


__all__ = ["PlanModel", "plan_dict", "plan_from"]

"""Executing a grasp with the hand's position servos: the plan, the squeeze, and the compliant hold check.

* :mod:`.servo_model`: contacts as springs in series with the servos, and the
  forces under a load (an active-set solve);
* :mod:`.squeeze`: the squeeze forces and the servo targets that produce them;
* :mod:`.prediction`: the compliant check of a squeeze under the test loads;
* :mod:`.geometry`: contact gaps and a collision-free pregrasp;
* :mod:`.plan`: :class:`ExecutionPlan` and :func:`plan_grasp` (:func:`plan_squeeze`, then
  :func:`with_pregrasp`).

The derivation is written up in ``docs/execution-plan.md``.
"""

from .plan import (
    BACKOFF,
    CONTACT_STIFFNESS,
    ExecutionPlan,
    PlannedGrasp,
    PlannedSqueeze,
    plan_grasp,
    plan_squeeze,
    with_pregrasp,
)
from .prediction import LOAD_LABELS, REQUIRED_MARGIN, HoldPrediction, LoadPrediction, load_cases, predict_hold
from .servo_model import ContactForces, ServoContactModel, contact_forces

__all__ = [
    "BACKOFF",
    "CONTACT_STIFFNESS",
    "ContactForces",
    "ExecutionPlan",
    "HoldPrediction",
    "LOAD_LABELS",
    "LoadPrediction",
    "PlannedGrasp",
    "PlannedSqueeze",
    "REQUIRED_MARGIN",
    "ServoContactModel",
    "contact_forces",
    "plan_grasp",
    "plan_squeeze",
    "predict_hold",
    "load_cases",
    "with_pregrasp",
]

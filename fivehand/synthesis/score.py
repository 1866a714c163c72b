"""The ranking score of a verified grasp (higher is better).

    score = ε − FORCE_WEIGHT · F / W

* ε: Ferrari–Canny ε L1 of the grasp (per unit total normal force, torques
  over the object's max radius): the largest disturbance wrench the grasp
  resists in every direction; dominant term.
* F / W: the minimal total normal force holding the object against gravity,
  over its weight (dimensionless, >= 1/μ-ish): how hard the hand must squeeze.
* FORCE_WEIGHT = 0.001: a tie-breaker; ε differences above ~0.001 decide first.

Ties keep the order in which the grasps were found (a stable sort).
"""

from __future__ import annotations

from collections.abc import Mapping

#: Weight of the normalised total normal force in the score.
FORCE_WEIGHT = 1e-3


def grasp_score(metrics: Mapping[str, float]) -> float:
    """``epsilon − FORCE_WEIGHT · total_normal_force / weight`` (see the module doc)."""
    weight = metrics.get("weight", 0.0)
    ratio = metrics["total_normal_force"] / weight if weight > 0 else 0.0
    return float(metrics["epsilon"] - FORCE_WEIGHT * ratio)

"""The compliant hold check: will a squeeze hold its object under each test load? No simulator.

For each test load (:func:`load_cases`: none, then the object's weight
``m |g|`` along +x, -x, +y, -y, +z, -z of the wrist frame, the loads the MuJoCo
hold test applies, and along gravity when it lies along no axis) the contact
forces of the servo model (:func:`.servo_model.contact_forces`) are predicted
and judged:

* **friction margin** of a contact: ``1 - |f_t| / (mu f_n)``, 1 for a purely
  normal force, 0 on the friction cone, negative outside it; the load case's
  margin is the smallest over the contacts that stay in contact;
* **torque ratio**: ``max_j |(J^T f)_j| / tau_max``;
* **motion**: how far the object's COM moves [m] and how far it turns [rad]
  from its pose in the document (:attr:`.servo_model.ContactForces.motion`:
  the press's unbalanced part and the load's compliant share);
* the load **holds** when the contacts that stay touching still hold the
  object (their ``G Kc G^T`` is regular), its margin is at least
  :data:`REQUIRED_MARGIN`, its torque ratio at most 1, and the object moves
  less than :data:`MAX_TRANSLATION` and turns less than :data:`MAX_ROTATION`,
  the MuJoCo hold test's own thresholds (:class:`fivehand.sim.result.Thresholds`):
  a grip that settles the object farther than that fails the hold test however
  well its forces hold.

A grasp's prediction holds when every load case holds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..sim.result import Thresholds
from .servo_model import ServoContactModel, contact_forces

#: The load cases, in order: no load, then the six pulls of the hold test.
LOAD_LABELS: tuple[str, ...] = ("rest", "+x", "-x", "+y", "-y", "+z", "-z")
#: Smallest friction margin of a load case that holds: 1 % of the friction limit (the squeeze
#: itself is planned inside :data:`.squeeze.CONE_FRACTION` of mu; the choice is measured in
#: bench/README.md, "The execution plan").
REQUIRED_MARGIN = 0.01
#: The margin reported for a load case under which the object comes free.
FREE_MARGIN = -1.0
#: Largest predicted motion of a load case that holds: the COM's translation [m] and the turn [rad]
#: at which the MuJoCo hold test fails a run (:class:`fivehand.sim.result.Thresholds`' defaults).
MAX_TRANSLATION, MAX_ROTATION = Thresholds().translation, Thresholds().rotation


def load_cases(mass: float, gravity: npt.ArrayLike) -> dict[str, np.ndarray]:
    """The external wrenches (6,) [N, N m] of the check by label.

    ``rest`` (none), the weight ``m |g|`` along each axis direction, and ``gravity``
    (``m g``) when g lies along no axis.
    """
    g = np.asarray(gravity, dtype=float)
    weight = float(mass * np.linalg.norm(g))
    loads = {"rest": np.zeros(6)}
    for label in LOAD_LABELS[1:]:
        w = np.zeros(6)
        w["xyz".index(label[1])] = weight if label[0] == "+" else -weight
        loads[label] = w
    if weight > 0 and not any(np.allclose(w[:3], mass * g, rtol=0, atol=1e-12 * weight) for w in loads.values()):
        loads["gravity"] = np.r_[mass * g, np.zeros(3)]
    return loads


@dataclass(frozen=True, eq=False)
class LoadPrediction:
    """The predicted forces of one load case.

    Attributes:
        label: The load case (:data:`LOAD_LABELS`, or ``"gravity"``).
        wrench: The external wrench (6,) [N, N m].
        forces: Contact forces (m, 3) [N].
        active: Contacts that stay touching (m,).
        margin: Smallest friction margin over the active contacts (:data:`FREE_MARGIN` when free).
        torque_ratio: ``max |J^T f| / tau_max``.
        holds: See the module doc.
        translation: Predicted motion of the object's COM [m] (0 when free).
        rotation: Predicted turn of the object [rad] (0 when free).
    """

    label: str
    wrench: np.ndarray
    forces: np.ndarray
    active: np.ndarray
    margin: float
    torque_ratio: float
    holds: bool
    translation: float = 0.0
    rotation: float = 0.0


@dataclass(frozen=True, eq=False)
class HoldPrediction:
    """The compliant check of a squeeze over every load case (:func:`predict_hold`)."""

    loads: tuple[LoadPrediction, ...]

    @property
    def holds(self) -> bool:
        """True when every load case holds."""
        return all(p.holds for p in self.loads)

    @property
    def margin(self) -> float:
        """The smallest margin over the load cases."""
        return min(p.margin for p in self.loads)

    def __getitem__(self, label: str) -> LoadPrediction:
        return next(p for p in self.loads if p.label == label)

    def metrics(self) -> dict[str, float | bool]:
        """Grasp-document metrics of the prediction.

        ``plan_margin_<case>`` per load case (``rest``, ``px``, ``mx``, ``py``, ``my``, ``pz``,
        ``mz``, ``gravity``), ``plan_margin`` (the smallest), ``plan_torque_ratio`` (the largest),
        ``plan_translation`` [m] and ``plan_rotation`` [rad] (the largest predicted motion; a load
        case under which the object comes free counts 0, its margin says so) and ``plan_holds``.
        """
        out: dict[str, float | bool] = {f"plan_margin_{metric_suffix(p.label)}": p.margin for p in self.loads}
        out["plan_margin"] = self.margin
        out["plan_torque_ratio"] = max(p.torque_ratio for p in self.loads)
        out["plan_translation"] = max(p.translation for p in self.loads)
        out["plan_rotation"] = max(p.rotation for p in self.loads)
        out["plan_holds"] = self.holds
        return out


def metric_suffix(label: str) -> str:
    """``"+x"`` -> ``"px"``, ``"-z"`` -> ``"mz"``; other labels unchanged."""
    return {"+": "p", "-": "m"}[label[0]] + label[1] if label[0] in "+-" else label


def predict_hold(
    model: ServoContactModel,
    dq: np.ndarray,
    loads: Mapping[str, np.ndarray],
    tau_max: float | None,
    first_failure: bool = False,
) -> HoldPrediction:
    """Predict every load case of ``loads`` (label -> wrench (6,)) for a servo offset ``dq``.

    ``dq`` (25,) [rad] is the offset past the contact pose (module doc). With ``first_failure``
    the prediction ends at the first load case that does not hold (in the order of ``loads``):
    its verdict is the same, its cases only those up to that one.
    """
    out = []
    cache: dict = {}
    for label, w in loads.items():
        cf = contact_forces(model, dq, w, cache)
        if not cf.held:
            out.append(LoadPrediction(label, w, cf.forces, cf.active, FREE_MARGIN, 0.0, False))
            if first_failure:
                break
            continue
        stick = cf.active & ~cf.sliding
        margin = friction_margins(cf.forces[stick], model.normals[stick], model.mu[stick])
        worst = float(np.min(margin)) if len(margin) else FREE_MARGIN
        tau = model.jacobian.T @ cf.forces.ravel()
        ratio = 0.0 if tau_max is None else float(np.max(np.abs(tau)) / tau_max)
        shift, turn = float(np.linalg.norm(cf.motion[:3])), float(np.linalg.norm(cf.motion[3:]))
        out.append(
            LoadPrediction(
                label,
                w,
                cf.forces,
                cf.active,
                max(worst, FREE_MARGIN),
                ratio,
                worst >= REQUIRED_MARGIN and ratio <= 1.0 and shift < MAX_TRANSLATION and turn < MAX_ROTATION,
                shift,
                turn,
            )
        )
        if first_failure and not out[-1].holds:
            break
    return HoldPrediction(tuple(out))


def friction_margins(forces: np.ndarray, normals: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """``1 - |f_t| / (mu f_n)`` per contact (k,) for forces and unit normals (k, 3).

    -inf where ``mu f_n`` is 0 and a tangential force remains, 1 for a zero force.
    """
    fn = np.einsum("ij,ij->i", forces, normals)
    ft = np.linalg.norm(forces - fn[:, None] * normals, axis=1)
    cap = mu * np.maximum(fn, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(cap > 0, 1.0 - ft / np.where(cap > 0, cap, 1.0), np.where(ft > 0, -math.inf, 1.0))
    return out

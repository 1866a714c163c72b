"""The execution plan of a grasp: pregrasp -> grasp -> squeeze servo targets, and :func:`plan_grasp`.

A grasp document gives the pose at which the hand touches its object and the
minimal contact forces that hold it; its plan says how the hand's own
position servos get there and produce a grip:

1. **pregrasp**: every contact a servo moves backed off :data:`BACKOFF` (1 cm)
   along its normal, to first order (the least servo-energy motion,
   :func:`.squeeze.normal_motion`), scaled down until the hand is
   collision-free (no shape deeper in the object than at the grasp, no
   self-collision); the grasp itself when no scale is;
2. **grasp**: the document's ``q``;
3. **squeeze**: the servo targets of :mod:`.squeeze`, planned from the forces
   ``f*`` for the hand's servo gains ``kp`` (:func:`fivehand.hand.actuators.joint_gains`,
   those of the MJCF export) and ``tau_max``. When the check refuses that squeeze, it is
   planned again for fewer contacts (the others free to come off or slide) and checked with
   every contact: first the contacts the first press loads at rest, when it leaves some
   unloaded; then all but the one it puts farthest outside its cone
   (:func:`.squeeze.worst_contact`); at least :data:`MIN_LOADED` contacts; the first that
   passes is kept.

:func:`plan_grasp` also returns the compliant check of that squeeze
(:func:`.prediction.predict_hold`). Angles in rad, ``kp`` in N m/rad, forces
in N, joints in Pinocchio's q order (by joint name in files).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple, cast

import numpy as np

from .._util.errors import InvalidParameter

if TYPE_CHECKING:
    import pinocchio as pin

    from ..document.grasp import Grasp
    from ..hand import Hand
    from ..synthesis.hand_model import SynthesisHand
    from ..synthesis.object_model import ObjectModel
    from .prediction import HoldPrediction
    from .servo_model import ServoContactModel
    from .squeeze import SqueezePress

#: Distance each servo-moved contact backs off along its normal at the pregrasp [m].
BACKOFF = 0.01
#: Scales of the backoff tried, largest first, until the pregrasp is collision-free.
BACKOFF_SCALES = (1.0, 0.7, 0.5, 0.3, 0.15)
#: Contact stiffness (k_n, k_t) [N/m] of the plan's contact springs: a stiff normal spring (the
#: hold test's MuJoCo contacts are stiff) and a softer tangential one; the choice is argued in
#: docs/execution-plan.md.
CONTACT_STIFFNESS = (1.0e5, 1.0e4)
#: Fewest contacts a squeeze is planned for when the first press leaves some unloaded.
MIN_LOADED = 3


@dataclass(frozen=True, eq=False)
class ExecutionPlan:
    """Servo targets that execute a grasp (module doc).

    Attributes:
        pregrasp: Joint targets before closing (25,) [rad].
        grasp: The contact pose, the document's q (25,) [rad].
        squeeze: Servo targets of the squeeze (25,) [rad].
        kp: Servo stiffness assumed per joint (25,) [N m/rad].
        tau_max: Servo torque bound assumed [N m], or None.
        forces: The squeeze forces ``f*`` (m, 3) [N] the targets produce under the weight, one per
            contact of the document, wrist frame.
        contact_stiffness: ``(k_n, k_t)`` [N/m] of the contact springs assumed.
    """

    pregrasp: np.ndarray
    grasp: np.ndarray
    squeeze: np.ndarray
    kp: np.ndarray
    tau_max: float | None
    forces: np.ndarray
    contact_stiffness: tuple[float, float] = CONTACT_STIFFNESS

    def __post_init__(self) -> None:
        n = None
        for name in ("pregrasp", "grasp", "squeeze", "kp"):
            a = np.array(getattr(self, name), dtype=float)
            if a.ndim != 1 or (n is not None and len(a) != n) or not np.all(np.isfinite(a)):
                raise InvalidParameter(
                    f"plan.{name}", a.tolist() if a.size < 40 else a.shape, "one finite value per joint"
                )
            n = len(a)
            object.__setattr__(self, name, a)
        if not np.all(self.kp > 0):
            raise InvalidParameter("plan.kp", self.kp.tolist(), "stiffnesses > 0 N m/rad")
        f = np.array(self.forces, dtype=float)
        if f.ndim != 2 or f.shape[1] != 3 or not np.all(np.isfinite(f)):
            raise InvalidParameter(
                "plan.forces", f.tolist() if f.size < 60 else f.shape, "one finite 3-vector [N] per contact"
            )
        object.__setattr__(self, "forces", f)
        kn, kt = (float(x) for x in self.contact_stiffness)
        if not (np.isfinite(kn) and np.isfinite(kt) and kn > 0 and kt > 0):
            raise InvalidParameter("plan.contact_stiffness", self.contact_stiffness, "(k_n, k_t) > 0 N/m")
        object.__setattr__(self, "contact_stiffness", (kn, kt))
        if self.tau_max is not None:
            t = float(self.tau_max)
            if not (np.isfinite(t) and t > 0):
                raise InvalidParameter("plan.tau_max", self.tau_max, "a torque > 0 N m")
            object.__setattr__(self, "tau_max", t)


@dataclass(frozen=True, eq=False)
class PlannedGrasp:
    """:func:`plan_grasp` 's result.

    Attributes:
        plan: The :class:`ExecutionPlan`.
        prediction: The compliant check of its squeeze (:class:`~.prediction.HoldPrediction`).
        cases: The load cases the squeeze forces were chosen for (() when none could be).
        pregrasp_clearance: Smallest gap [m] between a servo-moved contact's link and the object
            at the pregrasp (0 when the pregrasp is the grasp).
        squeeze_normal_force: Sum of the normal components of ``f*`` [N].
        planned_for: The contacts the squeeze was planned for (m,) bool: all of them unless the
            first plan was refused (module doc).
    """

    plan: ExecutionPlan
    prediction: HoldPrediction
    cases: tuple[str, ...]
    pregrasp_clearance: float
    squeeze_normal_force: float
    planned_for: np.ndarray

    def metrics(self) -> dict[str, float | bool | int]:
        """The grasp-document metrics of the plan.

        The prediction's ``plan_*``, ``plan_contacts`` (how many contacts the squeeze was planned
        for), ``squeeze_normal_force`` [N] and ``pregrasp_clearance`` [m].
        """
        return {
            **self.prediction.metrics(),
            "plan_contacts": int(np.count_nonzero(self.planned_for)),
            "squeeze_normal_force": self.squeeze_normal_force,
            "pregrasp_clearance": self.pregrasp_clearance,
        }


@dataclass(frozen=True, eq=False)
class PlannedSqueeze:
    """The first half of a plan (:func:`plan_squeeze`): the squeeze and its compliant check, no pregrasp yet.

    Attributes:
        q: The contact pose (25,) [rad].
        squeeze: Servo targets of the squeeze (25,) [rad].
        kp: Servo stiffness assumed per joint (25,) [N m/rad].
        forces: ``f*`` (m, 3) [N], wrist frame.
        prediction: The compliant check of the squeeze.
        cases: The load cases the squeeze forces were chosen for.
        servo_model: The grasp's :class:`~.servo_model.ServoContactModel`.
        movable: Which contacts a servo moves (m,).
        planned_for: The contacts the squeeze was planned for (m,) bool (all unless planned again).
    """

    q: np.ndarray
    squeeze: np.ndarray
    kp: np.ndarray
    forces: np.ndarray
    prediction: HoldPrediction
    cases: tuple[str, ...]
    servo_model: ServoContactModel
    movable: np.ndarray
    planned_for: np.ndarray


def plan_grasp(
    grasp: Grasp, synthesis_hand: SynthesisHand | None = None, object_model: ObjectModel | None = None
) -> PlannedGrasp:
    """The execution plan of a grasp document with a hand, q, object, mu and forces (module doc).

    :func:`plan_squeeze`, then :func:`with_pregrasp`.

    Args:
        grasp: A :class:`fivehand.Grasp` (e.g. one ``synthesize`` made).
        synthesis_hand: Its :class:`~fivehand.synthesis.hand_model.SynthesisHand` (built when None).
        object_model: Its :class:`~fivehand.synthesis.object_model.ObjectModel` (built when None).

    Raises:
        InvalidParameter: the grasp lacks a hand, q, an object or mu.
    """
    return with_pregrasp(plan_squeeze(grasp, synthesis_hand), grasp, synthesis_hand, object_model)


def plan_squeeze(
    grasp: Grasp, synthesis_hand: SynthesisHand | None = None, first_failure: bool = False
) -> PlannedSqueeze:
    """The squeeze of a grasp document and its compliant check (steps 3 and the check of the module doc).

    Args:
        grasp: As :func:`plan_grasp`.
        synthesis_hand: As :func:`plan_grasp`.
        first_failure: End the check at the first load case that fails
            (:func:`~.prediction.predict_hold`): enough to reject the grasp.

    Raises:
        InvalidParameter: the grasp lacks a hand, q, an object or mu.
    """
    import pinocchio as pin

    from ..hand.self_collision import PALM_PAD_LINKS
    from ..hand.tables import default_joint_stiffness
    from ..kinematics import hand_jacobian
    from ..synthesis.hand_model import synthesis_hand as make_synthesis_hand
    from .geometry import contact_gaps
    from .prediction import load_cases, predict_hold
    from .servo_model import ServoContactModel, contact_forces
    from .squeeze import gap_motion, squeeze_press

    grasp.require_physical("has no execution plan")
    hand = cast("Hand", grasp.load_hand())  # the grasp has a hand (checked above)
    sh = make_synthesis_hand(grasp.hand) if synthesis_hand is None else synthesis_hand
    mass = cast(float, grasp.mass)  # the document check sets it from the object
    q = np.asarray(grasp.q, dtype=float)
    contacts = grasp.contacts
    # hand_jacobian refuses a contact without a link
    links = cast("tuple[str, ...]", tuple(c.link for c in contacts))
    points = np.array([c.position for c in contacts], dtype=float)
    normals = np.array([c.normal for c in contacts], dtype=float)
    mu = np.array([grasp.mu if c.mu is None else c.mu for c in contacts], dtype=float)
    kp = default_joint_stiffness(hand)  # joint_gains(hand.params)'s kp, cached per hand
    J = hand_jacobian(hand, q, [(link, p) for link, p in zip(links, points, strict=False)], point_frame="wrist")
    model = ServoContactModel(links, points, normals, mu, grasp.analysis_center(), J, kp, CONTACT_STIFFNESS)
    movable = np.array(
        [link not in PALM_PAD_LINKS and bool(np.any(J[3 * k : 3 * k + 3])) for k, link in enumerate(links)]
    )

    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    gaps = contact_gaps(sh, data, links, points)
    gravity = np.zeros(3) if grasp.gravity is None else np.asarray(grasp.gravity, dtype=float)
    weight = np.r_[mass * gravity, np.zeros(3)]
    loads = load_cases(mass, gravity)
    dq_c = gap_motion(model, gaps, movable)
    bounds = (hand.lower - q - dq_c, hand.upper - q - dq_c)

    def planned(keep: np.ndarray) -> _Press:  # the press planned for the contacts keep, checked with all
        sp = squeeze_press(model.subset(keep) if not keep.all() else model, weight, loads, grasp.tau_max, bounds)
        target = np.clip(q + dq_c + sp.dq, hand.lower, hand.upper)
        dq = target - q - dq_c
        return _Press(sp, target, dq, predict_hold(model, dq, loads, grasp.tau_max, first_failure), keep)

    press = planned(np.ones(model.m, dtype=bool))
    if not press.prediction.holds:  # planned again without the contacts it could not load (module doc)
        for keep in _replan_subsets(model, press.squeeze.dq, press.prediction, weight):
            again = planned(keep)
            if again.prediction.holds:
                press = again
                break
    sp, target, dq, prediction, planned_for = press
    forces = next((p.forces for p in prediction.loads if np.array_equal(p.wrench, weight)), None)
    if forces is None:
        forces = contact_forces(model, dq, weight).forces
    return PlannedSqueeze(q, target, kp, forces, prediction, sp.cases, model, movable, planned_for)


class _Press(NamedTuple):
    """One press planned by :func:`plan_squeeze`.

    Attributes:
        squeeze: The QP's answer.
        target: The squeeze's servo targets (25,) [rad].
        dq: Their offset past the contact pose less the gap motion (25,) [rad].
        prediction: Its check, with every contact.
        planned_for: The contacts it was planned for (m,) bool.
    """

    squeeze: SqueezePress
    target: np.ndarray
    dq: np.ndarray
    prediction: HoldPrediction
    planned_for: np.ndarray


def _replan_subsets(
    model: ServoContactModel, press: np.ndarray, prediction: HoldPrediction, weight: np.ndarray
) -> list[np.ndarray]:
    """The contacts (m,) bool to plan the squeeze for again when the first ``press`` (25,) does not hold.

    First the contacts it loads at rest, when it leaves some unloaded; then every contact but the one
    its forces put farthest outside the cone (:func:`.squeeze.worst_contact`). Each keeps at least
    :data:`MIN_LOADED` contacts.
    """
    from .squeeze import worst_contact

    out = []
    rest = prediction["rest"]  # zero forces when the press does not hold at rest
    loaded = np.einsum("ij,ij->i", rest.forces, model.normals) > 0.0
    if MIN_LOADED <= loaded.sum() < model.m:
        out.append(loaded)
    if model.m > MIN_LOADED:
        out.append(np.arange(model.m) != worst_contact(model, press, weight))
    return out


def with_pregrasp(
    squeeze: PlannedSqueeze,
    grasp: Grasp,
    synthesis_hand: SynthesisHand | None = None,
    object_model: ObjectModel | None = None,
    geometry_data: pin.GeometryData | None = None,
) -> PlannedGrasp:
    """The whole plan: ``squeeze`` (:func:`plan_squeeze` of ``grasp``) and its pregrasp (step 1 of the module doc).

    ``geometry_data``: the hand's collision ``pinocchio.GeometryData`` to reuse (made when None).

    Raises:
        InvalidParameter: ``geometry_data`` is not a ``pinocchio.GeometryData`` of the hand's
            collision model (its geometries and collision pairs).
    """
    import pinocchio as pin

    from ..synthesis.hand_model import synthesis_hand as make_synthesis_hand
    from ..synthesis.object_model import object_model as make_object_model
    from .geometry import pregrasp_state
    from .squeeze import normal_motion

    sh = make_synthesis_hand(grasp.hand) if synthesis_hand is None else synthesis_hand
    collision = sh.hand.collision_model
    if geometry_data is not None and not (
        isinstance(geometry_data, pin.GeometryData)
        and len(geometry_data.oMg) == collision.ngeoms
        and len(geometry_data.collisionRequests) == len(collision.collisionPairs)
    ):
        raise InvalidParameter(
            "geometry_data",
            type(geometry_data).__name__,
            f"a pinocchio.GeometryData of the hand's collision model ({collision.ngeoms} geometries, "
            f"{len(collision.collisionPairs)} pairs)",
        )
    # plan_squeeze checked that the grasp has an object
    om = make_object_model(dict(cast(Mapping[str, Any], grasp.object))) if object_model is None else object_model
    model, movable, q = squeeze.servo_model, squeeze.movable, squeeze.q
    back = normal_motion(model, np.full(model.m, -BACKOFF), movable)
    pre, clearance = pregrasp_state(sh, om, grasp.pose, q, back, movable, model.links, BACKOFF_SCALES, geometry_data)
    plan = ExecutionPlan(pre, q.copy(), squeeze.squeeze, squeeze.kp, grasp.tau_max, squeeze.forces, CONTACT_STIFFNESS)
    normal_force = float(np.einsum("ij,ij->", squeeze.forces, model.normals))
    return PlannedGrasp(plan, squeeze.prediction, squeeze.cases, clearance, normal_force, squeeze.planned_for)

"""Verify a candidate grasp from scratch: geometry, limits, force closure, forces, torques.

:func:`verify_grasp` trusts nothing about how ``(q, object_pose)`` was found.
In order (the first failure is the rejection reason, a key of :data:`REASONS`):

1. ``joint_limits``: q within the limits (1e-9 rad);
2. ``self_collision``: no registered self-collision pair of the hand collides
   (``pinocchio.computeCollisions`` on the hand's own geometry);
3. ``penetration``: no contact shape penetrates the object's real surface by
   more than :data:`CONTACT_TOL` (:mod:`.distances`: the depth of each shape,
   a core swept by a ball, exact below its radius; also for a non-convex mesh);
4. contacts: every shape within :data:`CONTACT_TOL` of the object touches it
   at its closest-point pair with the object (:mod:`.distances`): the point on
   the object's real surface, pushing along the pair's direction (the face
   normal on a face; inside the object's normal cone at an edge, rim, corner or
   apex). A palm box touching a flat face with one of its faces gives the
   corners of the contact patch (:func:`_palm_patch`: object surface samples
   over that face, within the tolerance of its plane, whose normal faces it
   within :data:`PATCH_ANGLE`), each along the object's normal there, so that a
   face-to-palm contact resists torques. Contacts of one
   finger closer than :data:`MERGE` are merged (a capsule's end and the pad or
   the next capsule meet at the same point). Of more than :data:`MAX_CONTACTS`
   touching points a farthest-point subset carries the load (the others
   touch without pushing); ``too_few_contacts`` below 2;
5. ``not_force_closure``: Ferrari-Canny test (pcwf contacts, 8-edge pyramids,
   torque reference the object's COM, torque length its max radius, wrist
   frame), and ε L1;
6. ``force_infeasible``: the minimal total normal force holding the object's
   weight m g against ``gravity`` with ``|Jᵀ f| <= τ_max`` (QP with the contact
   Jacobian). With ``worst_axis`` the same for gravity along ±x, ±y, ±z.

Metrics (:attr:`Verification.metrics`): ``epsilon``, ``force_closure``,
``total_normal_force`` [N], ``equilibrium_residual`` [N], ``max_gap`` [m],
``max_penetration`` [m], ``max_torque_ratio``, ``n_contacts``, ``weight`` [N],
and with ``worst_axis`` ``worst_axis_total_normal_force`` [N] (over the
directions that are feasible) and ``worst_axis_infeasible`` (their count).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from ..document.grasp import GraspContact
from ..grasp import (
    Contact,
    GraspForceResult,
    build_grasp_force_qp,
    epsilon_l1,
    force_closure,
    primitive_wrenches,
    solve_grasp_force_qp,
)
from ..kinematics import hand_jacobian
from ..objects.base import SurfaceSamples
from .distances import ShapeDistance, near_distances
from .hand_model import ContactShape, SynthesisHand
from .object_model import ObjectModel

#: Largest gap and largest penetration [m] of a contact.
CONTACT_TOL = 1e-3
#: Contacts of one finger closer than this [m] are one contact.
MERGE = 0.004
#: At most this many contacts are loaded (a farthest-point subset of the touching
#: points; force closure of a subset implies it of the whole set).
MAX_CONTACTS = 8
#: Points whose farthest-point distances differ by less than this [m] are tied (two pads touching
#: the same point): the first in link order is picked, so rounding does not decide.
TIE = 1e-9
#: A palm patch holds object surface samples whose outward normal faces the palm face
#: within this angle [rad] (:func:`_palm_patch`).
PATCH_ANGLE = math.radians(1.0)
#: Friction-pyramid edges.
FRICTION_EDGES = 8
#: Contact model of every contact (hard finger with Coulomb friction).
CONTACT_MODEL = "pcwf"

REASONS: tuple[str, ...] = (
    "joint_limits",
    "self_collision",
    "penetration",
    "too_few_contacts",
    "not_force_closure",
    "force_infeasible",
)

#: Link preference when merging contacts (most distal first).
_RANK = ("_tip", "_distal", "_middle", "_proximal", "_knuckle", "_metacarpal")


@dataclass(frozen=True, eq=False)
class Verification:
    """Outcome of :func:`verify_grasp`.

    Attributes:
        ok: True when every check passed.
        reason: The failed check (a key of :data:`REASONS`), "" when ok.
        kind: ``"precision"`` (all contacts on ``{f}_tip`` pads) or ``"power"``; None before contacts.
        contacts: The contacts with their forces at the minimal-force solution (wrist frame).
        metrics: See the module doc.
    """

    ok: bool
    reason: str
    kind: str | None = None
    contacts: tuple[GraspContact, ...] = ()
    metrics: dict = field(default_factory=dict)


def _link_rank(link: str) -> int:
    for k, suffix in enumerate(_RANK):
        if link.endswith(suffix):
            return k
    return len(_RANK)


def _palm_patch(
    box: ContactShape, M: pin.SE3, T: np.ndarray, samples: SurfaceSamples, touch: ShapeDistance
) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """(point, inward normal, gap) of the corners of the object's contact patch on a palm box face.

    The box is ``box`` posed at ``M`` (wrist frame); [] when there is no patch (then its
    closest-point pair ``touch`` is its contact).

    The touching face is the box face whose outward normal is the pair's normal (within
    :data:`PATCH_ANGLE`; [] when the box touches with an edge or a corner). The patch is
    the object's surface samples over that face, within :data:`CONTACT_TOL` of its plane,
    whose outward normal faces it within :data:`PATCH_ANGLE`: a flat face (box, prism or
    pyramid face, cylinder cap, a mesh's flat part) parallel to the box's. A curved surface
    (sphere, cylinder side, a tessellated curve, whose facets are tilted by degrees) rarely
    has 3 samples that close and then touches at its closest-point pair, along the box's
    normal. Its extreme points along the face's two axes are the contacts, each pushing
    along minus the object's outward normal there (a face normal: the samples lie inside
    faces). Every palm shape of kind ``"box"`` gets its own patch; another kind touches
    at its pair alone.
    """
    if box.kind != "box":
        return []
    Rp, cp = M.rotation, M.translation
    u = Rp.T @ touch.normal  # the push direction: the touching face's outward normal, box frame
    k = int(np.argmax(np.abs(u)))
    cos_patch = math.cos(PATCH_ANGLE)
    if abs(u[k]) < cos_patch:
        return []
    sign = math.copysign(1.0, u[k])
    R, t = T[:3, :3], T[:3, 3]
    P = (samples.points @ R.T + t - cp) @ Rp  # box frame
    N = samples.normals @ R.T @ Rp
    h = np.asarray(box.half_sides, dtype=float)
    gap = sign * P[:, k] - h[k]
    axes = [j for j in range(3) if j != k]
    near = (np.abs(gap) <= CONTACT_TOL) & (-sign * N[:, k] >= cos_patch)
    for j in axes:
        near &= np.abs(P[:, j]) <= h[j]
    idx = np.flatnonzero(near)
    if len(idx) < 3:
        return []
    corners = sorted({int(idx[f(P[idx, j])]) for j in axes for f in (np.argmin, np.argmax)})
    return [(cp + Rp @ P[i], -(Rp @ N[i]), max(float(gap[i]), 0.0)) for i in corners]


def collect_contacts(
    sh: SynthesisHand,
    data: pin.Data,
    T: np.ndarray,
    distances: Sequence[ShapeDistance | None],
    samples: SurfaceSamples,
) -> list[tuple[str, np.ndarray, np.ndarray, float]]:
    """(link, point, inward normal, gap) of every touching shape, merged per finger (see the module doc).

    ``distances``: each shape's (:func:`.distances.near_distances`; None: not touching).
    """
    raw = []
    for s, d in zip(sh.shapes, distances, strict=False):
        if d is None or d.distance > CONTACT_TOL:
            continue
        points = _palm_patch(s, sh.shape_transform(data, s), T, samples, d) if s.kind == "box" else []
        if not points:
            points = [(d.point_object, d.normal, max(d.distance, 0.0))]
        raw += [(s, p, n, g) for p, n, g in points]
    raw.sort(key=lambda c: _link_rank(c[0].link))
    kept: list[tuple[ContactShape, np.ndarray, np.ndarray, float]] = []
    for s, p, n, g in raw:
        if s.finger is not None and any(k[0].finger == s.finger and np.linalg.norm(k[1] - p) < MERGE for k in kept):
            continue
        kept.append((s, p, n, g))
    if len(kept) > MAX_CONTACTS:  # farthest-point subset, deterministic
        P = np.array([k[1] for k in kept])
        pick = [0]
        dmin = np.linalg.norm(P - P[0], axis=1)
        while len(pick) < MAX_CONTACTS:  # ties (within TIE) go to the first in link order, in any frame
            j = int(np.flatnonzero(dmin >= dmin.max() - TIE)[0])
            pick.append(j)
            dmin = np.minimum(dmin, np.linalg.norm(P - P[j], axis=1))
        kept = [kept[j] for j in sorted(pick)]
    return [(s.link, p, n, g) for s, p, n, g in kept]


def verify_grasp(
    sh: SynthesisHand,
    om: ObjectModel,
    q: np.ndarray,
    object_pose: np.ndarray,
    mu: float,
    gravity: npt.ArrayLike,
    tau_max: float,
    samples: SurfaceSamples,
    worst_axis: bool = False,
    data: pin.Data | None = None,
    geometry_data: pin.GeometryData | None = None,
    epsilon: bool = True,
) -> Verification:
    """Check a grasp from scratch (see module doc). ``samples``: object surface samples (object frame).

    With ``epsilon`` False the metrics leave out ``epsilon`` (a score, not a check: a caller with
    checks of its own to run first adds it with :func:`contact_epsilon`).
    """
    hand = sh.hand
    model = hand.model
    data = model.createData() if data is None else data
    q = np.asarray(q, dtype=float)
    if np.any(q < hand.model.lowerPositionLimit - 1e-9) or np.any(q > hand.model.upperPositionLimit + 1e-9):
        return Verification(False, "joint_limits")
    gdata = pin.GeometryData(hand.collision_model) if geometry_data is None else geometry_data
    if pin.computeCollisions(model, data, hand.collision_model, gdata, q, True):
        return Verification(False, "self_collision")
    T = np.asarray(object_pose, dtype=float)
    distances = near_distances(sh, data, om, T, CONTACT_TOL)  # None: farther than CONTACT_TOL
    depth = max(0.0, -min((d.distance for d in distances if d is not None), default=np.inf))
    if depth > CONTACT_TOL:
        return Verification(False, "penetration", metrics={"max_penetration": depth})
    found = collect_contacts(sh, data, T, distances, samples)
    kind = "precision" if found and all(link.endswith("_tip") for link, *_ in found) else "power"
    if len(found) < 2:
        return Verification(False, "too_few_contacts", kind)
    com = T[:3, :3] @ om.com + T[:3, 3]
    contacts = [Contact(p, n, mu, CONTACT_MODEL) for _, p, n, _ in found]
    fc = force_closure(contacts, FRICTION_EDGES, com, om.max_radius)
    if not fc.is_force_closure:
        return Verification(False, "not_force_closure", kind)
    J = hand_jacobian(hand, q, [(link, p) for link, p, _, _ in found], point_frame="wrist")
    g = np.asarray(gravity, dtype=float)
    weight_wrench = np.r_[om.mass * g, np.zeros(3)]

    def hold(wrench: np.ndarray) -> GraspForceResult:
        """The least normal forces that hold the object against ``wrench``, the same bits in every process."""
        qp = build_grasp_force_qp(
            contacts, wrench, friction_edges=FRICTION_EDGES, center=com, objective="normal", jacobian=J, tau_max=tau_max
        )
        return solve_grasp_force_qp(qp, repeatable=True)

    res = hold(weight_wrench)
    if not res.solved:
        return Verification(False, "force_infeasible", kind)
    tau = J.T @ res.x
    metrics = {
        **({"epsilon": _epsilon(contacts, com, om.max_radius)} if epsilon else {}),
        "force_closure": 1.0,
        "total_normal_force": float(res.total_normal_force),
        "equilibrium_residual": float(res.equilibrium_residual),
        "max_gap": float(max(c[3] for c in found)),
        "max_penetration": float(depth),
        "max_torque_ratio": float(np.max(np.abs(tau)) / tau_max),
        "n_contacts": float(len(found)),
        "weight": float(om.mass * np.linalg.norm(g)),
    }
    if worst_axis:
        magnitude = float(np.linalg.norm(g))
        worst, bad = 0.0, 0
        for axis in range(3):
            for sign in (1.0, -1.0):
                w = np.zeros(6)
                w[axis] = sign * om.mass * magnitude
                r = hold(w)
                if r.solved:
                    worst = max(worst, float(r.total_normal_force))
                else:
                    bad += 1
        metrics["worst_axis_total_normal_force"] = worst
        metrics["worst_axis_infeasible"] = float(bad)
    grasp_contacts = tuple(
        GraspContact(link, np.array(p), np.array(n), np.array(f))
        for (link, p, n, _), f in zip(found, res.forces, strict=False)
    )
    return Verification(True, "", kind, grasp_contacts, metrics)


def contact_epsilon(contacts: Sequence[GraspContact], mu: float, com: np.ndarray, max_radius: float) -> float:
    """The ``epsilon`` metric of :func:`verify_grasp` for its verified ``contacts`` (mu, COM (3,) [m], radius [m])."""
    return _epsilon([Contact(c.position, c.normal, mu, CONTACT_MODEL) for c in contacts], com, max_radius)


def _epsilon(contacts: Sequence[Contact], com: np.ndarray, max_radius: float) -> float:
    """ε L1 of point contacts (step 5 of the module doc)."""
    return float(epsilon_l1(primitive_wrenches(contacts, FRICTION_EDGES, com, max_radius)))

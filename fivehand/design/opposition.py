"""Thumb opposition: opposition workspaces and a Kapandji-style opposition score.

**Opposition workspace** of a finger: the volume [cm^3] of the intersection of
the convex hull of the thumb-tip cloud with the convex hull of that
fingertip's cloud (the hulls :func:`fivehand.kinematics.compute_workspace`
builds). It is where the two tips can both be, the room a pinch has. The
intersection of two convex polytopes is the polytope of both facet sets;
:func:`hull_intersection_volume` finds a point deep inside it (the Chebyshev
centre, a linear programme), intersects the half-spaces around it (Qhull) and
takes the hull volume. The hull of a cloud contains the reachable set, so this
is an upper bound on the intersection of the reachable sets themselves.

**Kapandji score.** Kapandji's clinical opposition test (Kapandji 1986, Ann.
Chir. Main 5(1):67-73) scores where the thumb tip can touch the same hand: 1
and 2 the radial side of the index finger's second and third phalanges
(counted from the proximal one: the middle and distal phalanges), 3 to 6 the
tips of the index, middle, ring and little fingers, 7, 8 and 9 the DIP, PIP
and proximal creases of the little finger, 10 the distal palmar crease.
:func:`kapandji_targets` places the ten targets on the hand's own segments
(capsules of its collision model; table in ``docs/design-study.md``), and
:func:`kapandji_score` counts those the thumb reaches **with pad contact**:

* the thumb's pad sphere (centre ``thumb_tip``, radius r_t) touches the
  target from outside: for a surface target (point p, outward normal n) the
  pad centre is at p + r_t n; for a fingertip target the two pad spheres
  touch (centres r_t + r_f apart) within :data:`PAD_CONE` of the finger
  pad's palmar direction;
* the contact lies on the thumb's pulp: within :data:`PAD_CONE` of the
  direction the thumb's IP flexion moves its tip (the palmar side of the pad);
* every joint is within its limits. The finger that carries the target may
  move over its whole range to meet the thumb, as it does in the clinical
  test; the other fingers stay straight (q = 0).

Reach is found by bounded least squares (scipy) from several seeded starts
and accepted at :data:`REACH_TOL`; each reached target keeps its
configuration, which :meth:`KapandjiResult.residual` re-checks by forward
kinematics. Self-collision on the way is not checked (a kinematic reach test).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin
from scipy.optimize import least_squares, linprog
from scipy.spatial import ConvexHull, HalfspaceIntersection, QhullError

from .._util.errors import FivehandError
from .._util.linalg import skew
from ..hand.names import FINGERS, ROOT_LINK
from ..kinematics.finger_chain import hand_chains

if TYPE_CHECKING:
    from ..hand import Hand
    from ..kinematics import Workspace

M3_TO_CM3 = 1e6
#: Half-angle [rad] of the pad cones (thumb pulp and fingertip pulp): 60 degrees.
PAD_CONE = np.deg2rad(60.0)
#: A target counts as reached when the pad centre is this close to where it must be [m].
REACH_TOL = 0.5e-3
#: Angle slack [rad] on the pad cones at acceptance.
CONE_TOL = np.deg2rad(0.5)
#: Starts of the least-squares search per target (the first is the middle of the joint ranges).
STARTS = 10
#: An intersection whose inscribed ball is thinner than this [m] counts as empty (its
#: volume is then below ~1e-7 m^3 for hand-sized hulls).
EMPTY_RADIUS = 1e-6
#: Length that turns a cone violation (a cosine) into a residual comparable with distances, as a
#: fraction of HL (so that similar hands pose similar problems).
_CONE_SCALE = 0.25


class OppositionError(FivehandError):
    """A hand whose geometry lacks what the opposition measures need (e.g. no capsule on a target link)."""


# -- opposition workspace -------------------------------------------------------------------------------------


def hull_intersection_volume(a: ConvexHull, b: ConvexHull) -> float:
    """Volume [m^3] of the intersection of two 3-D convex hulls (0.0 when they do not overlap).

    Qhull's facet equations are ``n . x + d <= 0`` inside with unit ``n``; the
    intersection is all of them at once. Its Chebyshev ball (largest inscribed)
    gives an interior point; a ball thinner than :data:`EMPTY_RADIUS` means an
    empty or flat intersection.
    """
    H = np.vstack([a.equations, b.equations])
    A, d = H[:, :3], H[:, 3]
    res = linprog(
        c=[0.0, 0.0, 0.0, -1.0],
        A_ub=np.hstack([A, np.linalg.norm(A, axis=1)[:, None]]),
        b_ub=-d,
        bounds=[(None, None)] * 3 + [(0.0, None)],
        method="highs",
    )
    if res.status == 2:  # infeasible: no point is inside both
        return 0.0
    if res.status != 0:
        raise OppositionError(f"the hull-intersection LP failed: {res.message}")
    if res.x[3] < EMPTY_RADIUS:
        return 0.0
    try:
        hs = HalfspaceIntersection(H, np.asarray(res.x[:3]))
        return float(ConvexHull(hs.intersections).volume)
    except QhullError as exc:  # pragma: no cover - an interior point deeper than 1 um makes this rare
        raise OppositionError(f"the hull intersection failed in Qhull: {exc}") from None


def opposition_volumes(workspace: Workspace) -> dict[str, float]:
    """``{finger: cm^3}``: thumb-tip hull ∩ fingertip hull, for index, middle, ring, little.

    ``workspace`` is a :class:`fivehand.kinematics.workspace.Workspace`.
    """
    thumb = workspace.hulls["thumb"]
    return {f: hull_intersection_volume(thumb, workspace.hulls[f]) * M3_TO_CM3 for f in FINGERS if f != "thumb"}


# -- Kapandji targets -----------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class KapandjiTarget:
    """One of the ten targets, fixed on a link.

    Attributes:
        stage: 1 to 10.
        name: What it is on the hand, e.g. ``"little finger, PIP crease"``.
        link: The link it sits on.
        joint: Pinocchio id of the joint that carries that link (0: the wrist).
        point: shape (3,) [m] in that joint's frame: the surface point, or for a
            fingertip the centre of its pad sphere.
        normal: shape (3,), unit, in that joint's frame: the outward surface
            normal, or for a fingertip the pad's palmar direction.
        radius: 0 for a surface point; the pad radius [m] for a fingertip.
        finger: The finger that carries the target and may flex to meet the thumb (None: the palm).
    """

    stage: int
    name: str
    link: str
    joint: int
    point: np.ndarray
    normal: np.ndarray
    radius: float = 0.0
    finger: str | None = None


@dataclass(frozen=True, eq=False)
class _Capsule:
    """A link's capsule in its parent joint's frame: ends (proximal, distal) [m] and radius [m]."""

    link: str
    joint: int
    start: np.ndarray
    end: np.ndarray
    radius: float

    def at(self, s: float) -> np.ndarray:
        return self.start + s * (self.end - self.start)


def _geometry(hand: Hand, link: str) -> list[pin.GeometryObject]:
    objs = [g for g in hand.collision_model.geometryObjects if g.name.rsplit("_", 1)[0] == link]
    if not objs:
        raise OppositionError(f"link {link!r} has no collision geometry")
    return objs


def _capsule(hand: Hand, link: str) -> _Capsule:
    import coal

    cyl = [g for g in _geometry(hand, link) if isinstance(g.geometry, coal.Cylinder)]
    if len(cyl) != 1:
        raise OppositionError(f"link {link!r} has {len(cyl)} cylinders, not the one segment capsule")
    g = cyl[0]
    c, axis, h = g.placement.translation, g.placement.rotation[:, 2], float(g.geometry.halfLength)
    a, b = c - h * axis, c + h * axis
    start, end = (a, b) if np.linalg.norm(a) <= np.linalg.norm(b) else (b, a)  # the joint sits at the origin
    return _Capsule(link, int(g.parentJoint), start.copy(), end.copy(), float(g.geometry.radius))


def _joint_axes(hand: Hand) -> dict[int, np.ndarray]:
    """``{joint id: unit axis in its own frame}`` for every finger joint."""
    out = {}
    for f, chain in hand_chains(hand).items():
        for jid, joint in zip(hand.finger_joint_ids[f], chain.joints, strict=False):
            e = np.zeros(3)
            e[joint.axis] = joint.sign
            out[int(jid)] = e
    return out


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        raise OppositionError("a degenerate direction (zero length) in the hand geometry")
    return v / n


def _volar(axes: dict[int, np.ndarray], joint: int, point: np.ndarray) -> np.ndarray:
    """Palmar direction at ``point`` (joint frame): where positive flexion of ``joint`` moves it."""
    return _unit(np.cross(axes[joint], point))


def _pad(hand: Hand, finger: str) -> tuple[int, np.ndarray, float]:
    """``(joint, centre in its frame, radius)`` of ``finger`` 's pad sphere (the ``{finger}_tip`` link)."""
    import coal

    frame = hand.model.frames[hand.tip_frame_ids[finger]]
    spheres = [g for g in _geometry(hand, f"{finger}_tip") if isinstance(g.geometry, coal.Sphere)]
    if len(spheres) != 1:
        raise OppositionError(f"{finger}_tip has {len(spheres)} pad spheres, not one")
    return int(frame.parentJoint), frame.placement.translation.copy(), float(spheres[0].geometry.radius)


def kapandji_targets(hand: Hand) -> tuple[KapandjiTarget, ...]:
    """The ten Kapandji targets of ``hand`` (a :class:`fivehand.Hand`), stage 1 first.

    Directions that depend on the pose (the radial side) are taken at the
    neutral pose, q = 0, where the test is made.
    """
    axes = _joint_axes(hand)
    model, data = hand.model, hand.model.createData()
    pin.forwardKinematics(model, data, hand.q_neutral())
    radial_w = np.array([0.0, float(hand.params.mirror), 0.0])  # toward the thumb
    targets = []

    def radial_side(stage: int, link: str, name: str) -> KapandjiTarget:
        cap = _capsule(hand, link)
        u = _unit(cap.end - cap.start)
        r = data.oMi[cap.joint].rotation.T @ radial_w
        r = _unit(r - (r @ u) * u)
        return KapandjiTarget(stage, name, link, cap.joint, cap.at(0.5) + cap.radius * r, r, finger="index")

    def crease(stage: int, link: str, s: float, name: str) -> KapandjiTarget:
        cap = _capsule(hand, link)
        v = _volar(axes, cap.joint, cap.end)
        return KapandjiTarget(stage, name, link, cap.joint, cap.at(s) + cap.radius * v, v, finger="little")

    targets.append(radial_side(1, "index_middle", "index finger, middle phalanx, radial side"))
    targets.append(radial_side(2, "index_distal", "index finger, distal phalanx, radial side"))
    for stage, f in zip((3, 4, 5, 6), ("index", "middle", "ring", "little"), strict=False):
        joint, centre, radius = _pad(hand, f)
        targets.append(
            KapandjiTarget(
                stage, f"{f} fingertip (pad)", f"{f}_tip", joint, centre, _volar(axes, joint, centre), radius, f
            )
        )
    targets.append(crease(7, "little_middle", 1.0, "little finger, DIP crease"))
    targets.append(crease(8, "little_proximal", 1.0, "little finger, PIP crease"))
    targets.append(crease(9, "little_proximal", 0.25, "little finger, proximal crease"))
    targets.append(_palm_target(hand, data))
    return tuple(targets)


def _palm_target(hand: Hand, data: pin.Data) -> KapandjiTarget:
    """Stage 10: the palm's palmar face, under the little metacarpal 3/4 of the way to its MCP."""
    import coal

    boxes = [g for g in _geometry(hand, ROOT_LINK) if isinstance(g.geometry, coal.Box)]
    if len(boxes) != 1:
        raise OppositionError(f"the palm ({ROOT_LINK}) has {len(boxes)} boxes, not one")
    box = boxes[0]
    M = pin.SE3(box.placement)  # on the wrist (joint 0): wrist frame
    half = np.asarray(box.geometry.halfSide, dtype=float)
    meta = _capsule(hand, "little_metacarpal")
    p_w = data.oMi[meta.joint].act(meta.at(0.75))
    k = int(np.argmax(np.abs(M.rotation[2])))  # the box axis along the wrist z (the palm's thickness)
    sign = -np.sign(M.rotation[2, k])  # toward -z: the palm side
    p_b = np.clip(M.actInv(p_w), -half, half)
    p_b[k] = sign * half[k]
    n = np.zeros(3)
    n[k] = sign
    return KapandjiTarget(
        10, "distal palmar crease (palm, under the little metacarpal)", ROOT_LINK, 0, M.act(p_b), M.rotation @ n
    )


# -- Kapandji score -------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class KapandjiResult:
    """What :func:`kapandji_score` found.

    Attributes:
        targets: The ten targets.
        reached: Per target, whether the thumb reaches it with pad contact.
        configurations: Per target, the q (25,) [rad] reaching it, or None.
        errors: shape (10,) [m], the smallest pad-centre error found per target.
    """

    targets: tuple[KapandjiTarget, ...]
    reached: tuple[bool, ...]
    configurations: tuple[np.ndarray | None, ...]
    errors: np.ndarray

    @property
    def score(self) -> int:
        """How many of the ten targets are reached (0 to 10)."""
        return int(sum(self.reached))

    @property
    def stage(self) -> int:
        """Kapandji's stage: the largest k such that targets 1..k are all reached."""
        k = 0
        while k < len(self.reached) and self.reached[k]:
            k += 1
        return k

    @property
    def pattern(self) -> str:
        """The targets as ten characters, stage 1 first, ``+`` reached and ``-`` not: ``"++++++----"``.

        Not digits, so that a table reader keeps it a string.
        """
        return "".join("+" if r else "-" for r in self.reached)

    def residual(self, hand: Hand) -> float:
        """Recheck every reached target by forward kinematics: the largest error over them.

        The error is the pad-centre error [m] or the cone excess (times :data:`_CONE_SCALE` HL);
        0.0 when none is reached.
        """
        worst = 0.0
        problem = _Problem(hand)
        for t, q in zip(self.targets, self.configurations, strict=False):
            if q is not None:
                err, cone = problem.measure(t, q)
                worst = max(worst, err, problem.cone_scale * max(0.0, cone))
        return worst


class _Problem:
    """The thumb pad against one target, as bounded least squares over the joints that move.

    Residuals (all in metres): the pad-centre error (3 for a surface target, 1
    for a fingertip), and each pad cone's violation ``max(0, cos(cone) -
    cos(angle))`` times :data:`_CONE_SCALE` HL; their Jacobians are analytic
    (Pinocchio's joint Jacobians, points and directions carried by joints).
    """

    def __init__(self, hand: Hand) -> None:
        self.hand = hand
        self.model = hand.model
        self.data = hand.model.createData()
        self.axes = _joint_axes(hand)
        self.thumb_joint, self.thumb_centre, self.thumb_radius = _pad(hand, "thumb")
        self.pulp = _volar(self.axes, self.thumb_joint, self.thumb_centre)
        self.cos_cone = float(np.cos(PAD_CONE))
        self.cone_scale = _CONE_SCALE * hand.params.hl

    def variables(self, target: KapandjiTarget) -> list[int]:
        idx = list(self.hand.finger_q_indices("thumb"))
        if target.finger is not None:
            idx += list(self.hand.finger_q_indices(target.finger))
        return idx

    def _place(self, target: KapandjiTarget, q: np.ndarray, jacobians: bool = False) -> tuple[np.ndarray, ...]:
        """Thumb pad centre c, thumb pulp u, target point o and normal n in the wrist frame.

        With ``jacobians`` also their Jacobians over all of q, (3, nv) each.
        """
        model, data = self.model, self.data
        if jacobians:
            pin.computeJointJacobians(model, data, q)  # also the forward kinematics
        else:
            pin.forwardKinematics(model, data, q)
        Mt, Mo = data.oMi[self.thumb_joint], data.oMi[target.joint]
        c, u = Mt.act(self.thumb_centre), Mt.rotation @ self.pulp
        o, n = Mo.act(target.point), Mo.rotation @ target.normal
        if not jacobians:
            return c, u, o, n
        Jt = pin.getJointJacobian(model, data, self.thumb_joint, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        Jo = pin.getJointJacobian(model, data, target.joint, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        Jc = Jt[:3] - skew(c - Mt.translation) @ Jt[3:]
        Ju = -skew(u) @ Jt[3:]
        Jp = Jo[:3] - skew(o - Mo.translation) @ Jo[3:]
        Jn = -skew(n) @ Jo[3:]
        return c, u, o, n, Jc, Ju, Jp, Jn

    def residuals(self, target: KapandjiTarget, q: np.ndarray, idx: list[int]) -> tuple[np.ndarray, np.ndarray]:
        """Residuals (m,) and their Jacobian (m, len(idx)) at ``q``."""
        c, u, o, n, Jc, Ju, Jp, Jn = self._place(target, q, jacobians=True)
        k = self.cone_scale
        if target.radius == 0.0:  # surface point: the pad centre at o + r_t n, the pulp facing -n
            e = c - (o + self.thumb_radius * n)
            Je = Jc - Jp - self.thumb_radius * Jn
            g = self.cos_cone + float(n @ u)
            Jg = u @ Jn + n @ Ju
            r = np.concatenate([e, [k * max(0.0, g)]])
            J = np.vstack([Je, (k * Jg if g > 0 else 0.0 * Jg)[None]])
            return r, J[:, idx]
        v = c - o
        dist = float(np.linalg.norm(v))
        d = v / max(dist, 1e-12)
        Jv = Jc - Jp
        Jd = (np.eye(3) - np.outer(d, d)) @ Jv / max(dist, 1e-12)
        g1 = self.cos_cone - float(d @ n)  # the finger's pad faces the thumb
        g2 = self.cos_cone + float(d @ u)  # the thumb's pulp faces the finger
        J1 = -(n @ Jd + d @ Jn)
        J2 = u @ Jd + d @ Ju
        r = np.array([dist - (target.radius + self.thumb_radius), k * max(0.0, g1), k * max(0.0, g2)])
        J = np.vstack([d @ Jv, k * J1 if g1 > 0 else 0.0 * J1, k * J2 if g2 > 0 else 0.0 * J2])
        return r, J[:, idx]

    def measure(self, target: KapandjiTarget, q: np.ndarray) -> tuple[float, float]:
        """``(pad-centre error [m], largest cone excess cos(cone) - cos(angle))`` at ``q`` (<= 0: inside)."""
        c, u, o, n = self._place(target, q)
        if target.radius == 0.0:
            return float(np.linalg.norm(c - (o + self.thumb_radius * n))), self.cos_cone + float(n @ u)
        v = c - o
        d = v / np.linalg.norm(v)
        err = abs(float(np.linalg.norm(v)) - (target.radius + self.thumb_radius))
        return err, max(self.cos_cone - float(d @ n), self.cos_cone + float(d @ u))

    def solve(self, target: KapandjiTarget) -> tuple[np.ndarray | None, float]:
        """A configuration reaching ``target`` (or None) and the smallest pad-centre error found [m]."""
        idx = self.variables(target)
        lo, hi = self.hand.lower[idx], self.hand.upper[idx]
        rng = np.random.default_rng([20260, target.stage])
        q = self.hand.q_neutral()
        best = np.inf
        cone_ok = np.cos(PAD_CONE) - np.cos(PAD_CONE + CONE_TOL)
        cache: dict = {}

        def evaluate(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            key = x.tobytes()
            if key not in cache:
                cache.clear()
                q[idx] = x
                cache[key] = self.residuals(target, q, idx)
            return cache[key]

        for k in range(STARTS):
            x0 = 0.5 * (lo + hi) if k == 0 else rng.uniform(lo, hi)
            sol = least_squares(
                lambda x: evaluate(x)[0],
                x0,
                jac=lambda x: evaluate(x)[1],
                bounds=(lo, hi),
                method="trf",
                xtol=1e-10,
                ftol=1e-12,
                gtol=1e-10,
                max_nfev=100,
            )
            q[idx] = np.clip(sol.x, lo, hi)
            err, cone = self.measure(target, q)
            best = min(best, err)
            if err <= REACH_TOL and cone <= cone_ok:
                return q.copy(), err
        return None, float(best)


def kapandji_score(hand: Hand) -> KapandjiResult:
    """Which of the ten Kapandji targets the thumb of ``hand`` reaches with pad contact (module doc)."""
    targets = kapandji_targets(hand)
    problem = _Problem(hand)
    found = [problem.solve(t) for t in targets]
    return KapandjiResult(
        targets, tuple(q is not None for q, _ in found), tuple(q for q, _ in found), np.array([e for _, e in found])
    )

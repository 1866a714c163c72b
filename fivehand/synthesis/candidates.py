"""Candidate grasps: an object pose in the wrist frame and a hand configuration.

Two generators, each drawing every random choice from the ``rng`` it is given
(so a job's seed fixes its candidates):

* :func:`precision_candidate`: the thumb and 2-4 neighbouring fingers touch
  the object with their fingertip pads. The object is placed so that it spans
  a sampled thumb tip and a point opposite it from the fingertip clouds (its width
  along their line plus the pad radii equals their distance): the midpoint of a
  sampled pair of tips of the first two fingers, so that the thumb opposes both
  (a grasp type's: a tip of its middle finger). An untyped candidate's object is
  turned so that a face of its convex hull, drawn by area, faces the thumb
  (a pinch across two flat faces, the way a box is picked up), spun at random about
  the thumb's line; of the pairs of tips that fit that face's width, only those are drawn
  where the thumb's sample and both fingertips point along their line into the object (the
  test the pads' placement below applies to the faces they touch). A cylinder is turned instead
  with its axis across the thumb's line, along the spread of the two fingertips, so that the thumb
  and the fingers meet its side at the two ends of a diameter (a pen held between the thumb and
  two fingers). When it has no flat face (a sphere) or no such pair fits, it is turned at
  random; then each
  finger picks a surface sample whose pad-centre target ``p + r n`` (n the
  outward normal) its cloud reaches with the finger pointing into the surface,
  and a few damped Gauss-Newton steps on that finger's joints alone put the
  pad centre there (the pad then touches the surface at p). A finger that
  then hits the hand placed so far (its registered self-collision pairs) or
  sinks more than :data:`PAD_SINK` into the object tries its next surface
  point (up to :data:`IK_TRIES` in all, :data:`IK_TRIES_NONCONVEX` on a non-convex
  object, where most sinks happen). The thumb and the first two fingers
  must succeed; a third or fourth that cannot is left out.
  Fingers not used are hyperextended, out of the way.
* Both place and turn the object by its own frame
  (:attr:`.object_model.ObjectModel.frame`: a mesh's centre of mass and
  principal axes), never by its file's origin and axes.
* :func:`power_candidate`: the object is pressed against the palm (its top at
  the palm face), the fingers are pre-shaped (abductions, thumb opposition:
  abducted, as in most of the Feix power types, unless a grasp type says otherwise)
  (drawn again while the hand collides with itself) and then closed joint by
  joint, proximal first, each joint stopping when a link it moves first
  touches the object or nears the rest of the hand
  (:func:`.closing.close_finger`), GraspIt-style.

Candidates are not trusted: :func:`fivehand.synthesis.verify.verify_grasp`
checks each from scratch.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Iterable
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from .._util.linalg import skew
from ..grasp_types.definition import THUMB_ABDUCTED, THUMB_ADDUCTED
from ..grasp_types.template import GraspType
from ..hand.names import FINGERS
from ..objects import Cylinder
from ..objects.base import SurfaceSamples
from .closing import SCREEN, close_finger
from .distances import coal_transform, min_distance
from .hand_model import ContactShape, SynthesisHand
from .object_model import ObjectModel

#: Fingers opposing the thumb, radial to ulnar.
OPPOSING: tuple[str, ...] = tuple(f for f in FINGERS if f != "thumb")
#: Largest distance [m] from a pad target to the nearest cloud sample to try IK from it.
REACH = 0.006
#: A finger must point into the surface: distal axis . outward normal below this.
POINTING = -0.2
#: Surface points a finger tries IK on before the candidate is given up.
IK_TRIES = 4
#: ... on a non-convex object, where a pad put on a point in or near a pocket often sinks the
#: finger's other segments into the surface (the candidate's ``finger_clash``).
IK_TRIES_NONCONVEX = 12
#: A placed finger may sink this deep [m] into the object (the verifier's penetration bound).
PAD_SINK = 1e-3
#: A power pre-shape's finger deeper than this [m] in the object is opened. Not 0: the object is
#: placed with its top on the palm face, so a metacarpal pad touches it at a distance of 0 up to
#: rounding, which would otherwise open the finger in one frame of the file and not in another.
START_DEPTH = 1e-6
#: Fingertip samples an object placement tries, opposite the thumb tip.
TIP_SAMPLES = 400
#: ... untyped, where the point opposite is the midpoint of two fingertips: a thumb opposite one
#: finger of a pair resists a turn about their line by friction alone, so those pinches were rarely
#: force closure. Midpoints fit the object less often than tips, hence more of them.
MIDPOINT_SAMPLES = 1000
#: A placement fits when the object's width along the thumb's line plus the pad radii is within
#: this [m] of the gap between the thumb tip and the point opposite.
PLACEMENT_FIT = 0.003
#: IK tolerance on the pad centre [m].
IK_TOL = 1e-4
#: Rays :func:`_face_by_area` casts at most for one face.
FACE_DRAWS = 1000
#: Pre-shapes of a power grasp drawn before giving up on self-collision.
PRESHAPE_TRIES = 10
#: A ``row`` type's finger pads take surface points whose outward normal is within this angle
#: [deg] of the thumb-to-finger line (any two then within twice of it, the row's bound).
ROW_TARGET_DEG = 20.0
#: A long object in a ``wrap`` type lies across the palm, its long axis within this angle [deg] of
#: the wrist's radial axis y.
ACROSS_PALM_DEG = 15.0


@dataclass(frozen=True, eq=False)
class Candidate:
    """A grasp to verify: ``q`` (25,) [rad] and the object pose (4, 4) in the wrist frame."""

    kind: str
    q: np.ndarray
    object_pose: np.ndarray


@dataclass(frozen=True)
class Rejected:
    """A candidate that could not be built, and why (a short key)."""

    reason: str


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random rotation matrix (3, 3) (Shoemake's quaternion method)."""
    u1, u2, u3 = rng.random(3)
    a, b = np.sqrt(1 - u1), np.sqrt(u1)
    x, y, z, w = (
        a * np.sin(2 * np.pi * u2),
        a * np.cos(2 * np.pi * u2),
        b * np.sin(2 * np.pi * u3),
        b * np.cos(2 * np.pi * u3),
    )
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def object_rotation(om: ObjectModel, rng: np.random.Generator) -> np.ndarray:
    """Random orientation (identity for a sphere: all are equivalent)."""
    from ..objects import Sphere

    return np.eye(3) if isinstance(om.obj, Sphere) else random_rotation(rng)


def pose_matrix(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The pose (4, 4) of rotation ``R`` (3, 3) and translation ``t`` (3,) [m]."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def open_configuration(sh: SynthesisHand, fingers: Iterable[str]) -> np.ndarray:
    """Q with ``fingers`` hyperextended (flexions at their lower limits), all else 0 (clipped)."""
    hand = sh.hand
    q = np.clip(hand.q_neutral(), hand.lower, hand.upper)
    for f in fingers:
        for i in sh.closing_joints[f]:
            q[i] = hand.lower[i]
    return q


def finger_ik(
    sh: SynthesisHand, data: pin.Data, q: np.ndarray, finger: str, target: np.ndarray, iterations: int = 15
) -> bool:
    """Damped Gauss-Newton on ``finger`` 's joints only: its pad centre to ``target`` (3,) [m].

    Updates ``q`` in place (within the limits); True when within :data:`IK_TOL`.
    """
    model, hand = sh.hand.model, sh.hand
    idx = list(sh.clouds[finger].q_indices)
    lo, hi = hand.model.lowerPositionLimit[idx], hand.model.upperPositionLimit[idx]
    fid = hand.tip_frame_ids[finger]
    for _ in range(iterations):
        pin.forwardKinematics(model, data, q)
        e = target - pin.updateFramePlacement(model, data, fid).translation
        if e @ e < IK_TOL**2:
            return True
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3, idx]
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(3), e)
        step = np.max(np.abs(dq))
        if step > 0.4:
            dq *= 0.4 / step
        q[idx] = np.clip(q[idx] + dq, lo, hi)
    pin.forwardKinematics(model, data, q)
    e = target - pin.updateFramePlacement(model, data, fid).translation
    return bool(e @ e < IK_TOL**2)


def _supports(om: ObjectModel, R: np.ndarray, U: np.ndarray) -> np.ndarray:
    """Support values along world directions ``U`` (k, 3) -> (k,) [m].

    About the origin of the object's own frame turned by ``R``.
    """
    return om.own_supports(U @ R)


def precision_candidate(
    sh: SynthesisHand,
    om: ObjectModel,
    samples: SurfaceSamples,
    rng: np.random.Generator,
    data: pin.Data,
    gtype: GraspType | None = None,
) -> Candidate | Rejected:
    """A fingertip grasp of the thumb and 2-4 neighbouring fingers (see module doc).

    With a ``pads`` grasp type ``gtype`` the digits are the type's, every one of them must
    reach, the thumb starts from cloud samples where it is abducted, and a ``row`` type's
    fingers take surface points facing the thumb (:data:`ROW_TARGET_DEG`).
    """
    if gtype is None:
        n_fingers = int(rng.integers(2, 5))  # opposing fingers, 2..4
        start = int(rng.integers(0, len(OPPOSING) - n_fingers + 1))
        fingers = ("thumb",) + OPPOSING[start : start + n_fingers]
    else:
        fingers = gtype.fingers
    R = object_rotation(om, rng)
    # placement: the object spans a thumb tip and a point opposite; a type's point is its middle
    # finger's tip (the others reach it better), an untyped one's is between its first two fingers
    anchor = fingers[1] if gtype is None else fingers[len(fingers) // 2]
    thumb, first = sh.clouds["thumb"], sh.clouds[anchor]
    pool = np.arange(len(thumb.tips))
    if gtype is not None:
        pool = pool[_thumb_in_position(sh, thumb.Q, gtype.thumb)]
        if not len(pool):
            return Rejected("thumb_position")
    ti = int(pool[rng.integers(len(pool))])
    t = thumb.tips[ti]
    if gtype is None:  # the midpoint of the first two opposing fingertips, paired at random
        second = sh.clouds[fingers[2]]
        sub = rng.choice(len(first.tips), size=min(MIDPOINT_SAMPLES, len(first.tips)), replace=False)
        pair = rng.choice(len(second.tips), size=len(sub), replace=len(second.tips) < len(sub))
        S = 0.5 * (first.tips[sub] + second.tips[pair])
    else:
        sub = rng.choice(len(first.tips), size=min(TIP_SAMPLES, len(first.tips)), replace=False)
        S = first.tips[sub]
    gaps = np.linalg.norm(S - t, axis=1)
    U = (S - t) / gaps[:, None]
    pads = thumb.pad_radius + first.pad_radius
    faced = None
    if gtype is None:  # the thumb and both fingertips pointing into the faces they meet (as _place_pad asks)
        pointing = (U @ thumb.axes[ti] > -POINTING) & (np.einsum("ij,ij->i", first.axes[sub], U) < POINTING)
        pointing &= np.einsum("ij,ij->i", second.axes[pair], U) < POINTING
        if isinstance(om.obj, Cylinder):
            spread = second.tips[pair] - first.tips[sub]
            faced = _across_axis_placement(om.obj, rng, U, gaps, pads, pointing, spread)
        else:
            faced = _facing_placement(om, rng, U, gaps, pads, pointing)
    if faced is not None:
        R, k = faced
    else:
        span = _supports(om, R, U) + _supports(om, R, -U) + pads
        fit = np.flatnonzero(np.abs(gaps - span) < PLACEMENT_FIT)
        if not len(fit):
            return Rejected("no_placement")
        k = int(fit[rng.integers(len(fit))])
    u = U[k]
    centre_shift = thumb.pad_radius + om.own_support(R.T @ -u)  # the own frame's origin from t along u
    origin = t + u * centre_shift
    T = om.own_pose(R, origin)  # object (file) frame -> wrist
    P = samples.points @ T[:3, :3].T + T[:3, 3]
    N = samples.normals @ T[:3, :3].T
    Tc = coal_transform(T)
    q = open_configuration(sh, [f for f in FINGERS if f not in fingers])
    chosen: list[tuple[np.ndarray, float]] = []
    facing = np.cos(np.radians(ROW_TARGET_DEG)) if gtype is not None and gtype.arrangement == "row" else 0.2
    tries = IK_TRIES if om.is_convex else IK_TRIES_NONCONVEX
    side = N @ u
    for k, f in enumerate(fingers):
        allowed = (side < -0.2) if f == "thumb" else (side > facing)
        # the finger must not hit the hand placed so far (not the fingers after it) nor sink into the object
        status = _place_pad(sh, om, data, q, f, P, N, allowed, chosen, Tc, rng, ignore=fingers[k + 1 :], tries=tries)
        optional = k >= 3 and gtype is None  # the thumb and two fingers are needed, more are a bonus
        if status and not optional:
            return Rejected(status)
    return Candidate("precision", q, T)


def _facing_placement(
    om: ObjectModel,
    rng: np.random.Generator,
    U: np.ndarray,
    gaps: np.ndarray,
    pads: float,
    pointing: np.ndarray | None = None,
) -> tuple[np.ndarray, int] | None:
    """An object turned so that a face of its hull faces the thumb, and the pair it fits; or None.

    A face of :attr:`.object_model.ObjectModel.own_faces` drawn by area (:func:`_face_by_area`),
    its outward normal n: the pairs (thumb tip, opposite point) at ``gaps`` (k,) [m] along ``U``
    (k, 3) whose gap is the object's width along n plus ``pads`` [m] (within :data:`PLACEMENT_FIT`)
    fit, of those only the ``pointing`` ones (k,) bool when given; of those one at random, and the
    rotation (3, 3) that turns n to face the thumb (``-u``), spun at random about u.
    None when the object has no flat face (a sphere, a cylinder) or no pair fits: the caller's
    random turn is used then.
    """
    faces, offsets, angles = om.own_faces, om.own_face_offsets, om.own_face_angles
    if faces is None or offsets is None or angles is None:
        return None
    n = _face_by_area(faces[0], offsets, faces[1], angles, rng)
    width = om.own_support(n) + om.own_support(-n)
    fits = np.abs(gaps - width - pads) < PLACEMENT_FIT
    fit = np.flatnonzero(fits if pointing is None else fits & pointing)
    if not len(fit):
        return None
    k = int(fit[rng.integers(len(fit))])
    return _turn(n, -U[k]) @ _spin(n, rng.uniform(0.0, 2.0 * np.pi)), k


def _face_by_area(
    normals: np.ndarray, offsets: np.ndarray, areas: np.ndarray, angles: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """The outward normal (3,) of a face drawn by area, whatever the order of the faces.

    ``normals`` (k, 3) and ``offsets`` (k,) [m] are the faces' planes ``n . x = b`` about the centre
    of mass, ``areas`` (k,) [m^2] their areas and ``angles`` (k,) [sr] the solid angles they subtend
    there. A ray from the centre in a uniform direction leaves through a face with probability
    ``angle / 4 pi``; kept with probability ``(area / angle) / max(area / angle)``, drawn again
    otherwise, the face is drawn by area. An index drawn from the areas would depend on the faces'
    order, which a file's rounding may change (two faces of a symmetric mesh swap). After
    :data:`FACE_DRAWS` rays none of which is kept (faces seen nearly edge-on from the centre), the
    last face reached.
    """
    weight = areas / np.maximum(angles, 1e-300)
    weight /= weight.max()
    f = 0
    for _ in range(FACE_DRAWS):
        v = rng.normal(size=3)
        cos = normals @ v
        with np.errstate(divide="ignore"):
            t = np.where(cos > 0.0, offsets / cos, np.inf)
        f = int(np.argmin(t))
        if rng.random() < weight[f]:
            break
    return normals[f]


def _across_axis_placement(
    cylinder: Cylinder,
    rng: np.random.Generator,
    U: np.ndarray,
    gaps: np.ndarray,
    pads: float,
    pointing: np.ndarray,
    spread: np.ndarray,
) -> tuple[np.ndarray, int] | None:
    """A cylinder turned so that its axis lies across the thumb's line, and the pair it fits; or None.

    The pairs along ``U`` (k, 3) at ``gaps`` (k,) [m] whose gap is the diameter plus ``pads`` [m]
    (within :data:`PLACEMENT_FIT`) and ``pointing`` (k,) fit; of those one at random, and a rotation
    (3, 3) taking the axis (its frame's z) along that pair's ``spread`` (k, 3) (the second fingertip
    less the first) less its part along the pair's line, so that the two fingers lie along the
    axis and the thumb and the fingertips meet the side at the two ends of a diameter (any
    direction normal to the line when the spread lies along it). None when no pair fits.
    """
    fit = np.flatnonzero((np.abs(gaps - 2.0 * cylinder.radius - pads) < PLACEMENT_FIT) & pointing)
    if not len(fit):
        return None
    k = int(fit[rng.integers(len(fit))])
    u = U[k]
    a = spread[k] - (spread[k] @ u) * u
    if a @ a < 1e-12:
        a = np.cross(u, [1.0, 0.0, 0.0] if abs(u[0]) < 0.9 else [0.0, 1.0, 0.0])
    return _turn(np.array([0.0, 0.0, 1.0]), a / np.linalg.norm(a)), k


def _turn(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A rotation (3, 3) taking unit ``a`` to unit ``b``.

    About their common normal when ``a . b >= 0``; otherwise a half turn about an axis normal to
    ``a`` (taking it to ``-a``) followed by that turn from ``-a``, which stays well-conditioned as
    ``b`` nears ``-a``.
    """
    if float(a @ b) < 0.0:
        w = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        w /= np.linalg.norm(w)
        return _turn(-a, b) @ (2.0 * np.outer(w, w) - np.eye(3))
    v = np.cross(a, b)
    s = float(np.linalg.norm(v))
    return np.eye(3) if s == 0.0 else _spin(v / s, math.atan2(s, float(a @ b)))


def _spin(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation (3, 3) by ``angle`` [rad] about the unit ``axis`` (Rodrigues)."""
    K = skew(axis)
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * K @ K


def _thumb_in_position(sh: SynthesisHand, Q: np.ndarray, position: str) -> np.ndarray:
    """Mask (N,) of the thumb cloud's configurations ``Q`` (N, 5) with the thumb ``position``."""
    col = list(sh.clouds["thumb"].q_indices).index(sh.hand.q_index["thumb_tm_abd"])
    return Q[:, col] >= THUMB_ABDUCTED if position == "abducted" else Q[:, col] <= THUMB_ADDUCTED


def _hits_hand(sh: SynthesisHand, data: pin.Data, finger: str, ignore: Collection[str]) -> bool:
    """True when a shape of ``finger`` at ``data.oMi`` overlaps one it may collide with.

    Those are the hand's registered self-collision pairs, leaving out the fingers in ``ignore``
    (not placed yet): bounding spheres first, then coal.
    """
    C = sh.shape_centres(data)
    result = coal.DistanceResult()
    for s in sh.finger_shapes(finger):
        i = sh.index[s]
        others = np.array([j for j in sh.obstacle_index[i] if sh.shapes[j].finger not in ignore], dtype=int)
        if not len(others):
            continue
        near = others[np.linalg.norm(C[others] - C[i], axis=1) < sh.bounds[others] + sh.bounds[i]]
        if not len(near):
            continue
        cs = coal_transform(sh.shape_transform(data, s))
        for j in near:
            t = sh.shapes[j]
            result.clear()
            if (
                coal.distance(
                    s.geometry, cs, t.geometry, coal_transform(sh.shape_transform(data, t)), _HAND_REQUEST, result
                )
                < 0.0
            ):
                return True
    return False


_HAND_REQUEST = coal.DistanceRequest()


def _preshape(
    sh: SynthesisHand,
    rng: np.random.Generator,
    data: pin.Data,
    gdata: pin.GeometryData | None,
    thumb: str | None = None,
) -> np.ndarray | None:
    """The open pre-shape of a power grasp, or None when every draw collides.

    Flexions at max(0, lower), the thumb's other joints uniform over their range, the
    fingers' abductions/CMC over half of theirs.

    Drawn again (up to :data:`PRESHAPE_TRIES` times) while the hand collides with itself
    (``pinocchio.computeCollisions``): a pre-shape in self-collision never gives a valid
    grasp (closing only adds contacts), and was the main power rejection. None if every
    draw collides. ``thumb`` (``abducted`` | ``adducted``) draws ``thumb_tm_abd`` on that side
    of :data:`~fivehand.grasp_types.definition.THUMB_ABDUCTED` /
    :data:`~fivehand.grasp_types.definition.THUMB_ADDUCTED`.
    """
    hand = sh.hand
    lower, upper = hand.lower, hand.upper
    gdata = pin.GeometryData(hand.collision_model) if gdata is None else gdata
    tm = hand.q_index["thumb_tm_abd"]
    for _ in range(PRESHAPE_TRIES):
        q = np.clip(hand.q_neutral(), lower, upper)
        for f in FINGERS:
            for i in hand.finger_q_indices(f):
                if i in sh.closing_joints[f]:
                    q[i] = min(max(0.0, lower[i]), upper[i])
                elif f == "thumb":
                    q[i] = rng.uniform(lower[i], upper[i])
                else:
                    q[i] = rng.uniform(0.5 * lower[i], 0.5 * upper[i])
        if thumb == "abducted":
            q[tm] = rng.uniform(THUMB_ABDUCTED, upper[tm])
        elif thumb == "adducted":
            q[tm] = rng.uniform(lower[tm], THUMB_ADDUCTED)
        if not pin.computeCollisions(hand.model, data, hand.collision_model, gdata, q, True):
            return q
    return None


def power_candidate(
    sh: SynthesisHand,
    om: ObjectModel,
    samples: SurfaceSamples,
    rng: np.random.Generator,
    data: pin.Data,
    gdata: pin.GeometryData | None = None,
    gtype: GraspType | None = None,
) -> Candidate | Rejected:
    """An enveloping grasp: the object on the palm, the fingers closed on it (see module doc).

    With a ``wrap`` grasp type ``gtype`` the thumb is pre-shaped where the type puts it (and
    left open when the type does not close it), and an object of class ``long`` lies across
    the palm (:data:`ACROSS_PALM_DEG`), a ``disk`` flat on it.
    """
    hand, model = sh.hand, sh.hand.model
    R = object_rotation(om, rng) if gtype is None else _typed_rotation(om, rng)
    palm = sh.palm
    centre, half = palm.placement.translation, palm.half_sides
    face = centre[2] - half[2]  # the palm faces -z
    xy = centre[:2] + rng.uniform([-0.5, -0.6], [1.0, 0.6]) * half[:2]
    top = om.own_support(R.T @ np.array([0.0, 0.0, 1.0]))
    com_world = R @ om.own_com
    origin = np.array([xy[0] - com_world[0], xy[1] - com_world[1], face - top])
    T = om.own_pose(R, origin)  # object (file) frame -> wrist
    Tc = coal_transform(T)
    # the thumb abducted, opposing the fingers, unless a type puts it elsewhere (why: bench/README.md,
    # "The execution plan")
    q = _preshape(sh, rng, data, gdata, "abducted" if gtype is None else gtype.thumb)
    if q is None:
        return Rejected("preshape_collision")
    lower = hand.lower
    pin.forwardKinematics(model, data, q)
    for f in FINGERS:  # a finger that starts inside the object is opened
        if min_distance(sh, data, sh.finger_shapes(f), om, Tc, SCREEN, within=0.0)[0] < -START_DEPTH:
            for i in sh.closing_joints[f]:
                q[i] = lower[i]
            pin.forwardKinematics(model, data, q)
    if min_distance(sh, data, sh.shapes, om, Tc, SCREEN, within=0.0)[0] < -1e-3:
        return Rejected("start_penetration")
    closing = FINGERS[1:] + FINGERS[:1]  # the thumb last, against the closed fingers
    if gtype is not None and not gtype.closes_thumb:
        closing = FINGERS[1:]
    for f in closing:
        close_finger(sh, data, q, f, om, Tc, origin)  # origin: the own frame's, the centre of bound_radius
    return Candidate("power", q, T)


def side_candidate(
    sh: SynthesisHand,
    om: ObjectModel,
    samples: SurfaceSamples,
    rng: np.random.Generator,
    data: pin.Data,
    gtype: GraspType,
) -> Candidate | Rejected:
    """A side-opposition grasp of a ``side`` grasp type: the object against a curled finger's radial side.

    The type's side finger is curled part-way (flexions 35-70 % of their range from 0) and the
    other fingers further (50-80 %), out of the way; the object is turned with its thinnest own
    axis along the finger's radial direction r (:func:`fivehand.grasp_types.sides.radial_directions`
    of its middle segment), spun at random about it, and placed with its face on the plane
    tangent to the finger's segments on their radial side, shifted along the finger by up to a
    quarter of the object's largest extent; the thumb then puts its pad by IK on a surface point
    of the far face (outward normal within 30 degrees of r) near the finger, from cloud samples
    where it is where the type puts it, and the type's other pad digits (open until then) put theirs on a point not
    facing the finger (:func:`_place_pad`). Rejections: ``start_penetration``, ``unreachable``,
    ``finger_clash``, ``ik``.
    """
    from ..grasp_types.sides import radial_directions
    from ..hand.self_collision import PALM_PAD_LINKS

    hand, model = sh.hand, sh.hand.model
    side = gtype.side_digit
    assert side is not None, "a side type names its side digit"  # parse_template checks it
    lower, upper = hand.lower, hand.upper
    pads = [f for f in gtype.fingers if f not in ("thumb", side)]  # other digits on their pads
    q = open_configuration(sh, ["thumb", *pads])
    for f in FINGERS[1:]:
        if f in pads:
            continue
        for i in hand.finger_q_indices(f):
            if i in sh.closing_joints[f]:
                lo = max(0.0, lower[i])
                frac = rng.uniform(0.35, 0.7) if f == side else rng.uniform(0.5, 0.8)
                q[i] = lo + frac * (upper[i] - lo)
            else:
                q[i] = min(max(0.0, lower[i]), upper[i])  # abductions straight
    pin.forwardKinematics(model, data, q)
    r = radial_directions(hand, data, [f"{side}_middle"])[0]
    shapes = [x for x in sh.finger_shapes(side) if x.link not in PALM_PAD_LINKS]
    plane = max(_radial_support(sh, data, x, r) for x in shapes)
    mid = sh.shape_transform(data, next(x for x in shapes if x.link == f"{side}_middle"))
    along = mid.rotation[:, 2]  # the capsule's axis
    e = own_extents(om)
    R = random_rotation(rng)
    R = _align(R[:, int(np.argmin(e))], r * rng.choice([-1.0, 1.0])) @ R
    s_near = om.own_support(R.T @ -r)  # the object's extent from its own origin toward the finger
    anchor = mid.translation + (plane - mid.translation @ r) * r
    centre = anchor + along * rng.uniform(-0.5, 0.5) * 2 * float(np.max(e)) * 0.25
    origin = centre + (s_near + (anchor - centre) @ r) * r
    T = om.own_pose(R, origin)
    Tc = coal_transform(T)
    if min_distance(sh, data, sh.shapes, om, Tc, SCREEN, within=0.0)[0] < -PAD_SINK:
        return Rejected("start_penetration")
    P = samples.points @ T[:3, :3].T + T[:3, 3]
    N = samples.normals @ T[:3, :3].T
    far = np.flatnonzero(N @ r > np.cos(np.radians(30.0)))
    near = far[np.argsort(np.linalg.norm(np.cross(P[far] - anchor, r), axis=1))[:24]]
    mask = np.zeros(len(P), dtype=bool)
    mask[near] = True
    placed: list[tuple[np.ndarray, float]] = []
    for f, allowed in (("thumb", mask), *((f, N @ r > -0.2) for f in pads)):
        status = _place_pad(sh, om, data, q, f, P, N, allowed, placed, Tc, rng, gtype.thumb if f == "thumb" else None)
        if status:
            return Rejected(status)
    return Candidate("power", q, T)


def _place_pad(
    sh: SynthesisHand,
    om: ObjectModel,
    data: pin.Data,
    q: np.ndarray,
    finger: str,
    P: np.ndarray,
    N: np.ndarray,
    allowed: np.ndarray,
    placed: list[tuple[np.ndarray, float]],
    Tc: coal.Transform3s,
    rng: np.random.Generator,
    thumb: str | None = None,
    ignore: Collection[str] = (),
    tries: int = IK_TRIES,
) -> str:
    """Put ``finger`` 's pad by IK on one of the ``allowed`` surface points (P, N (k, 3), wrist frame).

    The point's pad-centre target must be near the finger's cloud, the finger pointing into the
    surface, away from the pads ``placed`` so far (appended to on success), and, for the thumb,
    from cloud samples with the thumb in position ``thumb``. Up to ``tries`` points, in random
    order, are tried; a placed finger must not hit the hand (leaving out the fingers ``ignore``,
    not placed yet) nor sink more than :data:`PAD_SINK` into the object. Updates ``q``; returns
    ``""`` on success, else the rejection (``unreachable``, ``finger_clash``, ``ik``) with the
    finger opened again.
    """
    c = sh.clouds[finger]
    idx = list(c.q_indices)
    targets = P + c.pad_radius * N
    j = np.zeros(len(P), dtype=int)
    where = np.flatnonzero(allowed)  # the cloud is searched for the allowed points only
    d, j[where] = c.tree.query(targets[where], k=1, distance_upper_bound=REACH)
    ok = np.zeros(len(P), dtype=bool)
    ok[where] = np.isfinite(d)
    ok[ok] &= np.einsum("ij,ij->i", c.axes[j[ok]], N[ok]) < POINTING
    if thumb is not None:
        ok[ok] &= _thumb_in_position(sh, c.Q[j[ok]], thumb)
    for other, radius in placed:
        ok &= np.linalg.norm(targets - other, axis=1) > radius + c.pad_radius + 0.002
    good = np.flatnonzero(ok)
    clash = False
    for i in rng.permutation(good)[:tries]:
        q[idx] = c.Q[j[i]]
        if finger_ik(sh, data, q, finger, targets[i]):
            sink = min_distance(sh, data, sh.finger_shapes(finger), om, Tc, SCREEN, within=0.0)[0]
            if _hits_hand(sh, data, finger, ignore) or sink < -PAD_SINK:
                clash = True
                continue
            placed.append((targets[i], c.pad_radius))
            return ""
    q[idx] = open_configuration(sh, [finger])[idx]
    return "unreachable" if not len(good) else ("finger_clash" if clash else "ik")


def _radial_support(sh: SynthesisHand, data: pin.Data, shape: ContactShape, r: np.ndarray) -> float:
    """Max over a capsule's or sphere's surface of x . r [m], at ``data.oMi``."""
    M = sh.shape_transform(data, shape)
    g = shape.geometry
    half = float(getattr(g, "halfLength", 0.0))
    return float(M.translation @ r + half * abs(M.rotation[:, 2] @ r) + g.radius)


def own_extents(om: ObjectModel) -> np.ndarray:
    """The object's widths (3,) [m] along the axes of its own frame."""
    E = np.eye(3)
    return om.own_supports(E) + om.own_supports(-E)


def _typed_rotation(om: ObjectModel, rng: np.random.Generator) -> np.ndarray:
    """A random rotation that lays a long object across the palm (along ±y) and a disk flat on it (±z)."""
    from ..grasp_types.shape import shape_class

    e = own_extents(om)
    shape, _ = shape_class(e)
    R = random_rotation(rng)
    if shape == "compact":
        return R
    axis = int(np.argmax(e)) if shape == "long" else int(np.argmin(e))
    if shape == "long":
        tilt = np.radians(ACROSS_PALM_DEG) * rng.uniform(-1.0, 1.0)
        target = np.array([np.sin(tilt), np.cos(tilt), 0.0])
    else:
        target = np.array([0.0, 0.0, 1.0])
    return _align(R[:, axis], target * rng.choice([-1.0, 1.0])) @ R


def _align(v: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The smallest rotation (3, 3) taking unit ``v`` to unit ``w`` (Rodrigues)."""
    axis = np.cross(v, w)
    s, c = np.linalg.norm(axis), float(v @ w)
    if s < 1e-12:
        if c > 0:
            return np.eye(3)
        p = np.cross(v, [1.0, 0.0, 0.0] if abs(v[0]) < 0.9 else [0.0, 1.0, 0.0])
        p /= np.linalg.norm(p)
        return 2.0 * np.outer(p, p) - np.eye(3)
    K = skew(axis / s)
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)

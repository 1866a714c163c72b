"""Signed distances, contact points and contact normals between the hand's shapes and the object.

Every contact shape of the hand is a *core* swept by a ball (:func:`shape_core`):
a capsule is a segment swept by its radius, a sphere its centre, the palm box
the box shrunk by :data:`BOX_ROUNDING` and swept by that radius (a box with
edges rounded by 1 mm). coal gives the closest-point pair ``(p, c)`` between
the object and the core, and from it, with ``D = |p - c|`` and ``r`` the
sweep radius:

* the signed distance ``D - r`` (< 0 is a penetration, its depth exact while the
  core stays outside the object, i.e. for depths below ``r``);
* the contact point ``p``, on the object's real surface;
* the contact normal ``n = (p - c) / D``, into the object: the direction in which
  the shape's surface pushes at ``p``. On a face it is the face normal; at an edge,
  rim, corner or apex it is the direction of the pair, which lies in the object's
  normal cone at ``p`` (a closest point's property), never a neighbouring face's
  normal. The box's rounding is a distance model only: an object's vertex, edge or
  apex pressed on a face of the box near its border gets that face's normal and
  its gap to that face's plane (:func:`_pressed_face`).

The object geometry is its real surface (:mod:`.object_model`). For a
non-convex mesh coal's BVH distance is unsigned; the side of the core (outside
or inside the mesh) comes from the pseudonormal at ``p``
(:class:`~fivehand.objects.pseudonormals.PseudoNormals`). A core that reaches
into the object is reported at depth ``r`` plus its distance to the surface
(``D``; 0 when it crosses the surface): a lower bound of the depth, which is at
least ``r``, so deeper than any contact tolerance. Queries
may be *screened*: with ``screen`` given, a non-convex mesh is first measured by
its convex hull (which holds it), and a distance above ``screen`` is returned as
is, a lower bound of the true one. Witness points are in the wrist frame [m].
The convention is written up in ``docs/contact-geometry.md``.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Sequence
from typing import NamedTuple

import coal
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from .hand_model import ContactShape, SynthesisHand
from .object_model import ObjectModel, box_convex

#: Radius [m] the palm box's edges are rounded by: its core is the box shrunk by
#: this much. A penetration up to this depth is measured exactly.
BOX_ROUNDING = 1e-3


class ShapeDistance(NamedTuple):
    """Distance from one contact shape to the object, and their closest-point pair.

    Attributes:
        distance: [m], signed: < 0 when overlapping (the depth).
        point_object: (3,) closest point on the object's surface [m], wrist frame.
        point_shape: (3,) closest point on the shape's surface [m], wrist frame.
        normal: (3,) unit, INTO the object at ``point_object``: the direction the
            shape pushes (wrist frame).
    """

    distance: float
    point_object: np.ndarray
    point_shape: np.ndarray
    normal: np.ndarray


class Core(NamedTuple):
    """A contact shape as a core swept by a ball: ``geometry`` (coal, in the shape's frame) and ``radius`` [m]."""

    geometry: coal.CollisionGeometry
    radius: float


def coal_transform(M: pin.SE3 | npt.ArrayLike) -> coal.Transform3s:
    """``coal.Transform3s`` from a ``pin.SE3`` or a 4x4 matrix."""
    if isinstance(M, pin.SE3):
        return coal.Transform3s(M.rotation, M.translation)
    M = np.asarray(M, dtype=float)
    return coal.Transform3s(M[:3, :3].copy(), M[:3, 3].copy())


#: GJK's convergence tolerance [m]: coal's default (1e-6) leaves ~1e-6 m errors on curved
#: objects (cylinder, sphere); 1e-9 costs no measurable time.
GJK_TOLERANCE = 1e-9

_REQUEST = coal.DistanceRequest()
_REQUEST.enable_signed_distance = True
_REQUEST.gjk_tolerance = GJK_TOLERANCE
_CORES: weakref.WeakKeyDictionary[ContactShape, Core] = weakref.WeakKeyDictionary()


def shape_core(shape: ContactShape) -> Core:
    """The core and sweep radius of a contact shape (cached per shape).

    capsule: its segment (a zero-radius coal capsule), its radius; sphere: its
    centre (a zero-length, zero-radius capsule: GJK, not coal's sphere-cylinder
    routine), its radius; box: the box shrunk by :data:`BOX_ROUNDING`, that radius.
    """
    hit = _CORES.get(shape)
    if hit is not None:
        return hit
    if shape.kind == "capsule":
        core = Core(coal.Capsule(0.0, 2.0 * shape.half_length), shape.radius)
    elif shape.kind == "sphere":
        core = Core(coal.Capsule(0.0, 0.0), shape.radius)
    elif shape.kind == "box":
        r = min(BOX_ROUNDING, 0.5 * float(np.min(shape.half_sides)))
        core = Core(box_convex(np.asarray(shape.half_sides, dtype=float) - r), r)
    else:  # pragma: no cover - hand_model builds only these kinds
        raise ValueError(f"no core for a contact shape of kind {shape.kind!r}")
    _CORES[shape] = core
    return core


def core_distance(
    om: ObjectModel,
    object_pose: coal.Transform3s,
    core: coal.CollisionGeometry,
    core_pose: coal.Transform3s,
    result: coal.DistanceResult,
    screen: float = math.inf,
) -> float:
    """Signed distance [m] from a core to the object; ``result`` then holds the pair.

    Exact below ``screen``; above it a lower bound (a non-convex mesh's hull).
    """
    if om.hull is not None and screen < math.inf:
        result.clear()
        d = coal.distance(om.hull, object_pose, core, core_pose, _REQUEST, result)
        if d > screen:
            return float(d)
    result.clear()
    d = float(coal.distance(om.geometry, object_pose, core, core_pose, _REQUEST, result))
    if om.pseudonormals is not None and d > 0.0:
        R, t = object_pose.getRotation(), object_pose.getTranslation()
        p = R.T @ (np.asarray(result.getNearestPoint1()) - t)
        c = R.T @ (np.asarray(result.getNearestPoint2()) - t)
        if om.pseudonormals.side(c, p, int(result.b1)) < 0.0:
            d = -d
    return d


def distance_to_object(
    shape: ContactShape,
    shape_pose: coal.Transform3s,
    om: ObjectModel,
    object_pose: coal.Transform3s,
    screen: float = math.inf,
) -> ShapeDistance:
    """Signed distance and closest-point pair of one shape (posed) and the object (posed).

    Both are in the wrist frame (see the module doc).
    """
    core = shape_core(shape)
    result = coal.DistanceResult()
    D = core_distance(om, object_pose, core.geometry, shape_pose, result, screen)
    p = np.array(result.getNearestPoint1(), dtype=float)
    c = np.array(result.getNearestPoint2(), dtype=float)
    v = p - c
    length = float(np.linalg.norm(v))
    if length > 1e-12:
        n = v / length if D > 0.0 else -v / length
    else:  # the core touches the surface: coal's normal (object -> shape), reversed
        n = -np.array(result.normal, dtype=float)
        n /= max(float(np.linalg.norm(n)), 1e-300)
    if D > 0.0:
        if shape.kind == "box":
            face = _pressed_face(shape, shape_pose, om, object_pose, p, c, n)
            if face is not None:  # the face's own gap and normal
                gap, n = face
                return ShapeDistance(gap, p, p - gap * n, n)
        return ShapeDistance(D - core.radius, p, c + core.radius * n, n)
    return ShapeDistance(D - core.radius, p, c, n)


#: A point within this distance [m] of the object's extreme along a direction is extreme there
#: (polyhedra and meshes put vertices there exactly; a curved surface keeps its pair normal).
SUPPORT_TOL = 1e-8


def _pressed_face(
    shape: ContactShape,
    shape_pose: coal.Transform3s,
    om: ObjectModel,
    object_pose: coal.Transform3s,
    p: np.ndarray,
    c: np.ndarray,
    n: np.ndarray,
) -> tuple[float, np.ndarray] | None:
    """(gap [m], normal) of the box face that pushes on the object's point ``p``, or None.

    The rounding is a distance model; the box's faces are flat up to their edges. When the
    core's point ``c`` of the pair is on an edge or a corner of the core (the pair meets
    the rounding) while ``p`` lies over a face of the unrounded box and is the object's
    extreme point towards that face (a vertex, edge or apex pressed on the face near its
    border), that face pushes, along its own normal, and the gap is ``p`` 's height over
    its plane. Otherwise (e.g. an object face on the box's edge) None: the pair stands.
    All in the wrist frame.
    """
    Rb, tb = shape_pose.getRotation(), shape_pose.getTranslation()
    h = np.asarray(shape.half_sides, dtype=float)
    core = h - shape_core(shape).radius
    cl, pl = Rb.T @ (c - tb), Rb.T @ (p - tb)
    at = np.abs(np.abs(cl) - core) <= 1e-9 * max(1.0, float(np.max(h)))
    if at.sum() < 2:  # on a face of the core: n is that face's normal already
        return None
    Ro, to = object_pose.getRotation(), object_pose.getTranslation()
    p_obj = Ro.T @ (p - to)
    best = None
    for k in np.flatnonzero(at):
        if any(abs(pl[j]) > h[j] for j in range(3) if j != k):
            continue  # p is not over the face
        nk = math.copysign(1.0, cl[k]) * Rb[:, k]
        u = Ro.T @ -nk  # the object's outward direction towards the face, object frame
        if om.support(u) - u @ p_obj <= SUPPORT_TOL and (best is None or nk @ n > best[1] @ n):
            best = (float(abs(pl[k]) - h[k]), nk)
    return best


def shape_gap(
    shape: ContactShape,
    shape_pose: coal.Transform3s,
    om: ObjectModel,
    object_pose: coal.Transform3s,
    result: coal.DistanceResult,
    screen: float = math.inf,
) -> float:
    """:func:`distance_to_object` 's signed distance alone [m] (no pair)."""
    core = shape_core(shape)
    return core_distance(om, object_pose, core.geometry, shape_pose, result, screen) - core.radius


def min_distance(
    sh: SynthesisHand,
    data: pin.Data,
    shapes: Sequence[ContactShape],
    om: ObjectModel,
    object_pose: coal.Transform3s,
    screen: float = math.inf,
    within: float = math.inf,
) -> tuple[float, int]:
    """Smallest signed distance [m] of ``shapes`` at ``data.oMi`` and the index of the nearest.

    Exact below ``screen``. A shape whose :func:`lower_bounds` exceeds ``within`` [m] is skipped (it
    is farther than that): ``(inf, -1)`` when every shape is.
    """
    best, arg = np.inf, -1
    result = coal.DistanceResult()
    skip = np.zeros(len(shapes), dtype=bool)
    if within < math.inf and len(shapes):
        R, t = np.asarray(object_pose.getRotation()), np.asarray(object_pose.getTranslation())
        skip = lower_bounds(sh, data, shapes, om, R, t) > within
    for k, s in enumerate(shapes):
        if skip[k]:
            continue
        d = shape_gap(s, coal_transform(sh.shape_transform(data, s)), om, object_pose, result, screen)
        if d < best:
            best, arg = d, k
    return float(best), arg


def lower_bounds(
    sh: SynthesisHand,
    data: pin.Data,
    shapes: Sequence[ContactShape],
    om: ObjectModel,
    R: np.ndarray,
    t: np.ndarray,
) -> np.ndarray:
    """Lower bounds (k,) [m] of the signed distance of each of ``shapes`` (at ``data.oMi``) to the object.

    The object posed by rotation ``R`` (3, 3) and translation ``t`` (3,) in the wrist frame. The larger
    of two gaps to a shape's bounding sphere (centre c, radius r): from the object's bounding sphere
    (about its centre p), and from the object's supporting plane of normal ``u = (c - p) / norm(c - p)``,
    ``u . c - r - h(u)`` with ``h`` the object's support function: the object lies behind that plane.
    """
    C = np.array([data.oMi[s.joint].act(s.placement.translation) for s in shapes]).reshape(-1, 3)
    r = sh.bounds[[sh.index[s] for s in shapes]]
    D = C - (R @ om.centre + t)
    dist = np.sqrt((D * D).sum(axis=1))
    U = D / np.maximum(dist, 1e-12)[:, None]
    plane = (U * C).sum(axis=1) - r - (om.supports(U @ R) + U @ t)
    return np.maximum(dist - r - om.bound_radius, plane)


def all_distances(
    sh: SynthesisHand,
    data: pin.Data,
    om: ObjectModel,
    object_pose: pin.SE3 | npt.ArrayLike,
    screen: float = math.inf,
) -> list[ShapeDistance]:
    """:func:`distance_to_object` for every shape of ``sh`` at ``data.oMi``, in ``sh.shapes`` order."""
    T = coal_transform(object_pose)
    return [distance_to_object(s, coal_transform(sh.shape_transform(data, s)), om, T, screen) for s in sh.shapes]


def near_distances(
    sh: SynthesisHand,
    data: pin.Data,
    om: ObjectModel,
    object_pose: npt.ArrayLike,
    within: float,
) -> list[ShapeDistance | None]:
    """:func:`all_distances`, None for a shape whose :func:`lower_bounds` exceeds ``within`` [m].

    A None shape is farther than ``within`` from the object and does not penetrate it.
    """
    T = np.asarray(object_pose, dtype=float)
    lower = lower_bounds(sh, data, sh.shapes, om, T[:3, :3], T[:3, 3])
    Tc = coal_transform(T)
    return [
        distance_to_object(s, coal_transform(sh.shape_transform(data, s)), om, Tc) if lower[k] <= within else None
        for k, s in enumerate(sh.shapes)
    ]

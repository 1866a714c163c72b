"""The object as the synthesiser sees it: coal geometry of its real surface, support, width.

All quantities are in the object's own frame [m] unless a pose is given.
:attr:`ObjectModel.geometry` is the object's real surface: a primitive, a
``coal.Convex`` (pyramid, prism, convex mesh), or for a non-convex mesh the
mesh itself as a coal BVH. Distances to a BVH are unsigned;
:attr:`ObjectModel.pseudonormals` gives them their sign, and
:attr:`ObjectModel.hull` (the mesh's convex hull, which holds the mesh) a cheap
lower bound for screening far queries (:mod:`.distances`). Contact points and
normals come from the closest-point pairs (:mod:`.distances`), not from the
object: see ``docs/contact-geometry.md``.

A box (the object, and the hand's palm in :mod:`.hand_model`) is queried as a
``coal.Convex`` of its 8 corners (:func:`box_convex`), never as a ``coal.Box``:
coal 3.0's box support function scales the negative faces by a function-local
``static const inflate``, set once per process to 1 or 1 + 1e-10 by whether the
*first* box support direction of the process had a zero component. Every
later GJK query with a box (box-capsule, box-box, box-ellipsoid) then
depended, by up to ~1e-11 m, on which query the process ran first, and so did
the synthesised grasps (the closing's stop is a root of those gaps).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, cast

import coal
import numpy as np
import numpy.typing as npt

from ..objects import Box, Cylinder, MeshObject, Pyramid, RigidObject, Sphere, TriangularPrism, make_object
from ..objects.polyhedron import coal_convex
from ..objects.pseudonormals import PseudoNormals
from .width import face_widths

#: Hull triangles whose unit normals are within this of one another (chained) are one face
#: (:attr:`ObjectModel.own_faces`): above the tilt that a mesh file's float32 coordinates give
#: the small triangles of one flat face (1.4e-5 for 2 mm triangles 20 cm from the file's origin),
#: far below the angle between two faces of a real hull (5e-4 or more on a 400-triangle hull).
FACE_TOL = 1e-4
#: Faces are ordered by their normals rounded to this many decimals (lexicographically).
FACE_DECIMALS = 6
#: Corners of the unit cube [-1, 1]^3 and its 12 outward-wound triangles.
_CUBE_CORNERS = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
_CUBE_TRIANGLES = np.array(
    [
        [0, 1, 3],
        [0, 3, 2],
        [4, 6, 7],
        [4, 7, 5],  # x = -1, x = +1
        [0, 4, 5],
        [0, 5, 1],
        [2, 3, 7],
        [2, 7, 6],  # y = -1, y = +1
        [0, 2, 6],
        [0, 6, 4],
        [1, 5, 7],
        [1, 7, 3],  # z = -1, z = +1
    ]
)


def _triangle_angles(T: np.ndarray) -> np.ndarray:
    """Solid angles [sr] (k,) of triangles ``T`` (k, 3, 3) seen from the origin (Van Oosterom and Strackee)."""
    a, b, c = T[:, 0], T[:, 1], T[:, 2]
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    triple = np.abs(np.einsum("ij,ij->i", a, np.cross(b, c)))
    dot = np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", a, c) * lb + np.einsum("ij,ij->i", b, c) * la
    return 2.0 * np.arctan2(triple, la * lb * lc + dot)


def _rectangle_angle(a: float, b: float, d: float) -> float:
    """Solid angle [sr] of a rectangle of half-sides ``a``, ``b`` seen from ``d`` on its axis."""
    return 4.0 * math.asin(a * b / math.sqrt((a * a + d * d) * (b * b + d * d)))


def _chained_groups(points: np.ndarray, tol: float) -> np.ndarray:
    """Labels (k,) of the groups of ``points`` (k, d) chained by distances below ``tol``.

    Two points are in one group when a chain of points, each within ``tol`` of the next, joins
    them (connected components); labels 0..g-1 in order of each group's first point.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pairs = cKDTree(points).query_pairs(tol, output_type="ndarray")
    k = len(points)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(k, k))
    _, labels = connected_components(graph, directed=False)
    return np.unique(labels, return_inverse=True)[1].ravel() if k else labels


def box_convex(half_sides: npt.ArrayLike) -> coal.Convex:
    """The box of ``half_sides`` (3,) [m], centred at its frame's origin, as a ``coal.Convex``.

    See the module doc: coal's ``Box`` support makes distances depend on process history.
    """
    return coal_convex(_CUBE_CORNERS * np.asarray(half_sides, dtype=float), _CUBE_TRIANGLES)


@dataclass(frozen=True, eq=False)
class ObjectModel:
    """A :class:`~fivehand.objects.RigidObject` with what synthesis needs.

    Attributes:
        obj: The object.
        geometry: coal geometry of the real surface, used for every distance query:
            convex (signed distances) or, for a non-convex mesh, a BVH (unsigned).
        vertices, faces: The convex polyhedron, or a mesh's convex hull (supports,
            widths); None for sphere, box, cylinder.
        hull: For a non-convex mesh its convex hull as a ``coal.Convex`` (a lower
            bound of the distance to the mesh); None otherwise.
        pseudonormals: For a non-convex mesh, the sign of BVH distances; None otherwise.
        frame: For a mesh, its **own frame** (:func:`principal_frame`) as a pose (4, 4) in the
            object (file) frame: origin at the centre of mass, axes the principal axes of
            inertia. The candidates place and turn a mesh by this frame, so grasps do not
            depend on where or how the file puts its origin and axes. None otherwise (the
            primitives' frames are their own already).
    """

    obj: RigidObject
    geometry: coal.CollisionGeometry
    vertices: np.ndarray | None
    faces: np.ndarray | None
    hull: coal.Convex | None = None
    pseudonormals: PseudoNormals | None = None
    frame: np.ndarray | None = None

    @property
    def is_convex(self) -> bool:
        """True when :attr:`geometry` is convex (its distances are signed)."""
        return self.pseudonormals is None

    @property
    def mass(self) -> float:
        """The object's mass [kg]."""
        return float(cast(float, self.obj.mass))  # a float once the object is constructed

    @property
    def com(self) -> np.ndarray:
        """The object's centre of mass, shape=(3,) [m], object frame."""
        return np.asarray(self.obj.com, dtype=float)

    @property
    def max_radius(self) -> float:
        """The object's largest distance [m] from its centre of mass to its surface."""
        return float(self.obj.max_radius)

    @functools.cached_property
    def bound_radius(self) -> float:
        """Radius [m] of a sphere about :attr:`centre` that holds the object."""
        o = self.obj
        if isinstance(o, Sphere):
            return float(o.radius)
        if isinstance(o, Box):
            return float(np.linalg.norm(o.half_extents))
        if isinstance(o, Cylinder):
            return float(np.hypot(o.radius, 0.5 * o.height))
        return float(np.max(np.linalg.norm(self.vertices - self.centre, axis=1)))

    @functools.cached_property
    def own_faces(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Outward unit normals (k, 3) in :attr:`frame` and areas (k,) [m^2] of the faces of the convex hull.

        A box's six faces; a polyhedron's or a mesh's hull triangles merged by normal (those within
        :data:`FACE_TOL` of one another in :attr:`frame`, so a face split into triangles is one face
        however a file's rounding tilts them), sorted by normal (to :data:`FACE_DECIMALS`
        decimals): the same faces wherever the file puts the mesh (not always in the same order:
        two faces of a symmetric mesh may have normals that agree to that rounding). None for a
        sphere or a cylinder (no flat face a pinch can span but a cylinder's caps).
        """
        faces = self._hull_faces
        return None if faces is None else (faces[0], faces[1])

    @property
    def own_face_angles(self) -> np.ndarray | None:
        """The solid angle [sr] (k,) each face of :attr:`own_faces` subtends at the centre of mass."""
        faces = self._hull_faces
        return None if faces is None else faces[2]

    @functools.cached_property
    def own_face_offsets(self) -> np.ndarray | None:
        """The distance [m] (k,) of each face plane of :attr:`own_faces` from the centre of mass."""
        faces = self.own_faces
        return None if faces is None else self.own_supports(faces[0]) - faces[0] @ self.own_com

    @functools.cached_property
    def _hull_faces(self) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        o = self.obj
        if isinstance(o, Box):
            h = np.asarray(o.half_extents, dtype=float)
            areas = 4.0 * np.array([h[1] * h[2], h[0] * h[2], h[0] * h[1]])
            angles = np.array([_rectangle_angle(h[(i + 1) % 3], h[(i + 2) % 3], h[i]) for i in range(3)])
            return np.vstack([np.eye(3), -np.eye(3)]), np.r_[areas, areas], np.r_[angles, angles]
        if self.vertices is None or self.faces is None:
            return None
        t = self.vertices[self.faces]
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        area = 0.5 * np.linalg.norm(n, axis=1)
        keep = area > 0
        n = n[keep] / (2.0 * area[keep, None])
        n *= np.where(np.einsum("ij,ij->i", n, t[keep, 0] - self.vertices.mean(axis=0)) < 0, -1.0, 1.0)[:, None]
        if self.frame is not None:
            n = n @ self.frame[:3, :3]  # file frame -> own frame
        area = area[keep]
        angle = _triangle_angles(t[keep] - self.com)
        group = _chained_groups(n, FACE_TOL)
        total = np.bincount(group, weights=area)
        mean = np.stack([np.bincount(group, weights=area * n[:, j]) for j in range(3)], axis=1)
        mean = mean / np.linalg.norm(mean, axis=1, keepdims=True)
        key = np.round(mean, FACE_DECIMALS) + 0.0  # + 0.0: no -0
        order = np.lexsort(key.T[::-1])  # by x, then y, then z
        return mean[order], total[order], np.bincount(group, weights=angle)[order]

    @property
    def centre(self) -> np.ndarray:
        """shape=(3,) [m], object frame: the origin of :attr:`frame` (a mesh's COM), else 0."""
        return np.zeros(3) if self.frame is None else self.frame[:3, 3].copy()

    def own_pose(self, R: np.ndarray, origin: np.ndarray) -> np.ndarray:
        """The object pose (4, 4; object frame -> wrist) that puts :attr:`frame` at ``R``, ``origin``.

        ``R`` (3, 3) is the rotation and ``origin`` (3,) [m] the position in the wrist frame
        (the pose itself without a frame).
        """
        T = np.eye(4)
        if self.frame is None:
            T[:3, :3], T[:3, 3] = R, origin
            return T
        Rf = R @ self.frame[:3, :3].T
        T[:3, :3], T[:3, 3] = Rf, origin - Rf @ self.frame[:3, 3]
        return T

    def own_supports(self, U: np.ndarray) -> np.ndarray:
        """:meth:`supports` in :attr:`frame`: max over the object of u . x for each row u of ``U``.

        ``U`` is (k, 3), x in the object's own frame -> (k,) [m].
        """
        U = np.asarray(U, dtype=float)
        if self.frame is None:
            return self.supports(U)
        W = U @ self.frame[:3, :3].T
        return self.supports(W) - W @ self.frame[:3, 3]

    def own_support(self, u: np.ndarray) -> float:
        """:meth:`own_supports` of one direction ``u`` (3,)."""
        return (
            float(self.own_supports(np.asarray(u, dtype=float)[None])[0]) if self.frame is not None else self.support(u)
        )

    @property
    def own_com(self) -> np.ndarray:
        """The centre of mass in :attr:`frame` (0 for a mesh), shape=(3,) [m]."""
        if self.frame is None:
            return self.com
        return self.frame[:3, :3].T @ (self.com - self.frame[:3, 3])

    def support(self, u: np.ndarray) -> float:
        """Max over the object of u . x [m], for a direction ``u`` (3,) in the object frame."""
        o = self.obj
        if isinstance(o, Sphere):
            return float(o.radius * np.linalg.norm(u))
        if isinstance(o, Box):
            return float(np.abs(u) @ np.asarray(o.half_extents))
        if isinstance(o, Cylinder):
            return float(o.radius * np.hypot(u[0], u[1]) + 0.5 * o.height * abs(u[2]))
        return float(np.max(self.vertices @ u))

    def supports(self, U: np.ndarray) -> np.ndarray:
        """:meth:`support` along each row of ``U`` (k, 3), object frame -> (k,) [m]."""
        U = np.asarray(U, dtype=float)
        o = self.obj
        if isinstance(o, Sphere):
            return o.radius * np.linalg.norm(U, axis=1)
        if isinstance(o, Box):
            return np.abs(U) @ np.asarray(o.half_extents)
        if isinstance(o, Cylinder):
            return o.radius * np.hypot(U[:, 0], U[:, 1]) + 0.5 * o.height * np.abs(U[:, 2])
        return np.max(U @ cast(np.ndarray, self.vertices).T, axis=1)  # a polyhedron's

    def min_width(self) -> float:
        """Width [m] of the object across its thinnest face direction.

        Exact for sphere, box, cylinder; over the face normals for polyhedra.
        """
        o = self.obj
        if isinstance(o, Sphere):
            return 2.0 * o.radius
        if isinstance(o, Box):
            return float(2.0 * min(o.half_extents))
        if isinstance(o, Cylinder):
            return float(min(2.0 * o.radius, o.height))
        polyhedron = cast(np.ndarray, self.vertices), cast(np.ndarray, self.faces)
        return float(np.min(face_widths(*polyhedron)))  # exact, without a (vertices x faces) array


def object_model(spec: RigidObject | Mapping[str, Any]) -> ObjectModel:
    """An :class:`ObjectModel` from a :func:`~fivehand.objects.make_object` spec or an object."""
    obj = spec if isinstance(spec, RigidObject) else make_object(spec)
    if isinstance(obj, Box):
        return ObjectModel(obj, box_convex(obj.half_extents), None, None)
    if isinstance(obj, (Sphere, Cylinder)):
        return ObjectModel(obj, obj.collision_geometry(), None, None)
    if isinstance(obj, MeshObject):
        hull = obj.mesh.convex_hull
        v, f = np.array(hull.vertices, dtype=float), np.array(hull.faces, dtype=np.int64)
        frame = principal_frame(obj)
        if obj.is_convex:
            return ObjectModel(obj, coal_convex(v, f), v, f, frame=frame)
        return ObjectModel(obj, obj.bvh(), v, f, coal_convex(v, f), obj.pseudonormals(), frame)
    poly = cast("Pyramid | TriangularPrism", obj)  # make_object's other kinds
    v, f = np.asarray(poly.vertices, dtype=float), np.asarray(poly.faces, dtype=np.int64)
    return ObjectModel(obj, coal_convex(v, f), v, f)


def principal_frame(obj: MeshObject) -> np.ndarray:
    """A mesh's own frame as a pose (4, 4) in its file frame.

    Origin at the centre of mass, axes the principal axes of inertia (smallest moment first),
    each axis pointing to the side where the vertices' third moment along it is positive, the
    third axis x cross y.

    The same mesh moved and turned in its file gets the same frame, moved and turned with it
    (up to round-off). Where that is ambiguous (equal principal moments, or a third moment of
    zero: a symmetric object) the axes follow the file's within the ambiguity, and grasps are
    the same only up to the object's symmetry.
    """
    mesh = obj.mesh
    com = np.asarray(mesh.center_mass, dtype=float)
    inertia = np.asarray(mesh.moment_inertia, dtype=float)
    _, E = np.linalg.eigh(0.5 * (inertia + inertia.T))
    X = (np.asarray(obj.vertices, dtype=float) - com) @ E
    skew = np.sum(X**3, axis=0)
    scale = np.sum(np.abs(X) ** 3, axis=0)
    E = E * np.where(skew < -1e-9 * scale, -1.0, 1.0)
    E[:, 2] = np.cross(E[:, 0], E[:, 1])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = E, com
    return T

"""The object as the synthesiser sees it: coal geometry, outward normals, support, width.

All quantities are in the object's own frame [m] unless a pose is given.
Normals at surface points come in closed form (sphere, box, cylinder) or from
the faces of the convex polyhedron (pyramid, prism, mesh hull). A non-convex
mesh is handled through its convex hull: grasps of it are synthesised and
verified on the hull (coal's BVH reports 0, not a depth, on overlap).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import coal
import numpy as np

from ..objects import Box, Cylinder, MeshObject, RigidObject, Sphere, make_object
from ..objects.polyhedron import coal_convex


@dataclass(frozen=True, eq=False)
class ObjectModel:
    """A :class:`~fivehand.objects.RigidObject` with what synthesis needs.

    Attributes:
        obj: The object.
        geometry: coal geometry used for every distance query (a convex one).
        vertices, faces: The convex polyhedron (None for sphere, box, cylinder).
        is_cylinder: True for a cylinder (sphere-cylinder pairs go through GJK).
    """

    obj: RigidObject
    geometry: coal.CollisionGeometry
    vertices: np.ndarray | None
    faces: np.ndarray | None
    is_cylinder: bool

    @property
    def mass(self) -> float:
        return float(self.obj.mass)

    @property
    def com(self) -> np.ndarray:
        return np.asarray(self.obj.com, dtype=float)

    @property
    def max_radius(self) -> float:
        return float(self.obj.max_radius)

    def normals(self, points: np.ndarray) -> np.ndarray:
        """Unit outward normals at surface ``points`` (k, 3) [m], object frame -> (k, 3)."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        o = self.obj
        if isinstance(o, Sphere):
            return p / np.linalg.norm(p, axis=1, keepdims=True)
        if isinstance(o, Box):
            h = np.asarray(o.half_extents)
            axis = np.argmax(np.abs(p) / h, axis=1)
            n = np.zeros_like(p)
            rows = np.arange(len(p))
            n[rows, axis] = np.sign(p[rows, axis])
            return n
        if isinstance(o, Cylinder):
            rho = np.hypot(p[:, 0], p[:, 1])
            side = (o.radius - rho) <= (0.5 * o.height - np.abs(p[:, 2]))
            n = np.zeros_like(p)
            safe = np.maximum(rho, 1e-12)
            n[side, 0], n[side, 1] = p[side, 0] / safe[side], p[side, 1] / safe[side]
            n[~side, 2] = np.sign(p[~side, 2])
            return n
        v = self.vertices[self.faces]
        fn = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        fn /= np.linalg.norm(fn, axis=1, keepdims=True)
        d = np.einsum("ij,ij->i", fn, v[:, 0])
        return fn[np.argmax(p @ fn.T - d, axis=1)]

    @functools.cached_property
    def bound_radius(self) -> float:
        """Radius [m] of a sphere about the object frame's origin that holds the object."""
        o = self.obj
        if isinstance(o, Sphere):
            return float(o.radius)
        if isinstance(o, Box):
            return float(np.linalg.norm(o.half_extents))
        if isinstance(o, Cylinder):
            return float(np.hypot(o.radius, 0.5 * o.height))
        return float(np.max(np.linalg.norm(self.vertices, axis=1)))

    def support(self, u: np.ndarray) -> float:
        """max over the object of u . x [m], for a direction ``u`` (3,) in the object frame."""
        o = self.obj
        if isinstance(o, Sphere):
            return float(o.radius * np.linalg.norm(u))
        if isinstance(o, Box):
            return float(np.abs(u) @ np.asarray(o.half_extents))
        if isinstance(o, Cylinder):
            return float(o.radius * np.hypot(u[0], u[1]) + 0.5 * o.height * abs(u[2]))
        return float(np.max(self.vertices @ u))

    def min_width(self) -> float:
        """Width [m] of the object across its thinnest face direction (exact for
        sphere, box, cylinder; over the face normals for polyhedra)."""
        o = self.obj
        if isinstance(o, Sphere):
            return 2.0 * o.radius
        if isinstance(o, Box):
            return float(2.0 * min(o.half_extents))
        if isinstance(o, Cylinder):
            return float(min(2.0 * o.radius, o.height))
        v = self.vertices[self.faces]
        fn = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        fn /= np.linalg.norm(fn, axis=1, keepdims=True)
        proj = self.vertices @ fn.T
        return float(np.min(proj.max(axis=0) - proj.min(axis=0)))


def object_model(spec) -> ObjectModel:
    """An :class:`ObjectModel` from a :func:`~fivehand.objects.make_object` spec or an object."""
    obj = spec if isinstance(spec, RigidObject) else make_object(spec)
    if isinstance(obj, (Sphere, Box, Cylinder)):
        return ObjectModel(obj, obj.collision_geometry(), None, None, isinstance(obj, Cylinder))
    if isinstance(obj, MeshObject):
        hull = obj._mesh.convex_hull
        v, f = np.array(hull.vertices, dtype=float), np.array(hull.faces, dtype=np.int64)
    else:
        v, f = np.asarray(obj.vertices, dtype=float), np.asarray(obj.faces, dtype=np.int64)
    return ObjectModel(obj, coal_convex(v, f), v, f, False)

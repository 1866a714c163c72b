"""Right triangular prism: a triangle in the xy plane extruded along z."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, cast

import coal
import numpy as np

from .._util.errors import InvalidParameter
from .._util.validation import positive_number, real_number
from .base import RigidObject, SurfaceSamples, farthest_distance, positive_vector, sample_count
from .polyhedron import coal_convex, sample_triangles

#: Smallest triangle area accepted [m^2] (1 mm^2): below, the triangle is degenerate.
MIN_TRIANGLE_AREA = 1e-6


def _cross2(u: np.ndarray, v: np.ndarray) -> float:
    """Z component of the cross product of two plane vectors."""
    return float(u[0] * v[1] - u[1] * v[0])


def triangle_from_sides(a: float, b: float, c: float) -> np.ndarray:
    """Vertices shape=(3, 2) [m] of the triangle with sides ``a = |BC|, b = |CA|, c = |AB|``.

    A at the origin, B on +x, C above; counter-clockwise. The caller checks the
    triangle inequality.
    """
    x = (b * b + c * c - a * a) / (2.0 * c)
    return np.array([[0.0, 0.0], [c, 0.0], [x, math.sqrt(max(b * b - x * x, 0.0))]])


@dataclass(frozen=True)
class TriangularPrism(RigidObject):
    """Prism of cross-section ``triangle`` (3 vertices (x, y) [m]) and ``length`` L [m].

    It spans ``z in [-L/2, L/2]``. The vertices are stored counter-clockwise
    (a clockwise triangle is reordered). Volume ``area * L``; COM at
    ``(centroid_x, centroid_y, 0)``; max radius
    ``sqrt(max_i |v_i - centroid|^2 + (L/2)^2)``. Build from side lengths with
    :meth:`from_sides` (the triangle's centroid is then at the origin).
    """

    triangle: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]
    length: float

    @classmethod
    def from_sides(cls, sides: Any, length: Any, **mass_or_density: Any) -> TriangularPrism:
        """Prism whose triangle has side lengths ``sides`` = (a, b, c) [m], centroid at the origin."""
        a, b, c = positive_vector("sides", sides, 3)
        if not (a < b + c and b < c + a and c < a + b):
            raise InvalidParameter(
                "sides", list(sides), "three lengths > 0 m where each is less than the sum of the other two"
            )
        tri = triangle_from_sides(a, b, c)
        tri -= tri.mean(axis=0)
        triangle = cast("tuple[tuple[float, float], tuple[float, float], tuple[float, float]]", tuple(map(tuple, tri)))
        return cls(triangle=triangle, length=length, **mass_or_density)

    def _validate(self) -> None:
        tri = self.triangle
        allowed = "3 vertices (x, y) [m] of a triangle of area >= 1 mm^2"
        if isinstance(tri, (str, bytes)) or not hasattr(tri, "__len__") or len(tri) != 3:
            raise InvalidParameter("triangle", tri, allowed)
        rows = []
        for i, v in enumerate(tri):
            if isinstance(v, (str, bytes)) or not hasattr(v, "__len__") or len(v) != 2:
                raise InvalidParameter(f"triangle[{i}]", v, "a vertex (x, y) [m]")
            rows.append([real_number(f"triangle[{i}][{j}]", x) for j, x in enumerate(v)])
        t = np.array(rows)
        cross = _cross2(t[1] - t[0], t[2] - t[0])
        if abs(cross) / 2.0 < MIN_TRIANGLE_AREA:
            raise InvalidParameter("triangle", tri, allowed, hint="the vertices are (nearly) collinear")
        if cross < 0.0:
            t = t[[0, 2, 1]]
        object.__setattr__(self, "triangle", tuple(tuple(float(x) for x in v) for v in t))
        object.__setattr__(self, "length", positive_number("length", self.length, "m"))

    @property
    def area(self) -> float:
        """Cross-section area [m^2]."""
        t = np.asarray(self.triangle)
        return 0.5 * _cross2(t[1] - t[0], t[2] - t[0])

    @property
    def vertices(self) -> np.ndarray:
        """shape=(6, 3) [m]: the triangle at z = -L/2, then at z = +L/2."""
        t = np.asarray(self.triangle)
        half = 0.5 * self.length
        return np.vstack([np.column_stack([t, np.full(3, -half)]), np.column_stack([t, np.full(3, half)])])

    @property
    def faces(self) -> np.ndarray:
        """shape=(8, 3): two caps and three rectangles of two triangles, wound outward."""
        caps = [[0, 2, 1], [3, 4, 5]]
        sides = []
        for i in range(3):
            j = (i + 1) % 3
            sides += [[i, j, j + 3], [i, j + 3, i + 3]]
        return np.array(caps + sides)

    @property
    def volume(self) -> float:
        """Volume [m^3]."""
        return self.area * self.length

    @property
    def com(self) -> np.ndarray:
        """Centre of mass, shape=(3,) [m]."""
        return np.append(np.mean(self.triangle, axis=0), 0.0)

    @property
    def max_radius(self) -> float:
        """Largest distance [m] from the centre of mass to a surface point."""
        return farthest_distance(self.vertices, self.com)

    def collision_geometry(self) -> coal.Convex:
        """``coal.Convex`` of :attr:`vertices` and :attr:`faces`."""
        return coal_convex(self.vertices, self.faces)

    def surface_points(self, n: int, seed: int | None = 0) -> SurfaceSamples:
        """``n`` points uniform in area on the caps and sides, with outward normals."""
        return sample_triangles(self.vertices, self.faces, sample_count(n), np.random.default_rng(seed))

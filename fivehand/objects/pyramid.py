"""The paper's pyramidal object: a right pyramid on a square base."""

from __future__ import annotations

import math
from dataclasses import dataclass

import coal
import numpy as np

from .._util.validation import positive_number
from .base import RigidObject, SurfaceSamples, farthest_distance, sample_count
from .polyhedron import coal_convex, sample_triangles


@dataclass(frozen=True)
class Pyramid(RigidObject):
    """Square-base pyramid (seed paper, section 5.2, the "pyramidal object").

    The base, of side ``base_side`` b [m], lies in the plane z = 0 centred on
    the z axis with edges along x and y; the apex is at ``(0, 0, height)``.
    Volume ``b^2 h / 3``; COM at ``(0, 0, h/4)``; max radius
    ``max(3h/4, sqrt(b^2/2 + h^2/16))`` (to the apex or a base corner).
    """

    base_side: float
    height: float

    def _validate(self) -> None:
        object.__setattr__(self, "base_side", positive_number("base_side", self.base_side, "m"))
        object.__setattr__(self, "height", positive_number("height", self.height, "m"))

    @property
    def vertices(self) -> np.ndarray:
        """shape=(5, 3) [m]: four base corners counter-clockwise seen from +z, then the apex."""
        s = 0.5 * self.base_side
        return np.array([[s, s, 0.0], [-s, s, 0.0], [-s, -s, 0.0], [s, -s, 0.0], [0.0, 0.0, self.height]])

    @property
    def faces(self) -> np.ndarray:
        """shape=(6, 3): two base triangles and four sides, wound outward."""
        return np.array([[0, 2, 1], [0, 3, 2], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])

    @property
    def volume(self) -> float:
        """Volume [m^3]."""
        return self.base_side**2 * self.height / 3.0

    @property
    def com(self) -> np.ndarray:
        """Centre of mass, shape=(3,) [m]."""
        return np.array([0.0, 0.0, 0.25 * self.height])

    @property
    def max_radius(self) -> float:
        """Largest distance [m] from the centre of mass to a surface point."""
        return farthest_distance(self.vertices, self.com)

    @property
    def side_angle(self) -> float:
        """Angle [rad] between a side face and the base."""
        return math.atan2(self.height, 0.5 * self.base_side)

    def collision_geometry(self) -> coal.Convex:
        """``coal.Convex`` of :attr:`vertices` and :attr:`faces`."""
        return coal_convex(self.vertices, self.faces)

    def surface_points(self, n: int, seed: int | None = 0) -> SurfaceSamples:
        """``n`` points uniform in area on the base and the four sides, with outward normals."""
        return sample_triangles(self.vertices, self.faces, sample_count(n), np.random.default_rng(seed))

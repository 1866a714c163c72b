"""Rectangular box centred on its own frame, edges along the axes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import coal
import numpy as np

from .base import RigidObject, SurfaceSamples, positive_vector, sample_count


@dataclass(frozen=True)
class Box(RigidObject):
    """Box with half extents ``(a, b, c)`` [m]: it spans ``[-a, a] x [-b, b] x [-c, c]``.

    COM at the origin; volume ``8abc``; max radius ``sqrt(a^2 + b^2 + c^2)``.
    Build from full side lengths with :meth:`from_size`.
    """

    half_extents: tuple[float, float, float]

    @classmethod
    def from_size(cls, size: Any, **mass_or_density: Any) -> Box:
        """Box with full side lengths ``size`` shape=(3,) [m]."""
        sides = positive_vector("size", size, 3)
        return cls(half_extents=cast("tuple[float, float, float]", tuple(0.5 * s for s in sides)), **mass_or_density)

    def _validate(self) -> None:
        object.__setattr__(self, "half_extents", positive_vector("half_extents", self.half_extents, 3))

    @property
    def size(self) -> np.ndarray:
        """Full side lengths shape=(3,) [m]."""
        return 2.0 * np.asarray(self.half_extents)

    @property
    def volume(self) -> float:
        """Volume [m^3]."""
        return float(np.prod(self.size))

    @property
    def com(self) -> np.ndarray:
        """Centre of mass, shape=(3,) [m]."""
        return np.zeros(3)

    @property
    def max_radius(self) -> float:
        """Largest distance [m] from the centre of mass to a surface point (a corner)."""
        return float(np.linalg.norm(self.half_extents))

    def collision_geometry(self) -> coal.Box:
        """``coal.Box`` (which takes full side lengths)."""
        return coal.Box(*self.size)

    def surface_points(self, n: int, seed: int | None = 0) -> SurfaceSamples:
        """``n`` points uniform in area on the six faces, with outward normals."""
        n = sample_count(n)
        rng = np.random.default_rng(seed)
        h = np.asarray(self.half_extents)
        # face k (axis k // 2, sign +/-) has area 4 * prod(h) / h[axis]
        face_area = np.repeat(np.prod(h) / h, 2)
        face = rng.choice(6, size=n, p=face_area / face_area.sum())
        axis, sign = face // 2, np.where(face % 2 == 0, 1.0, -1.0)
        points = rng.uniform(-h, h, size=(n, 3))
        rows = np.arange(n)
        points[rows, axis] = sign * h[axis]
        normals = np.zeros((n, 3))
        normals[rows, axis] = sign
        return SurfaceSamples(points, normals)

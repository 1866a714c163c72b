"""Sphere centred on its own frame."""

from __future__ import annotations

import math
from dataclasses import dataclass

import coal
import numpy as np

from .._util.validation import positive_number
from .base import RigidObject, SurfaceSamples, sample_count


@dataclass(frozen=True)
class Sphere(RigidObject):
    """Sphere of ``radius`` r [m]; COM at the origin, volume ``4/3 pi r^3``, max radius r."""

    radius: float

    def _validate(self) -> None:
        object.__setattr__(self, "radius", positive_number("radius", self.radius, "m"))

    @property
    def volume(self) -> float:
        """Volume [m^3]."""
        return 4.0 / 3.0 * math.pi * self.radius**3

    @property
    def com(self) -> np.ndarray:
        """Centre of mass, shape=(3,) [m]."""
        return np.zeros(3)

    @property
    def max_radius(self) -> float:
        """Largest distance [m] from the centre of mass to a surface point."""
        return self.radius

    def collision_geometry(self) -> coal.Sphere:
        """``coal.Sphere(radius)``, centred."""
        return coal.Sphere(self.radius)

    def surface_points(self, n: int, seed: int | None = 0) -> SurfaceSamples:
        """``n`` points uniform on the sphere (normalised Gaussians), with outward normals."""
        n = sample_count(n)
        g = np.random.default_rng(seed).standard_normal((n, 3))
        normals = g / np.linalg.norm(g, axis=1, keepdims=True)
        return SurfaceSamples(self.radius * normals, normals)

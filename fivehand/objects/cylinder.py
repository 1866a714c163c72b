"""Solid circular cylinder centred on its own frame, axis along z."""

from __future__ import annotations

import math
from dataclasses import dataclass

import coal
import numpy as np

from .._util.validation import positive_number
from .base import RigidObject, SurfaceSamples, sample_count


@dataclass(frozen=True)
class Cylinder(RigidObject):
    """Cylinder of ``radius`` r and ``height`` h [m], spanning ``z in [-h/2, h/2]``.

    COM at the origin; volume ``pi r^2 h``; max radius ``sqrt(r^2 + (h/2)^2)``
    (to a rim point).
    """

    radius: float
    height: float

    def _validate(self) -> None:
        object.__setattr__(self, "radius", positive_number("radius", self.radius, "m"))
        object.__setattr__(self, "height", positive_number("height", self.height, "m"))

    @property
    def volume(self) -> float:
        """Volume [m^3]."""
        return math.pi * self.radius**2 * self.height

    @property
    def com(self) -> np.ndarray:
        """Centre of mass, shape=(3,) [m]."""
        return np.zeros(3)

    @property
    def max_radius(self) -> float:
        """Largest distance [m] from the centre of mass to a surface point."""
        return math.hypot(self.radius, 0.5 * self.height)

    def collision_geometry(self) -> coal.Cylinder:
        """``coal.Cylinder(radius, height)``, centred, axis z.

        Caveat (coal 3.0): coal's dedicated sphere-cylinder routine reports the
        depth of a sphere whose centre is inside the cylinder as the radial depth
        only, ignoring the caps (too deep near a cap); other shape pairs go
        through GJK/EPA and are exact.
        """
        return coal.Cylinder(self.radius, self.height)

    def surface_points(self, n: int, seed: int | None = 0) -> SurfaceSamples:
        """``n`` points uniform in area on the side and the two caps, with outward normals."""
        n = sample_count(n)
        rng = np.random.default_rng(seed)
        r, half = self.radius, 0.5 * self.height
        side, cap = 2.0 * math.pi * r * self.height, math.pi * r**2
        part = rng.choice(3, size=n, p=np.array([side, cap, cap]) / (side + 2.0 * cap))
        theta = rng.uniform(0.0, 2.0 * math.pi, n)
        # on a cap, radius sqrt(u) * r is uniform in area
        rho = np.where(part == 0, r, r * np.sqrt(rng.random(n)))
        z = np.where(part == 0, rng.uniform(-half, half, n), np.where(part == 1, half, -half))
        points = np.column_stack([rho * np.cos(theta), rho * np.sin(theta), z])
        normals = np.where(
            (part == 0)[:, None],
            np.column_stack([np.cos(theta), np.sin(theta), np.zeros(n)]),
            np.column_stack([np.zeros(n), np.zeros(n), np.where(part == 1, 1.0, -1.0)]),
        )
        return SurfaceSamples(points, normals)

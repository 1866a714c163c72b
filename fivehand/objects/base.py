"""Common base of the graspable rigid objects: mass, centre of mass, max radius.

Every object is a frozen dataclass in its own frame (metres, kilograms). Its
mass is either given (``mass`` [kg]) or the product of a uniform ``density``
[kg/m^3] and its volume; after construction both attributes hold floats.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple, cast

import numpy as np

from .._util.errors import InvalidParameter
from .._util.validation import positive_number


class SurfaceSamples(NamedTuple):
    """Points sampled on an object's surface, in the object frame.

    Attributes:
        points: shape=(n, 3) [m], on the surface.
        normals: shape=(n, 3), unit outward normals at ``points``.
    """

    points: np.ndarray
    normals: np.ndarray


def resolve_mass(mass: Any, density: Any, volume: float) -> tuple[float, float]:
    """``(mass [kg], density [kg/m^3])`` from exactly one of them and ``volume`` [m^3]."""
    if mass is None and density is None:
        raise InvalidParameter("mass", None, "a mass > 0 kg, or a density > 0 kg/m^3", hint="give one of them")
    if mass is not None and density is not None:
        raise InvalidParameter("density", density, "unset when a mass is given", hint="give mass or density, not both")
    if mass is not None:
        m = positive_number("mass", mass, "kg")
        return m, m / volume
    rho = positive_number("density", density, "kg/m^3")
    return rho * volume, rho


def sample_count(n: Any) -> int:
    """``n`` as an int >= 1 (the number of surface samples)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InvalidParameter("n", n, "an integer >= 1")
    return int(n)


def farthest_distance(points: np.ndarray, com: np.ndarray) -> float:
    """Largest distance [m] from ``com`` shape=(3,) to ``points`` shape=(k, 3)."""
    return float(np.max(np.linalg.norm(np.asarray(points) - com, axis=1)))


def positive_vector(name: str, value: Any, size: int, unit: str = "m") -> tuple[float, ...]:
    """``value`` as a tuple of ``size`` finite floats > 0; entries are named ``name[i]``."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != size:
        raise InvalidParameter(name, value, f"{size} numbers > 0 {unit}")
    return tuple(positive_number(f"{name}[{i}]", v, unit) for i, v in enumerate(value))


@dataclass(frozen=True, kw_only=True)
class RigidObject:
    """A rigid, uniformly dense object in its own frame.

    Subclasses define ``volume`` [m^3], ``com`` shape=(3,) [m], ``max_radius`` [m]
    (largest distance from the COM to a surface point: the torque length rho of
    grasp wrenches, GraspIt convention), ``collision_geometry()`` (a ``coal``
    geometry in the object frame) and ``surface_points(n, seed)``
    (:class:`SurfaceSamples`); they check their dimensions in ``_validate``.

    Attributes:
        mass: [kg], > 0. Given, or ``density * volume``.
        density: [kg/m^3], > 0. Given, or ``mass / volume``.
    """

    mass: float | None = None
    density: float | None = None

    def __post_init__(self) -> None:
        self._validate()
        m, rho = resolve_mass(self.mass, self.density, self.volume)
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "density", rho)

    def _validate(self) -> None:  # pragma: no cover - every subclass overrides
        raise NotImplementedError

    @property
    def volume(self) -> float:  # pragma: no cover
        """Volume [m^3]."""
        raise NotImplementedError

    @property
    def com(self) -> np.ndarray:  # pragma: no cover
        """Centre of mass, shape=(3,) [m], in the object frame."""
        raise NotImplementedError

    @property
    def max_radius(self) -> float:  # pragma: no cover
        """Largest distance [m] from the centre of mass to a surface point."""
        raise NotImplementedError

    def collision_geometry(self) -> Any:  # pragma: no cover
        """The object as a ``coal`` collision geometry in the object frame."""
        raise NotImplementedError

    def surface_points(self, n: int, seed: int | None = 0) -> SurfaceSamples:  # pragma: no cover
        """``n`` points on the surface with outward normals (:class:`SurfaceSamples`), seeded by ``seed``."""
        raise NotImplementedError

    def weight(self, g: float = 9.81) -> float:
        """Weight [N] under gravity of magnitude ``g`` [m/s^2]."""
        # __post_init__ has set mass to a float
        return cast(float, self.mass) * g

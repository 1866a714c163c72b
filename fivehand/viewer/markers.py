"""Placements of the markers the viewer draws: arrows, cones, points.

Pure numpy, no meshcat: meshcat's ``Cylinder`` (and a cone, a cylinder with
one radius 0) runs along its local **y** axis, centred on its origin, so every
marker is a length plus a 4x4 transform taking local y to a direction.

Conventions, in the frame of the scene (the wrist frame) [m]:

* a force arrow *ends* at its contact point, with the head there: it shows the
  finger pushing on the object; its length is ``scale * |f|``;
* a friction cone has its apex at the contact point and opens away from the
  object (along ``-n``, ``n`` pointing into the object), half-angle
  ``atan(mu)``: a force lies in its friction cone exactly when its arrow lies
  inside the drawn cone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from .._util.validation import number_in_range, positive_number

#: Fraction of an arrow's length taken by its head.
HEAD_FRACTION = 0.25


def points_array(name: str, value: npt.ArrayLike, n: int | None = None) -> np.ndarray:
    """``value`` as a finite float array of shape (N, 3) (N = ``n`` if given)."""
    a = np.asarray(value, dtype=float)
    if a.ndim == 1 and a.shape == (3,):
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != 3 or (n is not None and a.shape[0] != n):
        want = f"({n if n is not None else 'N'}, 3)"
        raise InvalidParameter(f"{name}.shape", a.shape, want)
    if not np.all(np.isfinite(a)):
        raise InvalidParameter(name, a.tolist(), "finite coordinates")
    return a


def y_to(direction: np.ndarray) -> np.ndarray:
    """Rotation matrix (3, 3) taking the unit y axis to unit ``direction``."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    y = np.array([0.0, 1.0, 0.0])
    c = float(y @ d)
    if c < -1.0 + 1e-12:  # y -> -y: half turn about x
        return np.diag([1.0, -1.0, -1.0])
    v = np.cross(y, d)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1.0 + c)


def placement(rotation: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """4x4 homogeneous transform from a rotation (3, 3) and a translation (3,)."""
    T = np.eye(4)
    T[:3, :3] = rotation
    T[:3, 3] = centre
    return T


@dataclass(frozen=True)
class Segment:
    """A y-axis marker: ``length`` [m], radii at its +y / -y ends [m], ``transform`` 4x4."""

    length: float
    radius_top: float
    radius_bottom: float
    transform: np.ndarray


def arrow(head: np.ndarray, vector: np.ndarray, radius: float) -> tuple[Segment, Segment]:
    """Shaft and head of an arrow ending at ``head`` (3,) along ``vector`` (3,) [m].

    The whole arrow is ``|vector|`` long; its head takes :data:`HEAD_FRACTION`.
    """
    head = np.asarray(head, dtype=float)
    vector = np.asarray(vector, dtype=float)
    length = float(np.linalg.norm(vector))
    if length <= 0.0:
        raise InvalidParameter("arrow length", length, "> 0 m")
    R = y_to(vector)
    u = vector / length
    tail = head - vector
    head_len = HEAD_FRACTION * length
    shaft_len = length - head_len
    shaft = Segment(shaft_len, radius, radius, placement(R, tail + u * shaft_len / 2))
    tip = Segment(head_len, 0.0, 2.5 * radius, placement(R, head - u * head_len / 2))
    return shaft, tip


def friction_cone(apex: np.ndarray, normal: np.ndarray, mu: float, height: float) -> Segment:
    """Friction cone at ``apex`` (3,), opening along ``-normal``, ``height`` [m] deep.

    Args:
        apex: The cone's apex, the contact point (3,) [m].
        normal: Contact normal into the object, shape (3,), any length > 0.
        mu: Coulomb friction coefficient, in [0, 10]; radius = ``mu * height``.
        height: The cone's depth [m], > 0.
    """
    mu = number_in_range("mu", mu, 0.0, 10.0)
    height = positive_number("cone height", height, "m")
    n = np.asarray(normal, dtype=float)
    if not np.linalg.norm(n) > 0:
        raise InvalidParameter("normal", n.tolist(), "a non-zero vector")
    out = -n / np.linalg.norm(n)
    # local +y points away from the apex: the wide end is the top.
    return Segment(height, mu * height, 0.0, placement(y_to(out), np.asarray(apex) + out * height / 2))

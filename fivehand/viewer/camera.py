"""Where the viewer's camera stands: named views and framing a bounding box.

Pure numpy, no meshcat. meshcat's camera orbits the origin of its scene with
the scene's z axis up the screen; :class:`~fivehand.viewer.Scene` therefore
keeps the camera on the scene's +x axis at distance ``distance`` and moves the
drawing instead: :meth:`CameraPose.scene_transform` turns the wrist frame so
that the view's direction points at the camera and its "up" up the screen,
with the target at the origin.

Named views (docs/conventions.md, "Viewer camera"), in the wrist frame of a
right hand; a left hand mirrors y, so ``side`` stays the thumb side:

==========  ============================================  ======================
view        the camera looks from                          up on the screen
==========  ============================================  ======================
``front``   the palm side (-z): the palm faces you         the fingers (+x)
``side``    the thumb side (+y)                            the back (+z)
``top``     the back of the hand (+z)                      the fingers (+x)
``iso``     the palm and little-finger side, 3/4 view      the back (+z)
==========  ============================================  ======================

:func:`frame_box` picks the distance at which every corner of a box fits the
field of view (vertical :data:`FIELD_OF_VIEW_DEG`, frames at least
:data:`ASPECT` wide), with :data:`MARGIN` to spare.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._util.validation import choice

#: The named views, default first in the docs' order.
VIEWS: tuple[str, ...] = ("front", "side", "top", "iso")
DEFAULT_VIEW = "iso"
#: Vertical field of view of the camera [deg] (set on meshcat's camera).
FIELD_OF_VIEW_DEG = 50.0
#: Narrowest frame (width / height) the framing fits; wider frames show more around it.
ASPECT = 4.0 / 3.0
#: Factor on the box's extent in the frame: 1.15 leaves about 7 % free at each edge.
MARGIN = 1.15
#: Smallest camera distance [m] (a box of one point still gets a sensible view).
MIN_DISTANCE = 0.05

#: ``view: (direction from the target toward the camera, up)`` in a right hand's wrist frame.
_VIEWS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "front": ((0.0, 0.0, -1.0), (1.0, 0.0, 0.0)),
    "side": ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
    "top": ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0)),
    "iso": ((0.1, -0.7, -0.7), (0.0, 0.0, 1.0)),
}


@dataclass(frozen=True, eq=False)
class CameraPose:
    """A camera looking at ``target`` (3,) [m] from ``distance`` [m].

    Attributes:
        rotation: (3, 3) rotation from the wrist frame to the screen frame
            (x toward the camera, y right, z up the screen).
        target: The point looked at, wrist frame [m].
        distance: Camera to target [m].
    """

    rotation: np.ndarray
    target: np.ndarray
    distance: float

    def scene_transform(self) -> np.ndarray:
        """4x4 transform of the drawing: wrist frame -> scene, the target at the origin."""
        T = np.eye(4)
        T[:3, :3] = self.rotation
        T[:3, 3] = -self.rotation @ self.target
        return T

    @property
    def direction(self) -> np.ndarray:
        """Unit vector from the target toward the camera, wrist frame."""
        return self.rotation[0].copy()

    @property
    def eye(self) -> np.ndarray:
        """The camera's position in the wrist frame [m]."""
        return self.target + self.distance * self.direction


def look_rotation(direction: npt.ArrayLike, up: npt.ArrayLike) -> np.ndarray:
    """Rotation (3, 3) taking ``direction`` to +x (toward the camera) and ``up`` (made normal to it) to +z."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    u = np.asarray(up, dtype=float)
    u = u - (u @ d) * d
    if np.linalg.norm(u) < 1e-9:  # up along the view: any normal will do
        u = np.cross(d, [1.0, 0.0, 0.0] if abs(d[0]) < 0.9 else [0.0, 1.0, 0.0])
    u = u / np.linalg.norm(u)
    return np.array([d, np.cross(u, d), u])


def view_rotation(view: str, left: bool = False) -> np.ndarray:
    """The rotation of a named view (see module doc); ``left`` mirrors it for a left hand."""
    direction, up = _VIEWS[choice("camera", view, VIEWS)]
    mirror = np.array([1.0, -1.0 if left else 1.0, 1.0])
    return look_rotation(mirror * direction, mirror * up)


def fit_distance(
    rotation: np.ndarray,
    target: np.ndarray,
    points: np.ndarray,
    fov_deg: float = FIELD_OF_VIEW_DEG,
    aspect: float = ASPECT,
    margin: float = MARGIN,
) -> float:
    """The camera distance [m] at which every point (N, 3) lies inside the view, with ``margin``.

    A point at screen coordinates (a toward the camera, b right, v up) relative
    to the target is inside when ``|v| <= (D - a) tan(fov/2)`` and
    ``|b| <= (D - a) aspect tan(fov/2)``.
    """
    s = (np.asarray(points, dtype=float) - target) @ rotation.T
    if len(s) == 0:
        return MIN_DISTANCE
    tv = math.tan(math.radians(fov_deg) / 2)
    need = s[:, 0] + margin * np.maximum(np.abs(s[:, 2]) / tv, np.abs(s[:, 1]) / (aspect * tv))
    return max(MIN_DISTANCE, float(need.max()))


def box_corners(lo: npt.ArrayLike, hi: npt.ArrayLike) -> np.ndarray:
    """The 8 corners (8, 3) of the axis-aligned box [lo, hi]."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    return np.array([[(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]] for i in (0, 1) for j in (0, 1) for k in (0, 1)])


def frame_box(
    lo: npt.ArrayLike, hi: npt.ArrayLike, view: str = DEFAULT_VIEW, left: bool = False, **fit: float
) -> CameraPose:
    """The camera that shows the box [lo, hi] (3,) [m] whole from ``view``, centred.

    ``fit`` goes to :func:`fit_distance` (``fov_deg``, ``aspect``, ``margin``).
    """
    R = view_rotation(view, left)
    centre = (np.asarray(lo, dtype=float) + np.asarray(hi, dtype=float)) / 2
    return CameraPose(R, centre, fit_distance(R, centre, box_corners(lo, hi), **fit))


def orbit(target: npt.ArrayLike, eye_offset: npt.ArrayLike) -> CameraPose:
    """The camera at ``target + eye_offset`` (3,) [m], the wrist frame's z up the screen."""
    target = np.asarray(target, dtype=float)
    offset = np.asarray(eye_offset, dtype=float)
    return CameraPose(look_rotation(offset, [0.0, 0.0, 1.0]), target, float(np.linalg.norm(offset)))

"""An object's shape class and grasp width, from its extents along its own axes.

The extents a >= b >= c [m] are the object's widths along the three axes of its own frame (a
primitive's axes, a mesh's principal axes of inertia). The class is what a grasp type applies to:

* ``long`` when a >= :data:`LONG_RATIO` b (a rod, a handle, a bottle): grasped across its long
  axis, width b;
* ``disk`` when it is not long and c <= :data:`DISK_RATIO` b (a lid, a coin): width a, the diameter;
* ``compact`` otherwise (a ball, a cube, a mug body): width a.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter

#: a / b at and above which an object is ``long``.
LONG_RATIO = 1.3
#: c / b at and below which a not-long object is a ``disk``.
DISK_RATIO = 0.6


def shape_class(extents: npt.ArrayLike) -> tuple[str, float]:
    """``(shape, width [m])`` of an object whose widths along its own axes are ``extents`` (3,) [m]."""
    e = np.asarray(extents, dtype=float)
    if e.shape != (3,) or not np.isfinite(e).all() or (e <= 0).any():
        raise InvalidParameter("extents", extents, "3 positive widths [m]")
    a, b, c = sorted(e.tolist(), reverse=True)
    if a >= LONG_RATIO * b:
        return "long", b
    if c <= DISK_RATIO * b:
        return "disk", a
    return "compact", a

"""Signed distance between a posed object and another coal geometry."""

from __future__ import annotations

from typing import Any, NamedTuple

import coal
import numpy as np

from .._util.errors import InvalidParameter
from .base import RigidObject


class ObjectDistance(NamedTuple):
    """Result of :func:`object_distance`, in the wrist frame.

    Attributes:
        distance: [m]; < 0 when the shapes overlap (the penetration depth), if
            the object's geometry is convex (a mesh BVH reports 0 on overlap).
        point_object: shape=(3,) [m], witness point on the object.
        point_other: shape=(3,) [m], witness point on the other geometry.
        normal: shape=(3,), unit, from the object towards the other geometry.
    """

    distance: float
    point_object: np.ndarray
    point_other: np.ndarray
    normal: np.ndarray


def transform(pose: Any, name: str = "pose") -> coal.Transform3s:
    """``coal.Transform3s`` from a 4x4 homogeneous matrix [m]."""
    T = np.asarray(pose, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise InvalidParameter(name, pose, "a finite 4x4 homogeneous transform")
    return coal.Transform3s(T[:3, :3].copy(), T[:3, 3].copy())


def object_distance(
    obj: RigidObject,
    pose: Any,
    geometry: coal.CollisionGeometry,
    geometry_pose: Any,
    object_geometry: coal.CollisionGeometry | None = None,
) -> ObjectDistance:
    """Signed distance and witness points between ``obj`` and ``geometry``.

    Args:
        obj: The object; its ``collision_geometry()`` is used unless
            ``object_geometry`` (e.g. a cached one) is given.
        pose: shape=(4, 4), the object frame in the wrist frame [m].
        geometry: Any coal geometry, e.g. a finger link's capsule.
        geometry_pose: shape=(4, 4), its frame in the wrist frame [m].
        object_geometry: The object's coal geometry when already built, else None.

    Returns:
        The :class:`ObjectDistance` (negative distance [m] when they overlap).
    """
    g1 = obj.collision_geometry() if object_geometry is None else object_geometry
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    request.enable_signed_distance = True
    d = coal.distance(g1, transform(pose), geometry, transform(geometry_pose, "geometry_pose"), request, result)
    return ObjectDistance(
        float(d),
        np.array(result.getNearestPoint1(), dtype=float),
        np.array(result.getNearestPoint2(), dtype=float),
        np.array(result.normal, dtype=float),
    )

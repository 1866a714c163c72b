"""Signed distances between the hand's contact shapes and a posed object (coal).

A distance is > 0 for a gap and < 0 for a penetration (its depth); witness
points are in the wrist frame [m]. Every object geometry used here is convex
(see :mod:`.object_model`), so depths are signed.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import coal
import numpy as np
import pinocchio as pin

from .hand_model import ContactShape, SynthesisHand
from .object_model import ObjectModel


class ShapeDistance(NamedTuple):
    """Distance from one contact shape to the object.

    Attributes:
        distance: [m], < 0 when overlapping.
        point_object: (3,) witness on the object [m], wrist frame.
        point_shape: (3,) witness on the shape [m], wrist frame.
    """

    distance: float
    point_object: np.ndarray
    point_shape: np.ndarray


def coal_transform(M) -> coal.Transform3s:
    """``coal.Transform3s`` from a ``pin.SE3`` or a 4x4 matrix."""
    if isinstance(M, pin.SE3):
        return coal.Transform3s(M.rotation, M.translation)
    M = np.asarray(M, dtype=float)
    return coal.Transform3s(M[:3, :3].copy(), M[:3, 3].copy())


_REQUEST = coal.DistanceRequest()
_REQUEST.enable_signed_distance = True


def shape_geometry(shape: ContactShape, om: ObjectModel) -> coal.CollisionGeometry:
    """The coal shape to query ``om`` with (a GJK-friendly one against a cylinder)."""
    return shape.gjk_geometry if om.is_cylinder else shape.geometry


def distance_to_object(shape: ContactShape, shape_pose: coal.Transform3s, om: ObjectModel,
                       object_pose: coal.Transform3s) -> ShapeDistance:
    """Signed distance of one shape (posed) to the object (posed), both in the wrist frame."""
    result = coal.DistanceResult()
    d = coal.distance(om.geometry, object_pose, shape_geometry(shape, om), shape_pose, _REQUEST, result)
    return ShapeDistance(float(d), np.array(result.getNearestPoint1()), np.array(result.getNearestPoint2()))


def min_distance(sh: SynthesisHand, data: pin.Data, shapes: Sequence[ContactShape], om: ObjectModel,
                 object_pose: coal.Transform3s) -> tuple[float, int]:
    """Smallest signed distance [m] of ``shapes`` at ``data.oMi`` and the index of the nearest."""
    best, arg = np.inf, -1
    result = coal.DistanceResult()
    for k, s in enumerate(shapes):
        result.clear()
        d = coal.distance(om.geometry, object_pose, shape_geometry(s, om),
                          coal_transform(sh.shape_transform(data, s)), _REQUEST, result)
        if d < best:
            best, arg = d, k
    return float(best), arg


def all_distances(sh: SynthesisHand, data: pin.Data, om: ObjectModel, object_pose) -> list[ShapeDistance]:
    """:func:`distance_to_object` for every shape of ``sh`` at ``data.oMi``, in ``sh.shapes`` order."""
    T = coal_transform(object_pose)
    return [distance_to_object(s, coal_transform(sh.shape_transform(data, s)), om, T) for s in sh.shapes]

"""A synthesised grasp as a ``fivehand view --grasp FILE`` dict (see
:mod:`fivehand.viewer.grasp_file` for the format)."""

from __future__ import annotations

import functools
from typing import Any, Mapping

import numpy as np
from scipy.spatial.transform import Rotation

from ..names import JOINTS
from ..objects import Box, Cylinder, MeshObject, Pyramid, RigidObject, Sphere, TriangularPrism, make_object
from .job import Grasp


def viewer_object(object_spec: Mapping[str, Any], pose: np.ndarray, obj: RigidObject | None = None) -> dict[str, Any]:
    """The viewer's object dict (:mod:`fivehand.viewer.objects`) for a job's object spec at ``pose`` (4, 4).

    ``obj`` is ``make_object(object_spec)`` when the caller has it already (a
    mesh is then not read again for every grasp of a job).
    """
    obj = make_object(object_spec) if obj is None else obj
    T = np.asarray(pose, dtype=float)
    out: dict[str, Any]
    if isinstance(obj, Box):
        out = {"type": "box", "size": [float(s) for s in obj.size]}
    elif isinstance(obj, Sphere):
        out = {"type": "sphere", "radius": float(obj.radius)}
    elif isinstance(obj, Cylinder):
        out = {"type": "cylinder", "radius": float(obj.radius), "height": float(obj.height)}
    elif isinstance(obj, Pyramid):
        out = {"type": "pyramid", "size": [float(obj.base_side)] * 2, "height": float(obj.height)}
    elif isinstance(obj, (TriangularPrism, MeshObject)):
        out = {"type": "mesh", "vertices": np.asarray(obj.vertices, dtype=float).tolist(),
               "faces": np.asarray(obj.faces, dtype=int).tolist()}
    else:  # pragma: no cover - every object type is listed above
        raise TypeError(type(obj).__name__)
    out["pose"] = {"position": [float(x) for x in T[:3, 3]],
                   "quaternion": [float(x) for x in Rotation.from_matrix(T[:3, :3]).as_quat()]}
    return out


def grasp_view_dict(
    grasp: Grasp, object_spec: Mapping[str, Any], mu: float, obj: RigidObject | None = None
) -> dict[str, Any]:
    """The grasp file of ``grasp`` (JSON-able) that ``fivehand view --grasp`` replays.

    q is written as a ``{joint: angle}`` dict [rad]; the object at its pose; the
    contacts in the wrist frame with their forces [N]; ``mu`` draws the cones.
    Extra keys (``kind``, ``metrics``, each contact's ``link``) are ignored by
    the viewer. ``obj`` as in :func:`viewer_object`.
    """
    q = np.asarray(grasp.q, dtype=float)
    return {
        "q": {j: float(q[i]) for j, i in _q_index().items()},
        "object": viewer_object(object_spec, grasp.object_pose, obj),
        "contacts_frame": "wrist",
        "mu": float(mu),
        "kind": grasp.kind,
        "metrics": {k: float(v) for k, v in grasp.metrics.items()},
        "contacts": [{"link": c.link, "position": [float(x) for x in c.position],
                      "normal": [float(x) for x in c.normal], "force": [float(x) for x in c.force]}
                     for c in grasp.contacts],
    }


@functools.lru_cache(maxsize=1)
def _q_index() -> dict[str, int]:
    """``{joint: index in q}``; Pinocchio's order is the same for every hand size and side."""
    from ..hand import load_hand

    hand = load_hand()
    return {j: hand.q_index[j] for j in JOINTS}

"""Objects to show with the hand: box, cylinder, sphere, pyramid, mesh.

An object is described by a plain dict (the ``object`` entry of a grasp file,
see :mod:`fivehand.viewer.grasp_file`), all lengths in metres, in the frame
of its ``pose``:

* ``{"type": "box", "size": [x, y, z]}``: centred on the origin;
* ``{"type": "sphere", "radius": r}``;
* ``{"type": "cylinder", "radius": r, "height": h}``: axis z, centred;
* ``{"type": "pyramid", "size": [x, y], "height": h}``: rectangular base in
  the z = 0 plane centred on the origin, apex at (0, 0, h);
* ``{"type": "mesh", "path": "part.stl"}`` (``.stl``, ``.obj`` or ``.dae``;
  relative to the grasp file) or ``{"type": "mesh", "vertices": (V, 3),
  "faces": (F, 3)}``; optional ``"scale"`` (default 1).

``pose`` is a 4x4 homogeneous matrix (list of 4 rows) or
``{"position": [x, y, z], "quaternion": [qx, qy, qz, qw]}`` (scalar last, as
Pinocchio and SciPy store it); default identity.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import InvalidParameter
from ..validation import choice, positive_number, real_number

#: The object types, in the order the docs list them.
OBJECT_TYPES: tuple[str, ...] = ("box", "cylinder", "sphere", "pyramid", "mesh")

_MESH_SUFFIXES = (".stl", ".obj", ".dae")


@dataclass(frozen=True, eq=False)
class SceneObject:
    """A validated object: ``kind`` in :data:`OBJECT_TYPES`, its dimensions, its pose.

    Attributes:
        kind: Object type.
        dims: Dimensions [m]: ``size`` (3,) for a box, ``(radius,)``,
            ``(radius, height)``, ``(x, y, height)`` for a pyramid, ``(scale,)`` for a mesh.
        pose: 4x4 placement in the wrist frame.
        vertices, faces: Mesh data (V, 3) [m] and (F, 3) int, for inline meshes and pyramids.
        path: Mesh file, for file meshes.
    """

    kind: str
    dims: tuple[float, ...]
    pose: np.ndarray = field(default_factory=lambda: np.eye(4))
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None
    path: Path | None = None


def _floats(name: str, value: Any, n: int, positive: bool = True) -> tuple[float, ...]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != n:
        raise InvalidParameter(name, value, f"a list of {n} numbers")
    f = positive_number if positive else (lambda k, v, unit="": real_number(k, v))
    return tuple(f(f"{name}[{i}]", v, "m") for i, v in enumerate(value))


def parse_pose(value: Any) -> np.ndarray:
    """A pose (4x4 list or ``{position, quaternion}``) as a 4x4 rigid transform."""
    if value is None:
        return np.eye(4)
    if isinstance(value, Mapping):
        unknown = set(value) - {"position", "quaternion"}
        if unknown:
            raise InvalidParameter("pose", sorted(unknown), "keys position, quaternion")
        T = np.eye(4)
        T[:3, 3] = _floats("pose.position", value.get("position", [0, 0, 0]), 3, positive=False)
        q = np.array(_floats("pose.quaternion", value.get("quaternion", [0, 0, 0, 1]), 4, False))
        if abs(np.linalg.norm(q) - 1.0) > 1e-3:
            raise InvalidParameter("pose.quaternion", q.tolist(), "a unit quaternion [qx, qy, qz, qw]")
        from scipy.spatial.transform import Rotation

        T[:3, :3] = Rotation.from_quat(q).as_matrix()
        return T
    try:
        T = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter("pose", value, "a 4x4 matrix or {position, quaternion}") from None
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise InvalidParameter("pose", value, "a finite 4x4 matrix or {position, quaternion}")
    R = T[:3, :3]
    if not (np.allclose(R.T @ R, np.eye(3), atol=1e-4) and np.allclose(T[3], [0, 0, 0, 1])
            and np.linalg.det(R) > 0):
        raise InvalidParameter("pose", value, "a rigid transform (rotation block, last row 0 0 0 1)")
    return T


def pyramid_mesh(x: float, y: float, height: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (5, 3) and outward faces (6, 3) of a pyramid (see module doc)."""
    a, b = x / 2, y / 2
    v = np.array([[-a, -b, 0], [a, -b, 0], [a, b, 0], [-a, b, 0], [0, 0, height]], dtype=float)
    f = np.array([[0, 2, 1], [0, 3, 2], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    return v, f


def parse_object(spec: Mapping[str, Any], base_dir: str | Path = ".") -> SceneObject:
    """Validate an object dict (see module doc) into a :class:`SceneObject`."""
    if not isinstance(spec, Mapping):
        raise InvalidParameter("object", spec, "a dict with a 'type' key")
    kind = choice("object.type", spec.get("type"), OBJECT_TYPES)
    pose = parse_pose(spec.get("pose"))
    if kind == "box":
        return SceneObject(kind, _floats("object.size", spec.get("size"), 3), pose)
    if kind == "sphere":
        return SceneObject(kind, (positive_number("object.radius", spec.get("radius"), "m"),), pose)
    if kind == "cylinder":
        r = positive_number("object.radius", spec.get("radius"), "m")
        return SceneObject(kind, (r, positive_number("object.height", spec.get("height"), "m")), pose)
    if kind == "pyramid":
        x, y = _floats("object.size", spec.get("size"), 2)
        h = positive_number("object.height", spec.get("height"), "m")
        v, f = pyramid_mesh(x, y, h)
        return SceneObject(kind, (x, y, h), pose, vertices=v, faces=f)
    scale = positive_number("object.scale", spec.get("scale", 1.0))
    if "path" in spec:
        path = Path(base_dir) / str(spec["path"])
        if path.suffix.lower() not in _MESH_SUFFIXES:
            raise InvalidParameter("object.path", str(path), "a " + " | ".join(_MESH_SUFFIXES) + " file")
        if not path.is_file():
            raise InvalidParameter("object.path", str(path), "an existing mesh file")
        return SceneObject(kind, (scale,), pose, path=path)
    try:
        v = np.asarray(spec.get("vertices"), dtype=float) * scale
        f = np.asarray(spec.get("faces"), dtype=int)
    except (TypeError, ValueError):
        raise InvalidParameter("object.vertices/faces", "?", "numeric (V, 3) and (F, 3) arrays") from None
    if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3 or len(f) == 0:
        raise InvalidParameter("object.vertices/faces shapes", (v.shape, f.shape), "(V, 3) and (F >= 1, 3)")
    if f.min() < 0 or f.max() >= len(v) or not np.all(np.isfinite(v)):
        raise InvalidParameter("object.faces", f"indices {f.min()}..{f.max()}", f"0..{len(v) - 1}")
    return SceneObject(kind, (scale,), pose, vertices=v, faces=f)

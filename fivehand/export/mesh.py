"""Mesh export: the hand's geometry at a configuration, for Blender, ROS or a paper figure (trimesh).

:func:`hand_scene` tessellates every geometry of the hand's visual model (the
URDF's cylinders, spheres and boxes) posed at ``q`` in the wrist frame [m],
one named node per geometry (``{link}_{k}``); :func:`export_mesh` writes it as
STL (one mesh, the pieces concatenated, not merged), GLB or OBJ (one object
per piece). Files are written atomically.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np

from .._util.atomic import write_bytes_atomic
from .._util.errors import InvalidParameter
from .._util.validation import choice
from ..hand.hand import Hand

if TYPE_CHECKING:
    import trimesh

#: Formats :func:`export_mesh` writes.
MESH_FORMATS: tuple[str, ...] = ("stl", "glb", "obj")
#: Tessellation: icosphere subdivisions and cylinder sections.
SPHERE_SUBDIVISIONS = 3
CYLINDER_SECTIONS = 48
SKIN_RGBA = (217, 184, 158, 255)


def hand_scene(hand: Hand, q: np.ndarray | None = None) -> trimesh.Scene:
    """The hand at ``q`` as a ``trimesh.Scene`` in the wrist frame [m].

    ``q`` is shape (25,), Pinocchio order [rad] (default neutral); the scene has one
    node per visual geometry.
    """
    import coal
    import pinocchio as pin
    import trimesh

    q = hand.q_neutral() if q is None else hand.check_configuration(q)
    data, gdata = hand.model.createData(), pin.GeometryData(hand.visual_model)
    pin.updateGeometryPlacements(hand.model, data, hand.visual_model, gdata, q)
    scene = trimesh.Scene()
    for k, g in enumerate(hand.visual_model.geometryObjects):
        shape = g.geometry
        if isinstance(shape, coal.Cylinder):
            mesh = trimesh.creation.cylinder(
                radius=shape.radius, height=2.0 * shape.halfLength, sections=CYLINDER_SECTIONS
            )
        elif isinstance(shape, coal.Sphere):
            mesh = trimesh.creation.icosphere(subdivisions=SPHERE_SUBDIVISIONS, radius=shape.radius)
        elif isinstance(shape, coal.Box):
            mesh = trimesh.creation.box(extents=2.0 * np.asarray(shape.halfSide))
        else:  # pragma: no cover - the template writes only these
            raise InvalidParameter("geometry", type(shape).__name__, "Cylinder, Sphere, Box")
        mesh.visual.face_colors = SKIN_RGBA
        scene.add_geometry(mesh, node_name=g.name, geom_name=g.name, transform=gdata.oMg[k].homogeneous)
    return scene


def mesh_bytes(scene: trimesh.Scene, fmt: str) -> bytes:
    """``scene`` encoded as ``fmt`` (one of :data:`MESH_FORMATS`)."""
    import trimesh

    fmt = choice("format", fmt, MESH_FORMATS)
    if fmt == "stl":
        mesh = cast(trimesh.Trimesh, trimesh.util.concatenate(scene.dump()))
        return cast(bytes, mesh.export(file_type="stl"))  # binary STL
    data = scene.export(file_type=fmt)
    return data.encode("utf-8") if isinstance(data, str) else data


def format_of(path: str | os.PathLike, fmt: str | None = None) -> str:
    """The mesh format: ``fmt`` when given, else from ``path`` 's suffix."""
    if fmt is not None:
        return choice("format", fmt, MESH_FORMATS)
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in MESH_FORMATS:
        raise InvalidParameter(
            "format",
            None,
            " | ".join(MESH_FORMATS),
            hint=f"give --format, or an output ending in one of them (got {str(path)!r})",
        )
    return suffix


def export_mesh(
    path: str | os.PathLike, hand: Hand, q: np.ndarray | None = None, fmt: str | None = None, force: bool = False
) -> str:
    """Write the hand at ``q`` to ``path`` (format ``fmt`` or from the suffix); returns the format."""
    fmt = format_of(path, fmt)
    write_bytes_atomic(path, mesh_bytes(hand_scene(hand, q), fmt), force)
    return fmt


def hand_mesh(hand: Hand, q: np.ndarray | None = None) -> trimesh.Trimesh:
    """The hand at ``q`` as one ``trimesh.Trimesh`` (the pieces concatenated), wrist frame [m]."""
    import trimesh

    return cast(trimesh.Trimesh, trimesh.util.concatenate(hand_scene(hand, q).dump()))

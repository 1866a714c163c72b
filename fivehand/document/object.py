"""The one object schema: the dicts that job files, grasp documents and the viewer share.

An object spec is what :func:`fivehand.objects.make_object` takes. Lengths in
metres; exactly one of ``mass`` [kg] or ``density`` [kg/m^3]. Each type lives
in its own **object frame**:

============ ============================================= ===================================================
type         fields                                        object frame
============ ============================================= ===================================================
``box``      ``size: [x, y, z]`` or ``half_extents``        centred on the box, axes along its edges
``cylinder`` ``radius``, ``height``                         centred, axis along z (z in [-h/2, h/2])
``sphere``   ``radius``                                     at the centre
``pyramid``  ``base_side``, ``height`` (square base)        base in z = 0 centred on the z axis, edges along x
                                                            and y, apex at (0, 0, height); COM at (0, 0, h/4)
``prism``    ``sides: [a, b, c]`` or ``vertices: [[x, y]]   triangle in the xy plane (from ``sides``: centroid
             x 3``, and ``length``                          at the origin), extruded along z in [-L/2, L/2]
``mesh``     ``path`` (STL, OBJ or PLY), ``scale``          the mesh file's own frame, times ``scale`` (metres
             (metres per file unit, default 1)              per file unit); a relative path is taken from the
                                                            folder of the file that names it
============ ============================================= ===================================================

A grasp document places the object in the wrist frame with its
``object_pose`` (:mod:`.pose`).
"""

from __future__ import annotations

import functools
import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, cast

import numpy as np
from pydantic import Field

from .._util.errors import InvalidParameter, ObjectError, UnknownName
from .._util.input_limits import (
    MAX_COORDINATE,
    MAX_DENSITY,
    MAX_MASS,
    MAX_MESH_BYTES,
    MAX_MESH_FACES,
    MAX_MESH_SCALE,
    MAX_TEXT_CHARS,
    MIN_MESH_SCALE,
    MIN_OBJECT_LENGTH,
)
from .read import DocumentError, check_file
from .validate import Coordinate, FileModel, validate

if TYPE_CHECKING:
    from ..objects import RigidObject
    from ..objects.mesh import MeshObject

Length = Annotated[float, Field(ge=MIN_OBJECT_LENGTH, le=MAX_COORDINATE, description="[m]")]
Lengths3 = Annotated[list[Length], Field(min_length=3, max_length=3)]
Mass = Annotated[float | None, Field(gt=0, le=MAX_MASS, description="[kg]; give mass or density")]
Density = Annotated[float | None, Field(gt=0, le=MAX_DENSITY, description="[kg/m^3]; give mass or density")]


def _exactly_one(*groups: tuple[str, ...]) -> dict:
    """JSON Schema: exactly one key of each group is given."""
    return {"allOf": [{"oneOf": [{"required": [k]} for k in g]} for g in groups]}


class _Spec(FileModel):
    model_config = {**FileModel.model_config, "json_schema_extra": _exactly_one(("mass", "density"))}

    mass: Mass = None
    density: Density = None


class BoxSpec(_Spec):
    """Box: full side lengths ``size`` or ``half_extents`` [m]."""

    model_config = {
        **FileModel.model_config,
        "json_schema_extra": _exactly_one(("mass", "density"), ("size", "half_extents")),
    }

    type: Literal["box"]
    size: Lengths3 | None = None
    half_extents: Lengths3 | None = None


class CylinderSpec(_Spec):
    """Solid cylinder, axis z, centred."""

    type: Literal["cylinder"]
    radius: Length
    height: Length


class SphereSpec(_Spec):
    """Sphere centred on its frame."""

    type: Literal["sphere"]
    radius: Length


class PyramidSpec(_Spec):
    """The paper's square pyramid: base in z = 0, apex at (0, 0, height)."""

    type: Literal["pyramid"]
    base_side: Length
    height: Length


class PrismSpec(_Spec):
    """Right triangular prism along z: triangle by ``sides`` or by ``vertices`` (x, y) [m]."""

    model_config = {
        **FileModel.model_config,
        "json_schema_extra": _exactly_one(("mass", "density"), ("sides", "vertices")),
    }

    type: Literal["prism"]
    sides: Lengths3 | None = None
    vertices: Annotated[
        list[Annotated[list[Coordinate], Field(min_length=2, max_length=2)]] | None, Field(min_length=3, max_length=3)
    ] = None
    length: Length


class MeshSpec(_Spec):
    """Closed triangle mesh from a file; ``scale`` in metres per file unit."""

    type: Literal["mesh"]
    path: Annotated[
        str,
        Field(
            min_length=1,
            max_length=MAX_TEXT_CHARS,
            pattern=r"^[^\x00-\x1f]*$",
            description="STL, OBJ or PLY; relative to the file naming it",
        ),
    ]
    scale: Annotated[float, Field(ge=MIN_MESH_SCALE, le=MAX_MESH_SCALE, description="[m per file unit]")] = 1.0
    repair: Annotated[
        bool, Field(description="repair holes, winding and degenerate triangles (fivehand.objects.mesh_check)")
    ] = False


SPEC_MODELS: tuple[type[_Spec], ...] = (BoxSpec, CylinderSpec, SphereSpec, PyramidSpec, PrismSpec, MeshSpec)
#: Any object spec, told apart by its ``type``.
ObjectSpec = Annotated[
    BoxSpec | CylinderSpec | SphereSpec | PyramidSpec | PrismSpec | MeshSpec, Field(discriminator="type")
]


class ObjectFile(FileModel):
    """Wrapper so that a bare object spec validates with the discriminated union."""

    object: ObjectSpec


def object_spec(data: Any, prefix: str = "object") -> dict[str, Any]:
    """Validate ``data`` as an object spec; returns it as a plain dict (the keys given).

    Raises:
        InvalidParameter: naming ``prefix.field`` and the allowed values.
    """
    if not isinstance(data, dict):
        raise InvalidParameter(
            prefix or "object", data, "an object spec {type: ..., ...} (see `fivehand schema object`)"
        )
    try:
        model = validate(ObjectFile, {"object": data}).object
    except InvalidParameter as exc:  # named "object..." by the wrapper: rename to prefix
        rest = exc.name[len("object") :]
        raise exc.renamed(prefix + rest if prefix else rest.lstrip(".")) from None
    dump = model.model_dump(exclude_unset=True)
    return {key: dump[key] for key in data if key in dump}  # the keys given, in the order given


def build_object(spec: dict[str, Any], base_dir: str | Path | None = None, prefix: str = "object") -> RigidObject:
    """:func:`fivehand.objects.make_object` of a validated spec, errors named ``prefix.field``.

    Returns the :class:`~fivehand.objects.RigidObject`; mesh errors stay
    :class:`~fivehand.ObjectError` (they name the file).
    """
    import json

    try:
        return _build(json.dumps(spec, sort_keys=True), None if base_dir is None else str(base_dir))
    except InvalidParameter as exc:
        name = f"{prefix}.{exc.name}" if prefix else exc.name
        raise exc.renamed(name) from None
    except UnknownName as exc:
        raise InvalidParameter(
            f"{prefix}.type" if prefix else "type", exc.name, "one of " + " | ".join(exc.valid)
        ) from None


@functools.lru_cache(maxsize=32)
def _build(spec_json: str, base_dir: str | None) -> RigidObject:
    """make_object once per spec (objects are immutable; a mesh file is read once per process).

    A mesh file must be a regular file of at most MAX_MESH_BYTES (checked before it is
    read) with at most MAX_MESH_FACES triangles, and span at most ±MAX_COORDINATE.
    """
    import json

    from ..objects import make_object

    spec = json.loads(spec_json)
    if spec.get("type") != "mesh":
        return make_object(spec, base_dir)
    path = mesh_path(spec["path"], base_dir)
    if not os.path.lexists(path):
        return make_object(spec, base_dir)  # its own "no such file"
    try:
        check_file(path, MAX_MESH_BYTES, "mesh file")
    except DocumentError as exc:
        raise ObjectError(str(path), exc.reason) from None
    obj = cast("MeshObject", make_object(spec, base_dir))  # a mesh spec makes a MeshObject
    if len(obj.faces) > MAX_MESH_FACES:
        raise ObjectError(
            str(path),
            f"{len(obj.faces)} triangles, more than {MAX_MESH_FACES}: simplify it first "
            "(e.g. MeshLab's quadric edge collapse, or trimesh's simplify_quadric_decimation with "
            "fast-simplification, which pip install fivehand[sim] installs)",
        )
    reach = float(np.max(np.abs(obj.vertices)))
    extent = float(np.max(np.ptp(obj.vertices, axis=0)))
    if reach > MAX_COORDINATE or extent < MIN_OBJECT_LENGTH:
        size = "larger than" if reach > MAX_COORDINATE else "smaller than"
        limit = f"±{MAX_COORDINATE:g} m" if reach > MAX_COORDINATE else f"{MIN_OBJECT_LENGTH:g} m"
        raise ObjectError(
            str(path),
            f"the mesh times scale {spec.get('scale', 1.0):g} is {size} {limit}: set "
            "scale to the metres per file unit (e.g. 0.001 for a file in millimetres)",
        )
    return obj


def mesh_path(path: str, base_dir: str | Path | None = None) -> Path:
    """The file a mesh spec's ``path`` names: ``~`` expanded, a relative path taken from ``base_dir``.

    Mesh paths may point anywhere the user running fivehand can read: absolute
    paths, ``..`` and symbolic links are followed (a job file from elsewhere can
    thus read any mesh file of the user's, never write one); only regular files
    of at most MAX_MESH_BYTES are read.
    """
    p = Path(path).expanduser()
    return p if p.is_absolute() or base_dir is None else Path(base_dir) / p

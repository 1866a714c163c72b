"""Build an object from a job-file dict, validating every field at the boundary."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from .._util.errors import InvalidParameter, UnknownName
from .base import RigidObject
from .box import Box
from .cylinder import Cylinder
from .mesh import MeshObject, load_mesh
from .prism import TriangularPrism
from .pyramid import Pyramid
from .sphere import Sphere

_MASS_FIELDS = ("mass", "density")


def _one_of(spec: Mapping, kind: str, names: tuple[str, ...]) -> str:
    """The single key of ``names`` present in ``spec``, else raise naming them."""
    present = [k for k in names if k in spec]
    if len(present) != 1:
        raise InvalidParameter(
            " | ".join(names), {k: spec[k] for k in present} or None, f"exactly one of {', '.join(names)} for a {kind}"
        )
    return present[0]


def _required(spec: Mapping, name: str, kind: str) -> Any:
    if name not in spec:
        raise InvalidParameter(name, None, f"a value for every {kind}", hint=f"the field {name!r} is missing")
    return spec[name]


def _box(spec: Mapping, mass: dict, base_dir: Path | None) -> Box:
    key = _one_of(spec, "box", ("size", "half_extents"))
    return Box.from_size(spec[key], **mass) if key == "size" else Box(spec[key], **mass)


def _cylinder(spec: Mapping, mass: dict, base_dir: Path | None) -> Cylinder:
    return Cylinder(_required(spec, "radius", "cylinder"), _required(spec, "height", "cylinder"), **mass)


def _sphere(spec: Mapping, mass: dict, base_dir: Path | None) -> Sphere:
    return Sphere(_required(spec, "radius", "sphere"), **mass)


def _pyramid(spec: Mapping, mass: dict, base_dir: Path | None) -> Pyramid:
    return Pyramid(_required(spec, "base_side", "pyramid"), _required(spec, "height", "pyramid"), **mass)


def _prism(spec: Mapping, mass: dict, base_dir: Path | None) -> TriangularPrism:
    key = _one_of(spec, "prism", ("sides", "vertices"))
    length = _required(spec, "length", "prism")
    if key == "sides":
        return TriangularPrism.from_sides(spec["sides"], length, **mass)
    return TriangularPrism(spec["vertices"], length, **mass)


def _mesh(spec: Mapping, mass: dict, base_dir: Path | None) -> MeshObject:
    raw = _required(spec, "path", "mesh")
    if not isinstance(raw, (str, Path)) or not str(raw):
        raise InvalidParameter("path", raw, "a mesh file path (STL, OBJ or PLY)")
    path = Path(raw).expanduser()
    if base_dir is not None and not path.is_absolute():
        path = Path(base_dir) / path
    return load_mesh(path, scale=spec.get("scale", 1.0), repair=spec.get("repair", False), **mass)


#: type name -> (builder, the fields it reads besides ``type``, ``mass`` and ``density``)
_BUILDERS: dict[str, tuple[Callable[..., RigidObject], tuple[str, ...]]] = {
    "box": (_box, ("size", "half_extents")),
    "cylinder": (_cylinder, ("radius", "height")),
    "sphere": (_sphere, ("radius",)),
    "pyramid": (_pyramid, ("base_side", "height")),
    "prism": (_prism, ("sides", "vertices", "length")),
    "mesh": (_mesh, ("path", "scale", "repair")),
}

#: Valid values of a spec's ``type``.
OBJECT_TYPES: tuple[str, ...] = tuple(_BUILDERS)


def make_object(spec: Mapping[str, Any], base_dir: str | Path | None = None) -> RigidObject:
    """Build an object from a job-file dict.

    Fields (lengths in metres; exactly one of ``mass`` [kg] or ``density`` [kg/m^3]):

    - ``{"type": "box", "size": [x, y, z]}`` or ``"half_extents": [a, b, c]``
    - ``{"type": "cylinder", "radius": r, "height": h}`` (axis z)
    - ``{"type": "sphere", "radius": r}``
    - ``{"type": "pyramid", "base_side": b, "height": h}`` (square base)
    - ``{"type": "prism", "sides": [a, b, c], "length": L}`` or ``"vertices": [[x, y]] * 3``
    - ``{"type": "mesh", "path": "part.stl", "scale": 0.001}`` (STL/OBJ/PLY; ``scale``
      in metres per file unit, default 1; a relative path is taken from ``base_dir``;
      ``"repair": true`` repairs holes, winding and degenerate triangles, see
      :mod:`fivehand.objects.mesh_check`)

    Raises:
        UnknownName: the ``type`` (listing the valid ones) or a field is unknown.
        InvalidParameter: a missing, non-numeric, NaN or non-positive value (naming the field).
        ObjectError: an unreadable or non-watertight mesh file.
    """
    if not isinstance(spec, Mapping):
        raise InvalidParameter(
            "spec", spec, "a mapping with a 'type' key, e.g. {'type': 'sphere', 'radius': 0.03, 'mass': 0.1}"
        )
    kind = spec.get("type")
    if not isinstance(kind, str) or kind not in _BUILDERS:
        raise UnknownName("object type", kind, OBJECT_TYPES)
    build, fields = _BUILDERS[kind]
    valid = ("type", *fields, *_MASS_FIELDS)
    for key in spec:
        if key not in valid:
            raise UnknownName(f"field of a {kind}", key, valid)
    mass = {k: spec[k] for k in _MASS_FIELDS if k in spec}
    if not mass:
        raise InvalidParameter("mass", None, "a mass > 0 kg, or a density > 0 kg/m^3", hint=f"the {kind} has neither")
    return build(spec, mass, None if base_dir is None else Path(base_dir))

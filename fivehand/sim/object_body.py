"""The grasped object as a free MuJoCo body: its mass properties and its collision geoms.

* **Mass properties** (:func:`object_inertia`): the object's mass, centre of
  mass (:attr:`~fivehand.objects.RigidObject.com`) and inertia tensor about
  the COM in the object frame, for a uniformly dense solid: closed forms for
  the box (m (b^2 + c^2) / 12, ...), sphere (2 m r^2 / 5) and cylinder
  (m (3 r^2 + h^2) / 12 across, m r^2 / 2 along the axis); the polyhedra and
  meshes by trimesh's exact integration over the closed triangle mesh. They
  are written as the body's ``<inertial>``, so MuJoCo computes nothing from
  the geoms.
* **Geoms** (:func:`object_geoms`): the box, sphere and cylinder as MuJoCo's
  native primitives (a cylinder's half height as MuJoCo takes it); the
  pyramid and the prism as one mesh asset (MuJoCo collides a mesh as its
  convex hull, exact for them); a mesh object as the convex pieces of its
  simulation model (:func:`.pieces.sim_model`: its hull, its own convex bodies
  or a CoACD decomposition, at most 64 pieces, made once per mesh and cached),
  never as the hull of a non-convex mesh.

Every geom carries the contact settings (friction mu, condim, solref,
solimp) of :class:`~.physics.PhysicsSettings`. Lengths in m, masses in kg.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable
from dataclasses import dataclass
from typing import cast

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from ..objects import Box, Cylinder, MeshObject, Pyramid, RigidObject, Sphere, TriangularPrism
from .physics import PhysicsSettings
from .pieces import sim_model

#: Name of the object's body, free joint and geoms (``object_geom_<k>``).
BODY = "object"
#: Name of the weld that holds the object in place while the hand closes.
HOLD = "object_hold"
OBJECT_RGBA = "0.55 0.63 0.8 1"


@dataclass(frozen=True)
class MassProperties:
    """Mass, centre of mass and inertia of a rigid object, in its own frame.

    Attributes:
        mass: [kg].
        com: shape=(3,) [m].
        inertia: shape=(3, 3) [kg m^2], about the COM, axes of the object frame; symmetric
            positive definite.
    """

    mass: float
    com: np.ndarray
    inertia: np.ndarray


def object_inertia(obj: RigidObject) -> MassProperties:
    """The mass properties of ``obj`` as a uniformly dense solid (module doc)."""
    m = float(cast(float, obj.mass))  # a float once the object is constructed
    if isinstance(obj, Box):
        a, b, c = obj.size
        inertia = np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * m / 12.0
    elif isinstance(obj, Sphere):
        inertia = np.eye(3) * 0.4 * m * obj.radius**2
    elif isinstance(obj, Cylinder):
        r, h = obj.radius, obj.height
        across = m * (3.0 * r * r + h * h) / 12.0
        inertia = np.diag([across, across, 0.5 * m * r * r])
    elif isinstance(obj, (Pyramid, TriangularPrism, MeshObject)):
        inertia = _mesh_inertia(obj.vertices, obj.faces, m)
    else:
        raise InvalidParameter("object", type(obj).__name__, "a box, sphere, cylinder, pyramid, prism or mesh")
    return MassProperties(m, np.asarray(obj.com, dtype=float).copy(), 0.5 * (inertia + inertia.T))


def _mesh_inertia(vertices: npt.ArrayLike, faces: npt.ArrayLike, mass: float) -> np.ndarray:
    import trimesh

    mesh = trimesh.Trimesh(np.asarray(vertices, dtype=float), np.asarray(faces), process=False)
    return np.asarray(mesh.moment_inertia, dtype=float) * (mass / float(mesh.volume))


def is_convex(obj: RigidObject) -> bool:
    """True when MuJoCo can collide ``obj`` as one convex geom (all but a non-convex mesh)."""
    return not isinstance(obj, MeshObject) or obj.is_convex


def object_geoms(obj: RigidObject) -> tuple[list[dict[str, str]], list[dict[str, str]]]:
    """``(geoms, mesh assets)`` of ``obj`` as MJCF attribute dicts, object frame (module doc)."""
    if isinstance(obj, Box):
        return [{"type": "box", "size": _vec(obj.half_extents)}], []
    if isinstance(obj, Sphere):
        return [{"type": "sphere", "size": _num(obj.radius)}], []
    if isinstance(obj, Cylinder):
        return [{"type": "cylinder", "size": f"{_num(obj.radius)} {_num(0.5 * obj.height)}"}], []
    if isinstance(obj, (Pyramid, TriangularPrism)):
        return [{"type": "mesh", "mesh": "object_mesh_0"}], [
            {"name": "object_mesh_0", "vertex": _vec(np.asarray(obj.vertices, dtype=float).ravel())}
        ]
    if isinstance(obj, MeshObject):
        geoms, assets = [], []
        for k, piece in enumerate(sim_model(obj).pieces):
            assets.append({"name": f"object_mesh_{k}", "vertex": _vec(piece.ravel())})
            geoms.append({"type": "mesh", "mesh": f"object_mesh_{k}"})
        return geoms, assets
    raise InvalidParameter("object", type(obj).__name__, "a box, sphere, cylinder, pyramid, prism or mesh")


def add_object_body(
    root: ET.Element, obj: RigidObject, pose: np.ndarray, mu: float, physics: PhysicsSettings
) -> ET.Element:
    """Append the object as a free body at ``pose`` to the MJCF tree ``root``; returns the body element.

    ``pose`` is (4, 4), object frame -> wrist = world frame; the body goes into ``root`` 's
    ``<worldbody>``, its meshes into ``<asset>``.
    """
    from scipy.spatial.transform import Rotation

    props = object_inertia(obj)
    geoms, assets = object_geoms(obj)
    asset = root.find("asset")
    if asset is None:
        asset = ET.SubElement(root, "asset")
    for a in assets:
        ET.SubElement(asset, "mesh", a)
    T = np.asarray(pose, dtype=float)
    x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat()
    worldbody = root.find("worldbody")
    if worldbody is None:
        raise InvalidParameter("root", "<mujoco without a worldbody>", "an MJCF tree with a <worldbody>")
    body = ET.SubElement(worldbody, "body", name=BODY, pos=_vec(T[:3, 3]), quat=_vec([w, x, y, z]))
    ET.SubElement(body, "freejoint", name=BODY)
    inertia = props.inertia
    ET.SubElement(
        body,
        "inertial",
        pos=_vec(props.com),
        mass=_num(props.mass),
        fullinertia=_vec([inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]),
    )
    contact = contact_attributes(mu, physics)
    for k, g in enumerate(geoms):
        ET.SubElement(body, "geom", {"name": f"{BODY}_geom_{k}", **g, **contact, "rgba": OBJECT_RGBA})
    # holds the object where the document puts it while the hand closes (off during the pull)
    equality = root.find("equality")
    if equality is None:
        equality = ET.SubElement(root, "equality")
    ET.SubElement(equality, "weld", name=HOLD, body1=BODY, solref=_vec(physics.solref), solimp=_vec(physics.solimp))
    return body


def contact_attributes(mu: float, physics: PhysicsSettings) -> dict[str, str]:
    """MJCF contact attributes of a geom with friction ``mu`` under ``physics``."""
    return {
        "friction": physics.friction(mu),
        "condim": str(physics.condim),
        "solref": _vec(physics.solref),
        "solimp": _vec(physics.solimp),
    }


def _num(x: float) -> str:
    x = float(x)
    return "0" if x == 0.0 else repr(x)


def _vec(v: npt.ArrayLike | Iterable[float]) -> str:
    return " ".join(_num(x) for x in np.asarray(v, dtype=float).ravel())

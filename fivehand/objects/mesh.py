"""Objects from triangle meshes (STL, OBJ, PLY), loaded with trimesh into coal."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import coal
import numpy as np
import trimesh

from .._util.errors import InvalidParameter, ObjectError
from .._util.validation import positive_number
from .base import RigidObject, SurfaceSamples, farthest_distance, sample_count
from .mesh_check import MeshCheck, inspect_mesh, repair_mesh, repairable, union_of_bodies, weld
from .polyhedron import coal_bvh, coal_convex
from .pseudonormals import PseudoNormals

#: File extensions :func:`load_mesh` reads.
MESH_FORMATS = ("stl", "obj", "ply")


@dataclass(frozen=True, eq=False)
class MeshObject(RigidObject):
    """A closed (watertight) triangle mesh of uniform density, in its file's frame.

    Attributes:
        vertices: shape=(k, 3) [m], read-only.
        faces: shape=(f, 3) vertex indices, wound outward (an inside-out mesh is flipped).
        source: where the mesh came from (a path, or ``"<arrays>"``), for messages.
        repair: apply :func:`~fivehand.objects.mesh_check.repair_mesh` to a mesh with holes,
            inconsistent winding or degenerate triangles (else such a mesh is refused, the
            message naming each defect and whether the repair fixes it).
        bodies: ``(vertices, faces)`` of each closed body the input consists of (one for an
            ordinary mesh; several for a VHACD-style file of closed pieces, which are not
            welded together): the simulation model uses them (:mod:`fivehand.sim.pieces`).
        repairs: what the repair did, one phrase each (empty without one).

    A mesh of several closed bodies is one object: :attr:`vertices` and :attr:`faces` are
    the surface of their union (manifold3d, when they overlap or touch), its mass
    properties the union's. Intake and its messages: :mod:`.mesh_check`.

    Volume, COM and the surface sampler come from trimesh; max radius is the
    farthest vertex from the COM. Two coal geometries are offered:
    :meth:`bvh` (the exact surface; distances >= 0, 0 on overlap) and
    :meth:`convex_hull` (signed distances, and faster GJK queries);
    :meth:`collision_geometry` returns the hull when the mesh is convex, else the BVH.
    :meth:`pseudonormals` gives a BVH distance its sign (inside or outside).
    Objects compare by identity (``eq=False``): arrays have no useful ``==``.
    """

    vertices: np.ndarray = field(repr=False)
    faces: np.ndarray = field(repr=False)
    source: str = "<arrays>"
    repair: bool = False
    _mesh: trimesh.Trimesh = field(init=False, repr=False)
    bodies: tuple = field(init=False, repr=False, default=())
    repairs: tuple = field(init=False, repr=False, default=())

    def _validate(self) -> None:
        try:
            mesh = weld(self.vertices, self.faces)
        except (ValueError, IndexError, TypeError) as exc:
            raise ObjectError(self.source, f"not a triangle mesh ({exc})") from None
        if len(mesh.faces) == 0:
            raise ObjectError(self.source, "the mesh has no triangles")
        if not np.all(np.isfinite(mesh.vertices)):
            raise ObjectError(self.source, "the mesh has non-finite vertex coordinates")
        check = inspect_mesh(mesh)
        repairs: tuple[str, ...] = ()
        if not check.ok:
            mesh, check, repairs = self._repaired(mesh, check)
        bodies = []
        for b in check.bodies:
            body = trimesh.Trimesh(mesh.vertices, mesh.faces[b], process=False)
            body.remove_unreferenced_vertices()
            if body.volume < 0.0:
                body.invert()
            bodies.append(body)
        if len(bodies) == 1:
            mesh = bodies[0]
        else:
            union = union_of_bodies(bodies)
            if union is None:
                raise ObjectError(
                    self.source,
                    f"the mesh is {len(bodies)} closed bodies that overlap, and their union "
                    "(manifold3d) failed: give it as one closed surface",
                )
            mesh = weld(union.vertices, union.faces)
        if mesh.volume < 0.0:
            mesh.invert()
        if mesh.volume <= 0.0:
            raise ObjectError(self.source, "the mesh encloses zero volume")
        v, f = np.array(mesh.vertices, dtype=float), np.array(mesh.faces, dtype=np.int64)
        v.flags.writeable = False
        f.flags.writeable = False
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f)
        object.__setattr__(self, "_mesh", mesh)
        object.__setattr__(
            self,
            "bodies",
            tuple((np.asarray(b.vertices, dtype=float), np.asarray(b.faces, dtype=np.int64)) for b in bodies),
        )
        object.__setattr__(self, "repairs", repairs)

    def _repaired(self, mesh: trimesh.Trimesh, check: MeshCheck) -> tuple[trimesh.Trimesh, MeshCheck, tuple[str, ...]]:
        """(mesh, check, repairs done) after ``repair: true``, or raise naming the defects."""
        what = "the mesh is not watertight: " + "; ".join(check.defects())
        if self.repair:
            fixed, done = repair_mesh(mesh)
            after = inspect_mesh(fixed)
            if after.ok:
                return fixed, after, done
            raise ObjectError(
                self.source,
                f"{what}; the repair ({'; '.join(done) or 'nothing applicable'}) left {'; '.join(after.defects())}",
            )
        ok, done = repairable(mesh)
        if ok:
            hint = f"set repair: true in the object spec to fix it ({'; '.join(done)})"
        elif check.non_manifold:
            hint = (
                "fivehand has no repair for non-manifold edges: export each part as its own closed body "
                "(a file of several closed bodies is one object), or remesh it"
            )
        else:
            hint = "fivehand's repair (trimesh.repair) does not close it: close it in a mesh editor"
        raise ObjectError(self.source, f"{what}; {hint}")

    @property
    def mesh(self) -> trimesh.Trimesh:
        """The checked (and repaired) surface as a trimesh, shared: treat as read-only."""
        return self._mesh

    @property
    def volume(self) -> float:
        """Volume [m^3]."""
        return float(self._mesh.volume)

    @property
    def com(self) -> np.ndarray:
        """Centre of mass, shape=(3,) [m]."""
        return np.array(self._mesh.center_mass, dtype=float)

    @property
    def max_radius(self) -> float:
        """Largest distance [m] from the centre of mass to a surface point."""
        return farthest_distance(self.vertices, self.com)

    @property
    def is_convex(self) -> bool:
        """True when the surface is convex (trimesh's test)."""
        return bool(self._mesh.is_convex)

    def bvh(self) -> coal.BVHModelOBBRSS:
        """The mesh's triangles as a coal BVH (exact surface, unsigned distance)."""
        return coal_bvh(self.vertices, self.faces)

    def pseudonormals(self) -> PseudoNormals:
        """The mesh's angle-weighted pseudonormals: the sign of a :meth:`bvh` distance."""
        return PseudoNormals.of_mesh(self.vertices, self.faces)

    def convex_hull(self) -> coal.Convex:
        """The mesh's convex hull as a ``coal.Convex`` (signed distance; exact if the mesh is convex)."""
        hull = self._mesh.convex_hull
        return coal_convex(hull.vertices, hull.faces)

    def collision_geometry(self) -> coal.CollisionGeometry:
        """:meth:`convex_hull` if the mesh is convex, else :meth:`bvh`."""
        return self.convex_hull() if self.is_convex else self.bvh()

    def surface_points(self, n: int, seed: int | None = 0) -> SurfaceSamples:
        """``n`` points uniform in area (trimesh sampling), with their faces' outward normals."""
        points, face = trimesh.sample.sample_surface(self._mesh, sample_count(n), seed=seed)
        return SurfaceSamples(np.asarray(points, dtype=float), np.array(self._mesh.face_normals[face], dtype=float))


def load_mesh(
    path: str | os.PathLike, *, scale: Any = 1.0, mass: Any = None, density: Any = None, repair: bool = False
) -> MeshObject:
    """Read an STL, OBJ or PLY file into a :class:`MeshObject`.

    Args:
        path: Mesh file; its extension picks the format.
        scale: Metres per file unit (e.g. 0.001 for a file in millimetres), > 0.
        mass: [kg], or
        density: [kg/m^3] (exactly one of the two).
        repair: repair holes, winding and degenerate triangles (:class:`MeshObject`).

    Raises:
        ObjectError: the file is missing, unreadable, not a mesh, or not watertight.
        InvalidParameter: a non-positive scale, mass or density.
    """
    s = positive_number("scale", scale, "m per file unit")
    p = Path(path)
    src = str(p)
    ext = p.suffix.lower().lstrip(".")
    if ext not in MESH_FORMATS:
        raise ObjectError(src, f"unsupported mesh format {p.suffix!r}: expected one of {', '.join(MESH_FORMATS)}")
    if not p.is_file():
        raise ObjectError(src, "no such file")
    try:
        mesh = trimesh.load(src, file_type=ext, force="mesh", process=False)  # MeshObject welds, per body
    except Exception as exc:  # trimesh raises many types for a corrupt file
        raise ObjectError(src, f"could not be read as {ext.upper()} ({type(exc).__name__}: {exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ObjectError(src, f"could not be read as {ext.upper()}: no triangles found")
    if repair not in (True, False):
        raise InvalidParameter("repair", repair, "true or false")
    return MeshObject(
        np.asarray(mesh.vertices) * s, np.asarray(mesh.faces), src, bool(repair), mass=mass, density=density
    )


__all__ = ["MESH_FORMATS", "MeshObject", "load_mesh"]

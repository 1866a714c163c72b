"""Convex pieces of a non-convex mesh's surface, for MuJoCo (which collides a mesh as its convex hull).

Given a mesh directly, MuJoCo would collide the hull: a torus with its hole
capped, a cup with its opening closed. fivehand gives MuJoCo the mesh's own
surface instead, as a shell of convex pieces:

* the triangles are grouped into **flat convex patches**: edge-adjacent
  triangles with the same outward normal (within :data:`FLAT_TOL`) whose union
  is a convex polygon (its area equals its 2-D hull's); any other triangle is
  its own patch;
* each patch becomes a **prism**: the patch and its copy moved ``depth`` along
  the inward normal. Its outer face is the patch itself, so the union of the
  prisms' outer faces is exactly the mesh surface; no piece reaches outside
  the mesh or across a hole or a concavity;
* ``depth`` is :data:`SHELL_DEPTH`, reduced where the solid is thinner (half
  the inward thickness, measured by a ray from the patch centre), so a piece
  never pokes out of the other side of a thin wall.

A finger that sinks less than ``depth`` into the surface meets the right
face, edge or vertex: at a convex edge the two prisms' corners give the
edge's contact normal, at a concave one both faces push. The shell is hollow;
only its mass properties come from the solid (:mod:`.object_body`).

No decomposition package is needed and the result is exact and
deterministic; its cost is the piece count (the 40 x 20 torus: 800 pieces,
the 48-section cup: 194), which MuJoCo's mid-phase handles (a hold test of
the torus takes ~1.3 s, of a primitive 0.2-0.3 s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameter

#: Largest inward extent of a piece [m].
SHELL_DEPTH = 0.003
#: Triangles whose unit normals differ by less than this are coplanar.
FLAT_TOL = 1e-6


@dataclass(frozen=True, eq=False)
class ConvexPiece:
    """One convex piece of a surface.

    Attributes:
        vertices: shape=(2k, 3) [m]: the patch's k polygon corners, then the same moved ``depth`` inward.
        normal: The patch's unit outward normal (3,).
        depth: Inward extent [m].
        faces: Indices of the mesh triangles the patch covers.
    """

    vertices: np.ndarray
    normal: np.ndarray
    depth: float
    faces: tuple[int, ...]


def surface_pieces(vertices, faces, depth: float = SHELL_DEPTH) -> tuple[ConvexPiece, ...]:
    """The convex pieces of a closed mesh's surface (module doc).

    Args:
        vertices: shape=(n, 3) [m].
        faces: shape=(f, 3), wound outward (as :class:`fivehand.objects.MeshObject` stores them).
        depth: Largest inward extent [m], > 0.

    Raises:
        InvalidParameter: a non-positive depth, or faces that are not triangles.
    """
    import trimesh

    if not np.isfinite(depth) or depth <= 0:
        raise InvalidParameter("depth", depth, "a length > 0 m")
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces, dtype=np.int64)
    if f.ndim != 2 or f.shape[1] != 3 or v.ndim != 2 or v.shape[1] != 3:
        raise InvalidParameter("faces", f.shape, "triangles (f, 3) over vertices (n, 3)")
    mesh = trimesh.Trimesh(v, f, process=False)
    normals = np.asarray(mesh.face_normals)
    areas = np.asarray(mesh.area_faces)
    groups = _flat_convex_groups(mesh, normals, areas)
    centres = np.array([np.average(mesh.triangles_center[g], axis=0, weights=areas[g]) for g in groups])
    group_normals = np.array([normals[g[0]] for g in groups])
    thickness = _inward_thickness(mesh, centres, group_normals)
    pieces = []
    for g, n, t in zip(groups, group_normals, thickness):
        d = float(min(depth, 0.5 * t))
        corners = _polygon(v, f[g], n)
        pieces.append(ConvexPiece(np.vstack([corners, corners - d * n]), n.copy(), d, tuple(int(i) for i in g)))
    return tuple(pieces)


def _flat_convex_groups(mesh, normals: np.ndarray, areas: np.ndarray) -> list[list[int]]:
    """Faces grouped into flat convex patches (connected, coplanar, convex union), in face order."""
    parent = list(range(len(normals)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in mesh.face_adjacency:
        if np.linalg.norm(normals[a] - normals[b]) < FLAT_TOL:
            parent[find(int(b))] = find(int(a))
    groups: dict[int, list[int]] = {}
    for i in range(len(normals)):
        groups.setdefault(find(i), []).append(i)
    out: list[list[int]] = []
    faces = np.asarray(mesh.faces)
    v = np.asarray(mesh.vertices)
    for g in sorted(groups.values(), key=lambda g: g[0]):
        if len(g) > 1 and not _convex_union(v, faces[g], normals[g[0]], areas[g].sum()):
            out.extend([i] for i in g)
        else:
            out.append(g)
    return out


def _plane_coordinates(points: np.ndarray, n: np.ndarray) -> np.ndarray:
    """2-D coordinates of ``points`` (k, 3) in a plane of normal ``n``."""
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(n, a)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    return np.column_stack([points @ e1, points @ e2])


def _convex_union(v: np.ndarray, tris: np.ndarray, n: np.ndarray, area: float) -> bool:
    """True when coplanar triangles ``tris`` cover their 2-D convex hull (their union is convex)."""
    from scipy.spatial import ConvexHull

    idx = np.unique(tris)
    hull = ConvexHull(_plane_coordinates(v[idx], n))
    return bool(abs(hull.volume - area) <= 1e-9 * max(area, 1e-30) + 1e-14)


def _polygon(v: np.ndarray, tris: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Corners of a flat convex patch (its hull's vertices; a triangle's own three)."""
    if len(tris) == 1:
        return v[tris[0]].copy()
    from scipy.spatial import ConvexHull

    idx = np.unique(tris)
    hull = ConvexHull(_plane_coordinates(v[idx], n))
    return v[idx[hull.vertices]].copy()


def _inward_thickness(mesh, origins: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Distance [m] from each surface point along minus its normal to the next surface crossing
    (inf when the ray leaves without one, which a closed mesh does not allow)."""
    from trimesh.ray.ray_triangle import RayMeshIntersector

    start = origins - 1e-9 * normals
    locations, rays, _ = RayMeshIntersector(mesh).intersects_location(start, -normals, multiple_hits=True)
    out = np.full(len(origins), np.inf)
    if len(rays):
        d = np.einsum("ij,ij->i", locations - start[rays], -normals[rays])
        ok = d > 1e-7
        np.minimum.at(out, rays[ok], d[ok])
    return out

"""Triangle-mesh helpers shared by the polyhedral objects and meshes.

``vertices`` are shape=(k, 3) [m]; ``faces`` shape=(f, 3) vertex indices, wound
counter-clockwise seen from outside, so that the right-hand normal points out.
"""

from __future__ import annotations

import coal
import numpy as np

from .base import SurfaceSamples


def coal_convex(vertices: np.ndarray, faces: np.ndarray) -> coal.Convex:
    """A ``coal.Convex`` with these vertices and triangles (the shape must be convex).

    Distances to a ``coal.Convex`` are signed: negative when shapes overlap.

    coal allows a vertex fewer than :data:`MAX_CONVEX_NEIGHBOURS` neighbours ("Too many
    neighbors"): a hull with a hub of more (the pole of a fine UV sphere, the apex of a fine
    cone or a cap fanned from one vertex) is given without every other neighbour of a hub,
    until none is left (:func:`_thin_hubs`; the hull shrinks by the sag of that ring, a few um).
    """
    vertices, faces = np.asarray(vertices, dtype=float), np.asarray(faces, dtype=np.int64)
    if len(faces) and _degrees(faces, len(vertices)).max() >= MAX_CONVEX_NEIGHBOURS:
        vertices, faces = _thin_hubs(vertices, faces)
    points = coal.StdVec_Vec3s()
    for v in np.asarray(vertices, dtype=float):
        points.append(v)
    triangles = coal.StdVec_Triangle()
    for a, b, c in np.asarray(faces, dtype=int):
        triangles.append(coal.Triangle(int(a), int(b), int(c)))
    return coal.Convex(points, triangles)


#: coal stores a convex vertex's neighbour count in an unsigned char; it refuses 255 or more.
MAX_CONVEX_NEIGHBOURS = 255


def _degrees(faces: np.ndarray, n: int) -> np.ndarray:
    """Distinct neighbours of each of ``n`` vertices over the triangles' edges."""
    e = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    e = np.unique(e, axis=0)
    return np.bincount(e.ravel(), minlength=n)


def _thin_hubs(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hull of ``vertices`` thinned about its hubs (vertices of many neighbours).

    Less every other neighbour, in angular order about it, of the vertex of most neighbours,
    repeated (one hub at a time) until no vertex has :data:`MAX_CONVEX_NEIGHBOURS` or more
    (trimesh's hull, wound outward). A ring of n
    neighbours at distance r then sags by at most r (1 - cos(2 pi / n)) (a 400-section cone of
    3 cm radius: 4 um).
    """
    import trimesh

    v, f = vertices, faces
    for _ in range(16):
        deg = _degrees(f, len(v))
        hub = int(np.argmax(deg))
        if deg[hub] < MAX_CONVEX_NEIGHBOURS:
            break
        e = np.unique(np.sort(f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
        ring = np.concatenate([e[e[:, 0] == hub, 1], e[e[:, 1] == hub, 0]])
        d = v[ring] - v[hub]
        n = d.mean(axis=0)
        n /= np.linalg.norm(n)
        a = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        a /= np.linalg.norm(a)
        b = np.cross(n, a)
        ring = ring[np.argsort(np.arctan2(d @ b, d @ a), kind="stable")]
        keep = np.setdiff1d(np.arange(len(v)), ring[1::2])
        hull = trimesh.convex.convex_hull(v[keep])
        v, f = np.asarray(hull.vertices, dtype=float), np.asarray(hull.faces, dtype=np.int64)
    return v, f


def coal_bvh(vertices: np.ndarray, faces: np.ndarray) -> coal.BVHModelOBBRSS:
    """A ``coal.BVHModelOBBRSS`` of these triangles (any shape, convex or not).

    OBBRSS rather than OBB because coal implements distance queries only for
    RSS-type bounding volumes. Distances to a BVH are those to its triangle
    soup: >= 0, and 0 (not negative) when a shape overlaps it.
    """
    v = np.ascontiguousarray(vertices, dtype=float)
    f = np.ascontiguousarray(faces, dtype=np.int64)
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(f), len(v))
    bvh.addVertices(v)
    bvh.addTriangles(f)
    bvh.endModel()
    return bvh


def triangle_areas_normals(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Areas shape=(f,) [m^2] and unit outward normals shape=(f, 3) of the triangles."""
    v = np.asarray(vertices, dtype=float)[np.asarray(faces)]
    cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    twice_area = np.linalg.norm(cross, axis=1)
    return 0.5 * twice_area, cross / twice_area[:, None]


def sample_triangles(vertices: np.ndarray, faces: np.ndarray, n: int, rng: np.random.Generator) -> SurfaceSamples:
    """``n`` points uniform in area on the triangles, with their outward normals."""
    areas, normals = triangle_areas_normals(vertices, faces)
    tri = rng.choice(len(areas), size=n, p=areas / areas.sum())
    corners = np.asarray(vertices, dtype=float)[np.asarray(faces)[tri]]
    # uniform barycentric coordinates: fold the unit square onto the triangle
    u, w = rng.random(n), rng.random(n)
    fold = u + w > 1.0
    u[fold], w[fold] = 1.0 - u[fold], 1.0 - w[fold]
    points = corners[:, 0] + u[:, None] * (corners[:, 1] - corners[:, 0]) + w[:, None] * (corners[:, 2] - corners[:, 0])
    return SurfaceSamples(points, normals[tri].copy())

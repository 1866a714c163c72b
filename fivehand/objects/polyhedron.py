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
    """
    points = coal.StdVec_Vec3s()
    for v in np.asarray(vertices, dtype=float):
        points.append(v)
    triangles = coal.StdVec_Triangle()
    for a, b, c in np.asarray(faces, dtype=int):
        triangles.append(coal.Triangle(int(a), int(b), int(c)))
    return coal.Convex(points, triangles)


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

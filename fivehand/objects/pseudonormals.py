"""Which side of a closed triangle mesh a point is on, from its nearest surface point.

coal's BVH distance to a mesh is unsigned: it cannot tell a point 5 mm outside
from one 5 mm inside. Given the nearest point ``c`` of the mesh to a query point
``x`` and the triangle that holds ``c``, the sign of ``(x - c) . n`` is exact
when ``n`` is the angle-weighted pseudonormal of the feature of the triangle that
``c`` lies on (Bærentzen and Aanæs, "Signed distance computation using the angle
weighted pseudonormal", IEEE TVCG 11(3), 2005):

* inside the triangle: its face normal;
* on an edge: the sum of the two adjacent face normals;
* at a vertex: the sum over the incident triangles of their normals, each weighted
  by the triangle's angle at the vertex.

The mesh must be closed and consistently wound outward (what
:class:`~fivehand.objects.MeshObject` checks and ensures). Frames: the mesh's own;
lengths [m].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

#: A barycentric coordinate below this puts the point on the opposite edge (or vertex).
FEATURE_TOL = 1e-6


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.where(n > 0.0, n, 1.0)


@dataclass(frozen=True, eq=False)
class PseudoNormals:
    """The pseudonormals of a closed mesh, per triangle and feature.

    Attributes:
        vertices: shape=(k, 3) [m].
        faces: shape=(f, 3) vertex indices, wound outward.
        face_normals: shape=(f, 3), unit outward.
        edge_normals: shape=(f, 3, 3), unit; ``[t, j]`` is the pseudonormal of the
            edge of triangle t from its vertex j to vertex (j + 1) % 3.
        vertex_normals: shape=(k, 3), unit, angle-weighted.
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_normals: np.ndarray
    edge_normals: np.ndarray
    vertex_normals: np.ndarray

    @classmethod
    def of_mesh(cls, vertices: npt.ArrayLike, faces: npt.ArrayLike) -> PseudoNormals:
        """Pseudonormals of the closed mesh ``(vertices (k, 3), faces (f, 3))``."""
        v = np.asarray(vertices, dtype=float)
        f = np.asarray(faces, dtype=np.int64)
        tri = v[f]
        fn = _unit(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]))
        # edges: each undirected edge's normal is the sum of its two faces' normals
        a, b = f, np.roll(f, -1, axis=1)
        key = np.minimum(a, b) * len(v) + np.maximum(a, b)  # (f, 3)
        uniq, inverse = np.unique(key.ravel(), return_inverse=True)
        sums = np.zeros((len(uniq), 3))
        np.add.at(sums, inverse, np.repeat(fn, 3, axis=0))
        edge = _unit(sums)[inverse].reshape(len(f), 3, 3)
        # vertices: angle-weighted sum of the incident faces' normals
        vn = np.zeros_like(v)
        for j in range(3):
            e1 = _unit(tri[:, (j + 1) % 3] - tri[:, j])
            e2 = _unit(tri[:, (j + 2) % 3] - tri[:, j])
            angle = np.arccos(np.clip(np.einsum("ij,ij->i", e1, e2), -1.0, 1.0))
            np.add.at(vn, f[:, j], angle[:, None] * fn)
        return cls(v, f, fn, edge, _unit(vn))

    def normal_at(self, point: np.ndarray, triangle: int) -> np.ndarray:
        """The pseudonormal shape=(3,) at ``point`` (3,), a point of triangle ``triangle``."""
        a, b, c = self.vertices[self.faces[triangle]]
        lam = _barycentric(np.asarray(point, dtype=float), a, b, c)
        small = lam < FEATURE_TOL
        count = int(small.sum())
        if count == 0:
            return self.face_normals[triangle]
        if count == 1:  # on the edge opposite the small coordinate's vertex
            k = int(np.argmax(small))
            return self.edge_normals[triangle, (k + 1) % 3]
        return self.vertex_normals[self.faces[triangle, int(np.argmax(lam))]]

    def side(self, x: np.ndarray, nearest: np.ndarray, triangle: int) -> float:
        """+1 when ``x`` (3,) is outside the mesh, -1 inside, 0 on its surface.

        ``nearest`` (3,) is the mesh point nearest to ``x``, on triangle ``triangle``.
        """
        d = np.asarray(x, dtype=float) - np.asarray(nearest, dtype=float)
        return float(np.sign(d @ self.normal_at(nearest, triangle)))


def _barycentric(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Barycentric coordinates shape=(3,) of ``p`` (projected on the triangle's plane)."""
    v0, v1, v2 = b - a, c - a, p - a
    d00, d01, d11 = v0 @ v0, v0 @ v1, v1 @ v1
    d20, d21 = v2 @ v0, v2 @ v1
    den = d00 * d11 - d01 * d01
    lb = (d11 * d20 - d01 * d21) / den
    lc = (d00 * d21 - d01 * d20) / den
    return np.array([1.0 - lb - lc, lb, lc])


__all__ = ["FEATURE_TOL", "PseudoNormals"]

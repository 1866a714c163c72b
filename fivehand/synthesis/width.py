"""Widths of a convex polyhedron along its face normals, without the (vertices x faces) product.

The width along a unit direction n is max_v n.v - min_v n.v over the vertices.
The synthesiser needs it along every face normal of an object's convex hull
(:meth:`.object_model.ObjectModel.min_width`); the direct ``V @ N.T`` costs
memory and time in the product of vertices and faces.

:func:`face_widths` walks the polyhedron's edge graph instead (all directions
at once, in numpy): on a convex polyhedron a linear function has no local
minimum on the vertex graph but the global one (the simplex method's
argument), so from a start vertex, moving to the best neighbour while it is
strictly better ends at the exact extreme. Starts are the best of a few
hundred sampled vertices, so walks are a few steps; memory is linear in the
size of the polyhedron.
"""

from __future__ import annotations

import numpy as np

#: Vertices sampled for the start of every walk.
STARTS = 128


def _neighbours(n_vertices: int, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CSR adjacency (indptr, indices) of the edge graph of the triangles ``faces``."""
    a = faces.ravel()
    b = faces[:, [1, 2, 0]].ravel()
    key = np.unique(np.concatenate([a * n_vertices + b, b * n_vertices + a]))  # by source, then target
    src, dst = np.divmod(key, n_vertices)
    indptr = np.zeros(n_vertices + 1, dtype=np.int64)
    np.cumsum(np.bincount(src, minlength=n_vertices), out=indptr[1:])
    return indptr, dst


def lowest(
    vertices: np.ndarray,
    faces: np.ndarray,
    directions: np.ndarray,
    graph: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Min over the vertices v of d.v for each row d of ``directions``, exactly, by graph walks.

    Args:
        vertices: (k, 3) [m], with ``faces``: a closed convex polyhedron
            (every vertex extreme, e.g. a convex hull).
        faces: (f, 3) vertex indices, its triangles wound either way.
        directions: (m, 3).
        graph: the adjacency of ``faces`` if already computed (internal).
    """
    V = np.asarray(vertices, dtype=float)
    D = np.asarray(directions, dtype=float)
    if len(V) <= STARTS:
        return (D @ V.T).min(axis=1) if len(D) else np.zeros(0)
    indptr, indices = graph if graph is not None else _neighbours(len(V), np.asarray(faces, dtype=np.int64))
    degree = np.diff(indptr)
    sample = np.linspace(0, len(V) - 1, STARTS).astype(np.int64)
    cur = sample[np.argmin(D @ V[sample].T, axis=1)]
    value = np.einsum("ij,ij->i", V[cur], D)
    active = np.arange(len(D))
    while active.size:
        c = cur[active]
        deg = degree[c]
        group = np.repeat(np.arange(active.size), deg)
        first = np.cumsum(deg) - deg
        nbr = indices[np.repeat(indptr[c], deg) + np.arange(deg.sum()) - np.repeat(first, deg)]
        vals = np.einsum("ij,ij->i", V[nbr], D[active[group]])
        best = np.minimum.reduceat(vals, first)
        better = best < value[active]
        if not better.any():
            break
        hit = np.flatnonzero(vals == best[group])
        _, at = np.unique(group[hit], return_index=True)  # the first best neighbour of each direction
        choice = nbr[hit[at]]
        moved = active[better]
        cur[moved] = choice[better]
        value[moved] = best[better]
        active = moved
    return value


def face_widths(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Width [m] of the convex polyhedron (``vertices``, ``faces``) along each face's unit normal, (f,)."""
    V = np.asarray(vertices, dtype=float)
    F = np.asarray(faces, dtype=np.int64)
    t = V[F]
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    graph = _neighbours(len(V), F) if len(V) > STARTS else None
    return -lowest(V, F, -n, graph) - lowest(V, F, n, graph)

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
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter

if TYPE_CHECKING:
    import trimesh

    from ..objects import MeshObject, RigidObject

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


def surface_pieces(
    vertices: npt.ArrayLike, faces: npt.ArrayLike, depth: float = SHELL_DEPTH
) -> tuple[ConvexPiece, ...]:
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
    for g, n, t in zip(groups, group_normals, thickness, strict=False):
        d = float(min(depth, 0.5 * t))
        corners = _polygon(v, f[g], n)
        pieces.append(ConvexPiece(np.vstack([corners, corners - d * n]), n.copy(), d, tuple(int(i) for i in g)))
    return tuple(pieces)


def _flat_convex_groups(mesh: trimesh.Trimesh, normals: np.ndarray, areas: np.ndarray) -> list[list[int]]:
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


def _inward_thickness(mesh: trimesh.Trimesh, origins: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Distance [m] from each surface point along minus its normal to the next surface crossing.

    inf when the ray leaves without one, which a closed mesh does not allow.
    """
    from trimesh.ray.ray_triangle import RayMeshIntersector

    start = origins - 1e-9 * normals
    locations, rays, _ = RayMeshIntersector(mesh).intersects_location(start, -normals, multiple_hits=True)
    out = np.full(len(origins), np.inf)
    if len(rays):
        d = np.einsum("ij,ij->i", locations - start[rays], -normals[rays])
        ok = d > 1e-7
        np.minimum.at(out, rays[ok], d[ok])
    return out


# -- the simulation model of any mesh: convex pieces, capped, cached ---------------------------------------------------

#: Faces a body is simplified to (fast-simplification's quadric decimation) before it is decomposed
#: or given to MuJoCo; finer bodies cost time and memory without changing a hold.
SIM_FACE_BUDGET = 2000
#: Most convex pieces of one object (the decomposition is asked for at most this many; more bodies
#: are merged pairwise, the pair whose hull adds least volume first).
MAX_PIECES = 64
#: Most vertices of one piece (CoACD's ``max_ch_vertex``; a hull with more is decimated to it: a 3 cm ball
#: as 256 vertices is within 0.3 mm of the ball).
MAX_PIECE_VERTICES = 256
#: A piece thinner than this [m] (its width across its hull's facets) is a sliver: merged into the
#: nearest piece when the hull of the two adds at most :data:`SLIVER_MERGE_GAIN` of their volume,
#: otherwise dropped (it removes at most this much of the surface's thickness). MuJoCo refuses
#: pieces of near-zero volume ("mesh volume is too small").
SLIVER_WIDTH = 5e-4
SLIVER_MERGE_GAIN = 0.1
#: CoACD's settings: concavity threshold (fraction of the bounding-box diagonal), search effort, seed.
#: (20 iterations, 8 nodes, depth 2, 300 samples: on a 40 x 20 torus 4.5 s, 13 pieces, 95 % of the
#: surface within 1.0 mm of a piece, no piece more than 2.2 mm outside; CoACD's defaults: 16 s, 9
#: pieces, 1.5 and 2.2 mm.)
COACD_SETTINGS = {
    "threshold": 0.05,
    "mcts_iterations": 20,
    "mcts_nodes": 8,
    "mcts_max_depth": 2,
    "resolution": 300,
    "preprocess_mode": "off",
    "seed": 0,
}
#: A body whose hull's volume exceeds its own by at most this fraction is given as its hull.
CONVEX_VOLUME_TOL = 1e-3
#: Bump when the model's recipe changes, so that cached models are not reused.
SIM_MODEL_VERSION = 1


@dataclass(frozen=True, eq=False)
class SimModel:
    """A mesh object as MuJoCo collides it: convex pieces in the object frame.

    Attributes:
        pieces: shape=(k_i, 3) [m] vertices of each convex piece (MuJoCo takes each one's hull).
        method: ``"hull"`` (a convex mesh: its hull), ``"bodies"`` (the file's own closed
            bodies, all convex) or ``"coacd"`` (a convex decomposition of the non-convex bodies).
        faces: triangles of the mesh; ``simplified``: bodies simplified to :data:`SIM_FACE_BUDGET`.
        slivers_merged, slivers_dropped: pieces thinner than :data:`SLIVER_WIDTH` merged or dropped.
        digest: the content hash the model is cached under.
    """

    pieces: tuple[np.ndarray, ...]
    method: str
    faces: int
    simplified: int
    slivers_merged: int
    slivers_dropped: int
    digest: str


def sim_model(obj: MeshObject) -> SimModel:
    """The simulation model of a :class:`~fivehand.objects.MeshObject` (made once per mesh).

    Per closed body of the object (:attr:`~fivehand.objects.MeshObject.bodies`): a body over
    :data:`SIM_FACE_BUDGET` faces is simplified first; a convex body is one piece (its hull), a
    non-convex one is decomposed by CoACD (at most :data:`MAX_PIECES` pieces of at most
    :data:`MAX_PIECE_VERTICES` vertices). Then slivers are merged or dropped
    (:data:`SLIVER_WIDTH`) and the pieces capped at :data:`MAX_PIECES`. The model is cached
    by a SHA-256 of the bodies' vertices and faces and the recipe: in memory, and on disk in
    ``$FIVEHAND_CACHE_DIR/sim`` (else ``$XDG_CACHE_HOME/fivehand/sim``, ``~/.cache/fivehand/sim``;
    a cache that cannot be written is skipped).

    Raises:
        ObjectError: the mesh cannot be modelled (every piece a sliver: thinner than
            :data:`SLIVER_WIDTH` everywhere), naming the mesh.
        MissingDependency: a non-convex or over-budget mesh without the ``sim`` extra's
            ``coacd`` / ``fast-simplification``.
    """
    digest = _digest(obj)
    hit = _MODELS.get(digest)
    if hit is not None:
        return hit
    model = _load_cached(digest)
    if model is None:
        model = _build_model(obj, digest)
        _store_cached(model)
    if len(_MODELS) >= 16:
        _MODELS.pop(next(iter(_MODELS)))
    _MODELS[digest] = model
    return model


_MODELS: dict[str, SimModel] = {}


def _digest(obj: MeshObject) -> str:
    import hashlib
    import json

    h = hashlib.sha256()
    recipe = [
        SIM_MODEL_VERSION,
        CONVEX_VOLUME_TOL,
        SIM_FACE_BUDGET,
        MAX_PIECES,
        MAX_PIECE_VERTICES,
        SLIVER_WIDTH,
        SLIVER_MERGE_GAIN,
        sorted(COACD_SETTINGS.items()),
    ]
    h.update(json.dumps(recipe).encode())
    for v, f in obj.bodies:
        h.update(np.ascontiguousarray(v, dtype="<f8").tobytes())
        h.update(np.ascontiguousarray(f, dtype="<i8").tobytes())
        h.update(b"|")
    return h.hexdigest()


def _cache_dir() -> Path:
    import os

    base = os.environ.get("FIVEHAND_CACHE_DIR")
    if base:
        return Path(base) / "sim"
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(xdg) / "fivehand" / "sim"


def _load_cached(digest: str) -> SimModel | None:
    path = _cache_dir() / f"{digest[:32]}.npz"
    try:
        with np.load(path, allow_pickle=False) as z:
            if str(z["digest"]) != digest:
                return None
            method = str(z["method"])
            faces, simplified, merged, dropped = (int(x) for x in z["numbers"])
            counts = np.asarray(z["counts"], dtype=np.int64)
            points = np.asarray(z["points"], dtype=float)
    except (OSError, ValueError, KeyError):
        return None
    pieces = tuple(np.split(points, np.cumsum(counts)[:-1])) if len(counts) else ()
    return SimModel(pieces, method, faces, simplified, merged, dropped, digest)


def _store_cached(model: SimModel) -> None:
    import io

    from .._util.atomic import write_bytes_atomic

    numbers = [model.faces, model.simplified, model.slivers_merged, model.slivers_dropped]
    buf = io.BytesIO()
    np.savez(
        buf,
        digest=np.array(model.digest),
        method=np.array(model.method),
        numbers=np.array(numbers, dtype=np.int64),
        counts=np.array([len(p) for p in model.pieces], dtype=np.int64),
        points=np.vstack(model.pieces) if model.pieces else np.zeros((0, 3)),
    )
    try:
        path = _cache_dir() / f"{model.digest[:32]}.npz"
        path.parent.mkdir(parents=True, exist_ok=True)
        write_bytes_atomic(path, buf.getvalue(), force=True)
    except Exception:  # noqa: BLE001 - a cache that cannot be written is skipped
        pass


def _build_model(obj: MeshObject, digest: str) -> SimModel:
    import trimesh

    from .._util.errors import ObjectError

    faces = sum(len(f) for _, f in obj.bodies)
    pieces: list[np.ndarray] = []
    simplified, decomposed = 0, False
    for v, f in obj.bodies:
        body = trimesh.Trimesh(v, f, process=False)
        if _hull_fits(body):
            pieces.append(_limit_vertices(np.asarray(body.convex_hull.vertices, dtype=float)))
            simplified += len(f) > SIM_FACE_BUDGET and len(body.convex_hull.vertices) > MAX_PIECE_VERTICES
            continue
        if len(f) > SIM_FACE_BUDGET:
            body = _simplify(body)
            simplified += 1
        pieces.extend(_coacd(body))
        decomposed = True
    pieces, merged, dropped = _handle_slivers(pieces)
    if not pieces:
        raise ObjectError(
            obj.source,
            f"cannot be modelled for simulation: every convex piece is thinner than {SLIVER_WIDTH * 1e3:g} mm",
        )
    pieces = _cap(pieces, MAX_PIECES)
    method = "coacd" if decomposed else ("hull" if len(obj.bodies) == 1 else "bodies")
    return SimModel(tuple(pieces), method, faces, simplified, merged, dropped, digest)


def _hull_fits(body: trimesh.Trimesh) -> bool:
    """True when the body is convex for the hold test.

    Its hull's volume exceeds its own by at most :data:`CONVEX_VOLUME_TOL` (a 3 cm ball's dents
    of ~10 um; trimesh's ``is_convex`` is strict down to round-off and coplanar faces split
    differently).
    """
    hull = body.convex_hull
    return bool(hull.volume - abs(body.volume) <= CONVEX_VOLUME_TOL * max(hull.volume, 1e-30))


def _simplify(body: trimesh.Trimesh) -> trimesh.Trimesh:
    """``body`` decimated to :data:`SIM_FACE_BUDGET` faces (fast-simplification).

    Or ``body`` as it is when decimation does not keep it closed.
    """
    from .._util.errors import MissingDependency

    try:
        import fast_simplification  # noqa: F401 - trimesh's simplify_quadric_decimation uses it
    except ImportError:
        raise MissingDependency("fast-simplification", "sim", "simplifying a fine mesh for the hold test") from None
    out = body.simplify_quadric_decimation(face_count=SIM_FACE_BUDGET)
    return out if out.is_watertight and out.volume > 0 else body


def _coacd(body: trimesh.Trimesh) -> list[np.ndarray]:
    """CoACD's convex pieces of a closed body (vertices of each)."""
    from .._util.errors import MissingDependency

    try:
        import coacd
    except ImportError:
        raise MissingDependency("coacd", "sim", "the convex decomposition of a non-convex mesh") from None
    coacd.set_log_level("error")
    parts = coacd.run_coacd(
        coacd.Mesh(np.asarray(body.vertices, dtype=float), np.asarray(body.faces, dtype=np.int64)),
        max_convex_hull=MAX_PIECES,
        max_ch_vertex=MAX_PIECE_VERTICES,
        **COACD_SETTINGS,
    )
    return [_limit_vertices(np.asarray(v, dtype=float)) for v, _ in parts]


def _limit_vertices(points: np.ndarray) -> np.ndarray:
    """A convex point set of at most :data:`MAX_PIECE_VERTICES` vertices.

    Its hull's vertices, or when they are more, that many of them by farthest-point sampling
    (deterministic: from the one farthest from their mean). Their hull lies inside the original
    one and, spread evenly, within a small sag of it.
    """
    from scipy.spatial import ConvexHull, QhullError

    try:
        points = points[ConvexHull(points).vertices]
    except (QhullError, ValueError):
        return points
    if len(points) <= MAX_PIECE_VERTICES:
        return points
    chosen = [int(np.argmax(np.linalg.norm(points - points.mean(axis=0), axis=1)))]
    d = np.linalg.norm(points - points[chosen[0]], axis=1)
    for _ in range(MAX_PIECE_VERTICES - 1):
        k = int(np.argmax(d))
        chosen.append(k)
        d = np.minimum(d, np.linalg.norm(points - points[k], axis=1))
    return points[np.sort(chosen)]


def _hull_stats(points: np.ndarray) -> tuple[float, float]:
    """(volume [m^3], width [m]: the smallest extent across a hull facet) of a point set; (0, 0) if flat."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):
        return 0.0, 0.0
    normals = hull.equations[:, :3]
    ext = points @ normals.T
    width = float(np.min(ext.max(axis=0) - ext.min(axis=0)))
    return float(hull.volume), width


def _handle_slivers(pieces: list[np.ndarray]) -> tuple[list[np.ndarray], int, int]:
    """Pieces with the slivers merged into their nearest piece or dropped (:data:`SLIVER_WIDTH`)."""
    stats = [_hull_stats(p) for p in pieces]
    keep = [p for p, (vol, w) in zip(pieces, stats, strict=False) if w >= SLIVER_WIDTH]
    keep_vol = [vol for p, (vol, w) in zip(pieces, stats, strict=False) if w >= SLIVER_WIDTH]
    slivers = [p for p, (vol, w) in zip(pieces, stats, strict=False) if w < SLIVER_WIDTH]
    merged = dropped = 0
    for s in slivers:
        if not keep:
            dropped += 1
            continue
        c = s.mean(axis=0)
        near = int(np.argmin([np.min(np.linalg.norm(k - c, axis=1)) for k in keep]))
        union = np.vstack([keep[near], s])
        vol, w = _hull_stats(union)
        if w >= SLIVER_WIDTH and vol <= (1.0 + SLIVER_MERGE_GAIN) * keep_vol[near]:
            keep[near], keep_vol[near] = _limit_vertices(_hull_points(union)), vol
            merged += 1
        else:
            dropped += 1
    return keep, merged, dropped


def _hull_points(points: np.ndarray) -> np.ndarray:
    from scipy.spatial import ConvexHull

    return points[ConvexHull(points).vertices]


def _cap(pieces: list[np.ndarray], limit: int) -> list[np.ndarray]:
    """At most ``limit`` pieces, merging the pair whose merged hull adds the least volume first.

    Of the pairs of each piece and its 3 nearest (by centroid), the one whose merged hull adds
    the least volume is merged first, until ``limit`` remain.
    """
    pieces = list(pieces)
    while len(pieces) > limit:
        vols = np.array([_hull_stats(p)[0] for p in pieces])
        C = np.array([p.mean(axis=0) for p in pieces])
        pairs: set[tuple[int, int]] = set()
        for i in range(len(pieces)):
            d = np.linalg.norm(C - C[i], axis=1)
            d[i] = np.inf
            pairs.update((min(i, int(j)), max(i, int(j))) for j in np.argsort(d, kind="stable")[:3])
        gain, i, j = min(
            (_hull_stats(np.vstack([pieces[i], pieces[j]]))[0] - vols[i] - vols[j], i, j) for i, j in sorted(pairs)
        )
        union = _limit_vertices(_hull_points(np.vstack([pieces[i], pieces[j]])))
        pieces = [p for k, p in enumerate(pieces) if k not in (i, j)] + [union]
    return pieces


def sim_model_error(obj: RigidObject) -> str | None:
    """Why the hold test cannot model ``obj`` (a mesh whose :func:`sim_model` fails), or None.

    Raises:
        MissingDependency: as :func:`sim_model` (an install problem, not the mesh's).
    """
    from .._util.errors import ObjectError
    from ..objects import MeshObject

    if not isinstance(obj, MeshObject):
        return None
    try:
        sim_model(obj)
    except ObjectError as exc:
        return str(exc)
    return None

"""Mesh intake: what is wrong with a triangle mesh, a repair that fixes it, and its bodies.

:func:`inspect_mesh` welds the vertices by position (trimesh's merge) and
splits the triangles into **bodies**: the connected components of triangles
joined across *manifold* edges (edges of exactly two triangles). A VHACD-style
file of several closed bodies, even bodies that share vertices or edges, thus
comes apart into its bodies instead of being welded into one broken surface.
It then names every defect it finds:

* ``degenerate``: triangles of zero area (fewer than 3 distinct corners, or
  collinear ones);
* ``duplicate``: triangles on the same three vertices as another (e.g. a file
  holding the same body twice);
* ``non_manifold``: edges of three or more triangles that do not come apart
  into closed bodies;
* ``holes``: boundary loops (edges of one triangle), counted;
* ``winding``: triangles wound against their neighbours;
* ``inverted``: a body whose triangles all wind inward (negative volume):
  flipped without asking (the file's convention, not a defect of the shape).

:func:`repair_mesh` applies the repairs that fix the defects it can: dropping
degenerate and duplicate triangles, re-winding (``trimesh.repair.fix_winding``), closing each
hole by a fan of triangles about its centre; a repair is suggested (``repair: true`` in an
object spec) only when it was tried and the result is a closed mesh. Non-manifold
edges have no repair here. Everything it uses is a dependency of fivehand
(trimesh; the union of overlapping bodies by manifold3d).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import cast

import numpy as np
import numpy.typing as npt
import trimesh

#: A triangle whose area is below this fraction of the squared bounding-box diagonal is degenerate.
DEGENERATE_AREA = 1e-14


@dataclass(frozen=True)
class MeshCheck:
    """What :func:`inspect_mesh` found (counts; all 0 / empty for a clean closed mesh).

    Attributes:
        faces: Triangles after the weld.
        bodies: Face indices of each body (components across manifold edges), largest first.
        closed: Per body, True when it is watertight with consistent winding and volume != 0.
        degenerate: Zero-area triangles.
        duplicate: Triangles on the same vertices as an earlier one.
        non_manifold: Edges of 3 or more triangles.
        holes: Boundary loops (closed chains of edges of one triangle).
        open_edges: Edges of one triangle.
        winding: Bodies whose winding is inconsistent.
        inverted: Bodies wound inward (negative volume; flipped by the intake).
    """

    faces: int
    bodies: tuple[np.ndarray, ...] = field(repr=False)
    closed: tuple[bool, ...]
    degenerate: int
    duplicate: int
    non_manifold: int
    holes: int
    open_edges: int
    winding: int
    inverted: int

    @property
    def ok(self) -> bool:
        """True when every body is closed and nothing needs a repair (inverted bodies are flipped)."""
        return all(self.closed) and not (self.degenerate or self.duplicate or self.holes or self.winding)

    def defects(self) -> list[str]:
        """One phrase per defect found, naming it and its count."""
        out = []
        if self.non_manifold:
            out.append(f"{self.non_manifold} non-manifold edges (3+ triangles on one edge)")
        if self.holes:
            out.append(f"{self.holes} holes ({self.open_edges} open edges)")
        if self.winding:
            out.append(f"inconsistent winding in {self.winding} of {len(self.bodies)} bodies")
        if self.degenerate:
            out.append(f"{self.degenerate} degenerate (zero-area) triangles")
        if self.duplicate:
            out.append(f"{self.duplicate} duplicate triangles")
        if not (self.non_manifold or self.holes or self.winding or self.degenerate or self.duplicate) and not all(
            self.closed
        ):
            out.append(f"{self.closed.count(False)} of {len(self.bodies)} bodies enclose no volume")
        return out


def weld(vertices: npt.ArrayLike, faces: npt.ArrayLike) -> trimesh.Trimesh:
    """The mesh with coincident vertices merged (trimesh's default weld), nothing else changed."""
    return trimesh.Trimesh(np.asarray(vertices, dtype=float), np.asarray(faces, dtype=np.int64), process=True)


def inspect_mesh(mesh: trimesh.Trimesh) -> MeshCheck:
    """The defects of a welded mesh (:func:`weld`) and its bodies (module doc)."""
    faces = np.asarray(mesh.faces, dtype=np.int64)
    v = np.asarray(mesh.vertices, dtype=float)
    diag2 = float(np.sum(np.ptp(v, axis=0) ** 2)) if len(v) else 0.0
    area = np.asarray(mesh.area_faces)
    degenerate = int(
        np.count_nonzero(
            (area <= DEGENERATE_AREA * diag2)
            | (faces[:, 0] == faces[:, 1])
            | (faces[:, 1] == faces[:, 2])
            | (faces[:, 0] == faces[:, 2])
        )
    )
    unique_faces = np.unique(np.sort(faces, axis=1), axis=0)
    duplicate = len(faces) - len(unique_faces)
    edges = np.sort(mesh.edges, axis=1)
    _, counts = np.unique(
        np.sort(unique_faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0, return_counts=True
    )  # duplicates are their own defect
    non_manifold_edges = int(np.count_nonzero(counts > 2))
    open_edge_list = edges[trimesh.grouping.group_rows(edges, require_count=1)]
    holes = _loops(open_edge_list)
    labels = trimesh.graph.connected_component_labels(mesh.face_adjacency, node_count=len(faces))
    bodies = [np.flatnonzero(labels == k) for k in np.unique(labels)]
    bodies.sort(key=lambda b: (-len(b), int(b[0])))
    closed, winding, inverted = [], 0, 0
    for b in bodies:
        sub = trimesh.Trimesh(v, faces[b], process=False)
        sub.remove_unreferenced_vertices()
        good_winding = bool(sub.is_winding_consistent)
        winding += not good_winding
        tight = bool(sub.is_watertight)
        vol = float(sub.volume) if tight and good_winding else 0.0
        inverted += vol < 0.0
        closed.append(tight and good_winding and abs(vol) > 0.0)
    # edges of 3+ triangles that the split into closed bodies explains are not a defect
    explained = all(closed) and len(bodies) > 1
    return MeshCheck(
        len(faces),
        tuple(bodies),
        tuple(closed),
        degenerate,
        duplicate,
        0 if explained else non_manifold_edges,
        holes,
        len(open_edge_list),
        winding,
        inverted,
    )


def _loops(open_edges: np.ndarray) -> int:
    """Number of connected chains of boundary edges (holes)."""
    if not len(open_edges):
        return 0
    nodes = np.unique(open_edges)
    return len(trimesh.graph.connected_components(open_edges, nodes=nodes, min_len=1))


def repair_mesh(mesh: trimesh.Trimesh) -> tuple[trimesh.Trimesh, tuple[str, ...]]:
    """A copy of ``mesh`` with the repairs of the module doc applied; returns it and what was done.

    Nothing is claimed that did not happen: each entry of the returned tuple says
    what changed (e.g. ``"filled 2 holes"``), and the caller re-inspects the result.
    """
    m = mesh.copy()
    done = []
    before = inspect_mesh(m)
    if before.degenerate:
        # trimesh annotates height as a float, but None (not specified) is its documented zero-normal test
        keep: np.ndarray = np.asarray(m.nondegenerate_faces(height=None), dtype=bool)  # type: ignore[arg-type]
        diag2 = float(np.sum(np.ptp(m.vertices, axis=0) ** 2))
        keep &= np.asarray(m.area_faces) > DEGENERATE_AREA * diag2
        m.update_faces(keep)
        m.remove_unreferenced_vertices()
        m.merge_vertices()
        done.append(f"removed {int((~keep).sum())} degenerate triangles")
    if before.duplicate:
        _, first = np.unique(np.sort(m.faces, axis=1), axis=0, return_index=True)
        keep = np.zeros(len(m.faces), dtype=bool)
        keep[first] = True
        m.update_faces(keep)
        m.remove_unreferenced_vertices()
        done.append(f"removed {before.duplicate} duplicate triangles")
    if before.winding:
        trimesh.repair.fix_winding(m)
        done.append(f"re-wound the triangles of {before.winding} bodies (trimesh.repair.fix_winding)")
    check = inspect_mesh(m)
    if check.holes and not check.winding:
        m = _fill_holes(m)
        after = inspect_mesh(m)
        done.append(f"filled {check.holes - after.holes} of {check.holes} holes (a fan about each one's centre)")
    return m, tuple(done)


def _fill_holes(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """``mesh`` with each boundary loop closed by a fan of triangles about the loop's centroid.

    The fan is wound like the triangles along the loop (trimesh's ``fill_holes`` closes only
    3- and 4-edge holes). Right for the flat or gently curved, star-shaped holes of scans and cut-off meshes.
    """
    f = np.asarray(mesh.faces, dtype=np.int64)
    v = np.asarray(mesh.vertices, dtype=float)
    directed = f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    undirected = np.sort(directed, axis=1)
    boundary = directed[trimesh.grouping.group_rows(undirected, require_count=1)]
    if not len(boundary):
        return mesh.copy()
    nodes = np.unique(boundary)
    loops = trimesh.graph.connected_components(boundary, nodes=nodes, min_len=1)
    new_v, new_f = [v], [f]
    next_index = len(v)
    loop_of = np.full(len(v), -1)
    for k, loop in enumerate(loops):
        loop_of[np.asarray(loop, dtype=np.int64)] = k
    centres = np.array([v[np.asarray(loop, dtype=np.int64)].mean(axis=0) for loop in loops])
    new_v.append(centres)
    c = next_index + loop_of[boundary[:, 0]]
    new_f.append(np.column_stack([boundary[:, 1], boundary[:, 0], c]))
    return trimesh.Trimesh(np.vstack(new_v), np.vstack(new_f), process=False)


def repairable(mesh: trimesh.Trimesh) -> tuple[bool, tuple[str, ...]]:
    """(True, what it does) when :func:`repair_mesh` turns ``mesh`` into a closed mesh (tried here)."""
    fixed, done = repair_mesh(mesh)
    return (bool(done) and inspect_mesh(fixed).ok), done


def union_of_bodies(bodies: list[trimesh.Trimesh]) -> trimesh.Trimesh | None:
    """The closed surface of the union of closed ``bodies`` (manifold3d), or None when it fails.

    Bodies that neither overlap nor touch are returned as they are, concatenated.
    """
    if _disjoint(bodies):
        return cast(trimesh.Trimesh, trimesh.util.concatenate(bodies))
    try:
        out = trimesh.boolean.union(bodies, engine="manifold")
    except Exception:  # noqa: BLE001 - manifold3d missing or failing: the caller refuses the mesh
        return None
    if not isinstance(out, trimesh.Trimesh) or not out.is_watertight or out.volume <= 0:
        return None
    return out


def _disjoint(bodies: list[trimesh.Trimesh]) -> bool:
    """True when no two bodies' bounding boxes meet (then the union is the bodies side by side)."""
    boxes = np.array([b.bounds for b in bodies])
    for i in range(len(boxes)):
        lo = np.maximum(boxes[i, 0], boxes[i + 1 :, 0])
        hi = np.minimum(boxes[i, 1], boxes[i + 1 :, 1])
        if np.any(np.all(lo <= hi, axis=1)):
            return False
    return True


__all__ = ["MeshCheck", "inspect_mesh", "repair_mesh", "repairable", "union_of_bodies", "weld"]

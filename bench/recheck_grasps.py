"""Re-check synthesised grasps from scratch, with code independent of the synthesiser.

Reads a ``fivehand synthesize`` results folder (``jobs/<id>.json`` and the
``grasps/<id>-<k>.json`` files) and checks every grasp again:

* the hand from the URDF by yourdfpy (forward kinematics, joint limits and
  collision geometry; not Pinocchio, not the synthesiser's shapes); each link's
  cylinder with its two end spheres is a capsule;
* the object by closed forms (sphere, box, cylinder; pyramid and prism by their
  face planes and trimesh's point-triangle distances), a mesh by trimesh (its
  queries run in millimetres, see ``MM``);
* distances between the hand's capsules, spheres and palm box in closed form
  (segment-segment, point-segment, point-box; a segment against a box by a
  bounded scalar minimisation of a convex function);
* force closure by an LP (scipy ``linprog``, HiGHS) on 8-edge friction pyramids.

Checks (a grasp passes a row when every contact or link does):

1. ``joint limits``: q within the URDF's limits (1e-9 rad);
2. ``penetration <= 1 mm, no self-collision``: no link deeper than 1 mm in the
   object (its deepest point: capsules and spheres by their core, the palm box
   both ways: its surface in the object, the object's surface in it); no pair of
   links the hand registers for self-collision overlapping (closed forms);
3. ``reported forces: equilibrium and reported cones``: sum of forces and
   torques about the COM with the weight within 1e-6 N (N m); each force inside
   the friction cone of its reported normal;
4. ``contact positions within 1 mm of both surfaces``: the object's and the
   contact link's;
5. ``contact normals within 15 deg of the real normal cone``: the reported normal
   against the object's normal cone at the point (the cone spanned by the outward
   normals of the faces through the point's projection on the surface);
6. ``contact normals within 15 deg of the true contact normal``: the true normal is
   the object's where the object has one (inside a face, on a smooth surface); at
   an edge, rim, corner or apex, where the object's normal cone is wider, it is the
   touching link's surface normal there (from a capsule's or sphere's core, a box's
   face), the only direction a smooth finger can push along; where both have an
   edge (the palm box within 1 mm of its edge on an object's edge or vertex) any
   direction in both normal cones (the reported one if it is, else the link cone's
   nearest);
7. ``force closure with the real normals``: the LP with the true normals;
8. ``reported forces inside the real friction cones``: each force (> 1e-6 N)
   within atan(mu) + 0.25 deg of the true normal.

It also counts the *loaded* contacts (force > 1 mN) within 15 deg of the real
normal cone, and gives the worst angle. Print a markdown table; ``--json``
writes the per-grasp record.

Run, on the job set of ``bench/jobs/physical.yaml``::

    .venv/bin/python bench/recheck_grasps.py --synthesize bench/jobs/physical.yaml --out /tmp/recheck
    .venv/bin/python bench/recheck_grasps.py /tmp/recheck          # re-check an existing folder
    .venv/bin/python bench/recheck_grasps.py --write-meshes bench/jobs/meshes   # the torus and the cup
"""

from __future__ import annotations

import argparse
import io
import json
import math
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh
import yourdfpy
from scipy.optimize import linprog, minimize_scalar, nnls

#: Contact gap and penetration bound [m] (the synthesiser's, restated).
TOL = 1e-3
#: Largest angle between a reported normal and the real normal cone.
NORMAL_ANGLE = math.radians(15.0)
#: Slack of "inside the real friction cone" [rad] (the synthesiser's normals of curved surfaces
#: carry ~1e-4 rad of GJK error; the QP puts forces on the pyramid's edges).
CONE_SLACK = math.radians(0.25)
#: A contact is loaded above this force [N].
LOADED = 1e-3
#: Faces within this distance [m] of a point's projection span its normal cone.
FEATURE = 1e-5
#: Friction-pyramid edges of the force-closure LP.
EDGES = 8
#: trimesh queries run in millimetres: ``closest_point`` merges two candidate faces whose
#: squared distances differ by < 1e-8 (its ``tol.merge``), in metres faces ~1e-5 m apart.
MM = 1000.0

ROWS = (
    ("limits", "joint limits"),
    ("collision", "penetration ≤ 1 mm, no self-collision"),
    ("reported", "reported forces: equilibrium and reported cones"),
    ("positions", "contact positions within 1 mm of both surfaces"),
    ("normals", "**contact normals within 15° of the object's real normal cone at the point**"),
    ("true_normals", "contact normals within 15° of the true contact normal"),
    ("closure", "force closure with the real normals"),
    ("real_cones", "**reported forces inside the real friction cones**"),
)


# -- geometry in closed form ------------------------------------------------------------------


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def point_segment(p, a, b) -> float:
    ab = b - a
    t = 0.0 if ab @ ab == 0 else float(np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def segment_segment(p1, q1, p2, q2) -> float:
    """Distance between segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    eps = 1e-18
    if a <= eps and e <= eps:
        return float(np.linalg.norm(r))
    if a <= eps:
        s, t = 0.0, float(np.clip(f / e, 0.0, 1.0))
    else:
        c = d1 @ r
        if e <= eps:
            s, t = float(np.clip(-c / a, 0.0, 1.0)), 0.0
        else:
            b = d1 @ d2
            den = a * e - b * b
            s = float(np.clip((b * f - c * e) / den, 0.0, 1.0)) if den > eps else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t, s = 0.0, float(np.clip(-c / a, 0.0, 1.0))
            elif t > 1.0:
                t, s = 1.0, float(np.clip((b - c) / a, 0.0, 1.0))
    return float(np.linalg.norm((p1 + s * d1) - (p2 + t * d2)))


def box_sdf(P, T, h):
    """Signed distance of points P (n, 3) to the box of half sides h at pose T (4, 4)."""
    local = (np.atleast_2d(P) - T[:3, 3]) @ T[:3, :3]
    q = np.abs(local) - h
    return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(np.max(q, axis=1), 0.0)


def min_along_segment(f, a, b) -> float:
    """min over the segment ab of a convex function f of a point (bounded Brent + both ends)."""
    g = lambda t: float(f((a + t * (b - a))[None])[0])  # noqa: E731
    r = minimize_scalar(g, bounds=(0.0, 1.0), method="bounded", options={"xatol": 1e-10})
    return min(r.fun, g(0.0), g(1.0))


# -- objects ------------------------------------------------------------------------------------


class Obj:
    """An object in its own frame: sdf, projection on the surface, normal cone, COM, surface samples."""

    convex = True

    def sdf(self, P):  # pragma: no cover
        raise NotImplementedError

    def project(self, p):  # pragma: no cover
        raise NotImplementedError

    def cone(self, q):  # pragma: no cover
        """Outward normals (k, 3) spanning the normal cone at the surface point q."""
        raise NotImplementedError


class SphereObj(Obj):
    def __init__(self, r):
        self.r = r
        self.com, self.max_radius = np.zeros(3), r
        self.mesh = trimesh.creation.icosphere(6, r)

    def sdf(self, P):
        return np.linalg.norm(np.atleast_2d(P), axis=1) - self.r

    def project(self, p):
        return self.r * unit(p)

    def cone(self, q):
        return unit(q)[None]


class BoxObj(Obj):
    def __init__(self, h):
        self.h = np.asarray(h, dtype=float)
        self.com, self.max_radius = np.zeros(3), float(np.linalg.norm(self.h))
        self.mesh = trimesh.creation.box(2 * self.h)

    def sdf(self, P):
        return box_sdf(P, np.eye(4), self.h)

    def project(self, p):
        q = np.clip(p, -self.h, self.h)
        if np.any(np.abs(p) > self.h):
            return q
        k = int(np.argmin(self.h - np.abs(p)))  # inside: to the nearest face
        q[k] = math.copysign(self.h[k], p[k])
        return q

    def cone(self, q):
        return np.array([math.copysign(1.0, q[i]) * np.eye(3)[i] for i in range(3) if abs(q[i]) >= self.h[i] - FEATURE])


class CylinderObj(Obj):
    def __init__(self, r, height):
        self.r, self.hz = r, height / 2
        self.com, self.max_radius = np.zeros(3), math.hypot(r, height / 2)
        self.mesh = trimesh.creation.cylinder(r, height, sections=256)

    def sdf(self, P):
        P = np.atleast_2d(P)
        dr = np.hypot(P[:, 0], P[:, 1]) - self.r
        dz = np.abs(P[:, 2]) - self.hz
        return np.hypot(np.maximum(dr, 0), np.maximum(dz, 0)) + np.minimum(np.maximum(dr, dz), 0.0)

    def project(self, p):
        rho = math.hypot(p[0], p[1])
        radial = np.array([p[0], p[1], 0.0]) / rho if rho > 0 else np.array([1.0, 0.0, 0.0])
        dr, dz = rho - self.r, abs(p[2]) - self.hz
        if dr > 0 or dz > 0:  # outside: clamp
            return np.r_[min(rho, self.r) * radial[:2], np.clip(p[2], -self.hz, self.hz)]
        if dr > dz:
            return np.r_[self.r * radial[:2], p[2]]
        return np.r_[p[0], p[1], math.copysign(self.hz, p[2])]

    def cone(self, q):
        out = []
        rho = math.hypot(q[0], q[1])
        if rho >= self.r - FEATURE:
            out.append(np.array([q[0] / rho, q[1] / rho, 0.0]))
        if abs(q[2]) >= self.hz - FEATURE:
            out.append(np.array([0.0, 0.0, math.copysign(1.0, q[2])]))
        return np.array(out)


class PolyObj(Obj):
    """A convex polyhedron from its vertices (its hull): planes for the sign and the cone,
    trimesh's point-triangle distances over all faces for the projection."""

    def __init__(self, vertices, com):
        self.mesh = trimesh.convex.convex_hull(np.asarray(vertices, dtype=float))
        self.com = np.asarray(com, dtype=float)
        self.max_radius = float(np.max(np.linalg.norm(self.mesh.vertices - self.com, axis=1)))
        n = self.mesh.face_normals
        self.planes = np.c_[n, np.einsum("ij,ij->i", n, self.mesh.triangles[:, 0])]

    def sdf(self, P):
        P = np.atleast_2d(P)
        plane = P @ self.planes[:, :3].T - self.planes[:, 3]
        inside = np.max(plane, axis=1)
        out = np.array([np.linalg.norm(p - self.project(p)) for p in P])
        return np.where(inside > 0, out, inside)

    def project(self, p):
        tri = self.mesh.triangles
        c = trimesh.triangles.closest_point(tri, np.repeat(np.asarray(p)[None], len(tri), axis=0))
        return c[int(np.argmin(np.linalg.norm(c - p, axis=1)))]

    def cone(self, q):
        d = np.abs(self.planes[:, :3] @ q - self.planes[:, 3])
        n = self.planes[d <= FEATURE, :3]
        return np.unique(np.round(n, 12), axis=0)


def winding_numbers(mesh: trimesh.Trimesh, P: np.ndarray, chunk: int = 64) -> np.ndarray:
    """The generalised winding number of each point of P (k, 3) in a closed mesh: 1 inside, 0 outside.

    The sum over the triangles of their solid angles at the point over 4 pi (van Oosterom and
    Strackee's formula), in chunks of points.
    """
    tri = np.asarray(mesh.triangles, dtype=float)
    out = np.empty(len(P))
    for i in range(0, len(P), chunk):
        T = tri[None] - P[i : i + chunk, None, None, :]  # (c, f, 3, 3)
        a, b, c = T[..., 0, :], T[..., 1, :], T[..., 2, :]
        la, lb, lc = (np.linalg.norm(x, axis=-1) for x in (a, b, c))
        num = np.einsum("...i,...i->...", a, np.cross(b, c))
        den = (
            la * lb * lc
            + np.einsum("...i,...i->...", a, b) * lc
            + np.einsum("...i,...i->...", b, c) * la
            + np.einsum("...i,...i->...", c, a) * lb
        )
        out[i : i + chunk] = np.sum(2.0 * np.arctan2(num, den), axis=-1) / (4.0 * np.pi)
    return out


class MeshObj(Obj):
    """A triangle mesh, by trimesh (in millimetres, see MM): closest points over all faces near
    the point, inside/outside by its ray tests, an inside confirmed by the winding number."""

    convex = False

    def __init__(self, mesh: trimesh.Trimesh):
        self.mesh = mesh
        self.mm = mesh.copy().apply_scale(MM)
        self.com = np.asarray(mesh.center_mass, dtype=float)
        self.max_radius = float(np.max(np.linalg.norm(mesh.vertices - self.com, axis=1)))

    def sdf(self, P):
        P = np.atleast_2d(P)
        d = -trimesh.proximity.signed_distance(self.mm, P * MM) / MM
        # trimesh's sign can be wrong near thin features of a fine mesh (a point 1 mm outside a
        # 100k-face blob read as 1 mm inside): every point it calls inside is confirmed by the
        # winding number, exact for a closed surface
        inside = np.flatnonzero(d < -1e-6)
        if len(inside):
            outside = inside[winding_numbers(self.mesh, P[inside]) < 0.5]
            d[outside] = -d[outside]
        return d

    def project(self, p):
        c, _, _ = trimesh.proximity.closest_point(self.mm, np.asarray(p)[None] * MM)
        return c[0] / MM

    def cone(self, q):
        tri = self.mesh.triangles
        c = trimesh.triangles.closest_point(tri, np.repeat(np.asarray(q)[None], len(tri), axis=0))
        near = np.linalg.norm(c - q, axis=1) <= FEATURE
        return self.mesh.face_normals[near]


def triangle_from_sides(a, b, c):
    """The prism's documented triangle: A at the origin, B on +x, C above (|BC| = a, |CA| = b,
    |AB| = c), then moved so that its centroid is at the origin."""
    x = (b * b + c * c - a * a) / (2 * c)
    t = np.array([[0.0, 0.0], [c, 0.0], [x, math.sqrt(max(b * b - x * x, 0.0))]])
    return t - t.mean(axis=0)


def make_obj(spec) -> Obj:
    kind = spec["type"]
    if kind == "sphere":
        return SphereObj(spec["radius"])
    if kind == "box":
        h = np.asarray(spec["half_extents"]) if "half_extents" in spec else np.asarray(spec["size"]) / 2
        return BoxObj(h)
    if kind == "cylinder":
        return CylinderObj(spec["radius"], spec["height"])
    if kind == "pyramid":  # base z = 0 centred on z, apex (0, 0, h); COM at h / 4
        s, h = spec["base_side"] / 2, spec["height"]
        return PolyObj([[s, s, 0], [-s, s, 0], [-s, -s, 0], [s, -s, 0], [0, 0, h]], [0, 0, h / 4])
    if kind == "prism":  # the triangle extruded along z over [-L/2, L/2]; COM at its centroid
        t = triangle_from_sides(*spec["sides"]) if "sides" in spec else np.asarray(spec["vertices"], dtype=float)
        half = spec["length"] / 2
        return PolyObj(np.vstack([np.c_[t, np.full(3, -half)], np.c_[t, np.full(3, half)]]), np.r_[t.mean(axis=0), 0])
    if kind == "mesh":
        m = trimesh.load(spec["path"], force="mesh")
        m.apply_scale(spec.get("scale", 1.0))
        return PolyObj(m.vertices, m.center_mass) if m.is_convex else MeshObj(m)
    raise ValueError(f"unknown object type {kind!r}")


def cone_angle(v, G) -> float:
    """Angle [rad] from the unit vector v to the cone spanned by the rows of G (NNLS projection)."""
    lam, _ = nnls(np.asarray(G, dtype=float).T, np.asarray(v, dtype=float))
    p = np.asarray(G).T @ lam
    if np.linalg.norm(p) < 1e-12:
        return float(max(math.acos(np.clip(g @ v, -1, 1)) for g in G)) if len(G) else math.pi
    return math.acos(float(np.clip(p @ v / np.linalg.norm(p), -1.0, 1.0)))


def nearest_in_cone(v, G):
    """The unit direction of the cone spanned by the rows of G nearest to v."""
    lam, _ = nnls(np.asarray(G, dtype=float).T, np.asarray(v, dtype=float))
    p = np.asarray(G).T @ lam
    if np.linalg.norm(p) < 1e-12:
        return np.asarray(G)[int(np.argmax(np.asarray(G) @ v))]
    return unit(p)


# -- the hand, by yourdfpy ------------------------------------------------------------------------


@dataclass
class LinkShape:
    link: str
    kind: str  # "capsule" | "sphere" | "box"
    a: np.ndarray  # capsule end, sphere centre, box pose (4, 4)
    b: np.ndarray | None
    r: float
    h: np.ndarray | None = None


@dataclass
class HandModel:
    robot: yourdfpy.URDF
    lower: dict
    upper: dict
    pairs: list = field(default_factory=list)

    def shapes(self, q: dict) -> list[LinkShape]:
        """Every link's collision shapes in the wrist frame at q: cylinders as capsules (each
        end is the centre of a sphere of its radius, of its link or the next: the URDF spells a
        capsule so), other spheres, boxes."""
        self.robot.update_cfg(q)
        cyl, sph, box = [], [], []
        for name, link in self.robot.link_map.items():
            T = self.robot.get_transform(name, self.robot.base_link)
            for c in link.collisions:
                M = T @ (c.origin if c.origin is not None else np.eye(4))
                g = c.geometry
                if g.cylinder is not None:
                    z = M[:3, 2] * g.cylinder.length / 2
                    cyl.append((name, M[:3, 3] - z, M[:3, 3] + z, g.cylinder.radius))
                elif g.sphere is not None:
                    sph.append((name, M[:3, 3], g.sphere.radius))
                elif g.box is not None:
                    box.append((name, M, np.asarray(g.box.size) / 2))
        out, inside = [], set()
        for name, a, b, r in cyl:
            for end in (a, b):
                at = [k for k, (_, c, rs) in enumerate(sph) if abs(rs - r) < 1e-12 and np.linalg.norm(c - end) < 1e-9]
                if not at:
                    raise SystemExit(f"{name}: a cylinder end without a sphere of its radius; not a capsule")
                inside |= {k for k in at if sph[k][0] == name}  # its own end spheres are in the capsule
            out.append(LinkShape(name, "capsule", a, b, r))
        out += [LinkShape(name, "sphere", c, None, r) for k, (name, c, r) in enumerate(sph) if k not in inside]
        out += [LinkShape(name, "box", M, None, 0.0, h) for name, M, h in box]
        return out


def hand_model(params: dict) -> HandModel:
    """The hand of ``params`` by yourdfpy, and the link pairs the hand checks for self-collision
    (its registered pairs: a property of the model, read from ``fivehand.load_hand``)."""
    import fivehand
    from fivehand.hand.render import render_urdf

    hp = fivehand.HandParameters(**params)
    robot = yourdfpy.URDF.load(
        io.StringIO(render_urdf(hp)), build_scene_graph=True, load_meshes=False, build_collision_scene_graph=False
    )
    lower = {j: robot.joint_map[j].limit.lower for j in robot.actuated_joint_names}
    upper = {j: robot.joint_map[j].limit.upper for j in robot.actuated_joint_names}
    cm = fivehand.load_hand(hp).collision_model
    link = [g.name.rsplit("_", 1)[0] for g in cm.geometryObjects]
    pairs = sorted({tuple(sorted((link[p.first], link[p.second]))) for p in cm.collisionPairs})
    return HandModel(robot, lower, upper, [p for p in pairs if p[0] != p[1]])


def shape_shape(s: LinkShape, t: LinkShape) -> float:
    """Signed distance between two hand shapes (closed forms; box-box is not needed here)."""
    if s.kind == "box" and t.kind == "box":
        raise SystemExit("box-box pairs are not handled")
    if t.kind == "box":
        s, t = t, s
    if s.kind == "box":
        f = lambda P: box_sdf(P, s.a, s.h)  # noqa: E731
        if t.kind == "sphere":
            return float(f(t.a[None])[0]) - t.r
        return min_along_segment(f, t.a, t.b) - t.r
    if s.kind == "sphere" and t.kind == "sphere":
        return float(np.linalg.norm(s.a - t.a)) - s.r - t.r
    if s.kind == "sphere":
        s, t = t, s
    if t.kind == "sphere":
        return point_segment(t.a, s.a, s.b) - s.r - t.r
    return segment_segment(s.a, s.b, t.a, t.b) - s.r - t.r


def shape_depth(s: LinkShape, obj: Obj, T: np.ndarray) -> float:
    """Signed distance of a hand shape's deepest point to the object (< 0 inside), object at T."""
    R, t = T[:3, :3], T[:3, 3]
    local = lambda P: (np.atleast_2d(P) - t) @ R  # noqa: E731
    if s.kind == "sphere":
        return float(obj.sdf(local(s.a))[0]) - s.r
    if s.kind == "capsule":
        if obj.convex:
            return min_along_segment(lambda P: obj.sdf(local(P)), s.a, s.b) - s.r
        n = max(2, int(np.linalg.norm(s.b - s.a) / 1e-4) + 1)  # 0.1 mm: at most 0.05 mm shallow
        P = s.a + np.linspace(0, 1, n)[:, None] * (s.b - s.a)
        return float(np.min(obj.sdf(local(P)))) - s.r
    # the palm box: its surface in the object, and the object's surface in it
    M, h = s.a, s.h
    surface, _ = trimesh.sample.sample_surface(obj.mesh, 60000, seed=0)
    world = surface @ R.T + t
    inside = -box_sdf(world, M, h)
    deep_obj = float(np.max(inside, initial=0.0))
    step = 5e-4
    axes = [np.linspace(-x, x, int(2 * x / step) + 2) for x in h]
    G = np.array(np.meshgrid(*axes, indexing="ij")).reshape(3, -1).T
    G = G[np.any(np.isclose(np.abs(G), h), axis=1)] @ M[:3, :3].T + M[:3, 3]
    centre = t + R @ obj.com
    G = G[np.linalg.norm(G - centre, axis=1) <= obj.max_radius + 0.002]
    deep_box = -float(np.min(obj.sdf(local(G)))) if len(G) else -np.inf
    return -max(deep_obj, deep_box, -np.inf)


def link_cone(p, s: LinkShape) -> np.ndarray:
    """Outward normals (k, 3) spanning the normal cone of hand shape ``s`` at its surface point
    nearest to ``p``: one for a capsule or a sphere (from its core); for a box, the normals of
    the faces whose planes ``p`` is within TOL of (several near an edge or a corner)."""
    if s.kind == "sphere":
        return unit(p - s.a)[None]
    if s.kind == "capsule":
        ab = s.b - s.a
        tt = float(np.clip((p - s.a) @ ab / (ab @ ab), 0.0, 1.0))
        return unit(p - (s.a + tt * ab))[None]
    local = s.a[:3, :3].T @ (p - s.a[:3, 3])
    near = [k for k in range(3) if abs(local[k]) >= s.h[k] - TOL]
    return np.array([math.copysign(1.0, local[k]) * s.a[:3, k] for k in near])


def point_to_shape(p, s: LinkShape) -> float:
    if s.kind == "sphere":
        return abs(float(np.linalg.norm(p - s.a)) - s.r)
    if s.kind == "capsule":
        return abs(point_segment(p, s.a, s.b) - s.r)
    return abs(float(box_sdf(p[None], s.a, s.h)[0]))


# -- force closure by an LP ---------------------------------------------------------------------


def pyramid(n, mu):
    e = np.array([1.0, 0.0, 0.0]) if abs(n[2]) > 0.9 else np.array([0.0, 0.0, 1.0])
    t1 = unit(np.cross(n, e))
    t2 = np.cross(n, t1)
    return [
        n + mu * (math.cos(2 * math.pi * j / EDGES) * t1 + math.sin(2 * math.pi * j / EDGES) * t2) for j in range(EDGES)
    ]


def force_closure(points, normals, mu, com, rho) -> bool:
    W = np.array(
        [np.r_[f, np.cross(p - com, f) / rho] for p, n in zip(points, normals, strict=False) for f in pyramid(n, mu)]
    )
    if np.linalg.matrix_rank(W.T, tol=1e-9 * np.abs(W).max()) < 6:
        return False
    m = len(W)
    A_eq = np.vstack([np.c_[W.T, np.zeros(6)], np.r_[np.ones(m), 0.0]])
    r = linprog(
        np.r_[np.zeros(m), -1.0],
        A_ub=np.c_[-np.eye(m), np.ones(m)],
        b_ub=np.zeros(m),
        A_eq=A_eq,
        b_eq=np.r_[np.zeros(6), 1.0],
        bounds=[(None, None)] * (m + 1),
        method="highs",
    )
    return bool(r.status == 0 and r.x[-1] > 1e-9)


# -- one grasp ----------------------------------------------------------------------------------


def recheck(hand: HandModel, obj: Obj, grasp: dict, q: dict, job: dict) -> dict:
    T = np.asarray(grasp["object_pose"], dtype=float)
    R, t = T[:3, :3], T[:3, 3]
    mu = float(job["mu"])
    mass = float(job["object_spec"]["mass"])
    g = np.asarray(job["gravity"], dtype=float)
    com = R @ obj.com + t
    out: dict = {}
    out["limits"] = all(hand.lower[j] - 1e-9 <= q[j] <= hand.upper[j] + 1e-9 for j in hand.lower)
    shapes = hand.shapes(q)
    depth = 0.0
    for s in shapes:
        if s.kind == "box":
            reach = float(np.linalg.norm(s.h))
            far = np.linalg.norm(s.a[:3, 3] - com) > obj.max_radius + reach + 0.005
        else:
            mid = s.a if s.b is None else (s.a + s.b) / 2
            reach = s.r + (0.0 if s.b is None else np.linalg.norm(s.b - s.a) / 2)
            far = np.linalg.norm(mid - com) > obj.max_radius + reach + 0.005
        if not far:
            depth = max(depth, -shape_depth(s, obj, T))
    by_link: dict[str, list] = {}
    for s in shapes:
        by_link.setdefault(s.link, []).append(s)
    clash = min(
        (shape_shape(a, b) for la, lb in hand.pairs for a in by_link.get(la, ()) for b in by_link.get(lb, ())),
        default=np.inf,
    )
    out["penetration"], out["self_clearance"] = depth, clash
    out["collision"] = depth <= TOL + 1e-9 and clash >= -1e-9
    P = np.array([c["position"] for c in grasp["contacts"]])
    N = np.array([c["normal"] for c in grasp["contacts"]])
    F = np.array([c["force"] for c in grasp["contacts"]])
    resid_f = F.sum(axis=0) + mass * g
    resid_m = np.cross(P - com, F).sum(axis=0)
    fn = np.einsum("ij,ij->i", F, N)
    ft = np.linalg.norm(F - fn[:, None] * N, axis=1)
    out["reported"] = bool(
        np.linalg.norm(resid_f) <= 1e-6
        and np.linalg.norm(resid_m) <= 1e-6
        and np.all(fn >= -1e-9)
        and np.all(ft <= mu * fn + 1e-6)
    )
    gaps, link_gaps, angles, true_angles, true_normals, force_angles = [], [], [], [], [], []
    for c, p, n, f in zip(grasp["contacts"], P, N, F, strict=False):
        pl = R.T @ (p - t)
        gaps.append(abs(float(obj.sdf(pl)[0])))
        near = min(by_link[c["link"]], key=lambda s: point_to_shape(p, s))
        link_gaps.append(point_to_shape(p, near))
        q_surf = obj.project(pl)
        G = obj.cone(q_surf) @ R.T  # outward, wrist frame
        if len(G) == 0:
            raise SystemExit(f"no face within {FEATURE} m of the projection of {p}")
        angles.append(cone_angle(-n, G))
        # the true contact normal: the object's where it has one, else (edge, rim, corner, apex)
        # the touching link's surface normal there, the only direction it can push along; where
        # both have edges (the palm box's edge on an object's edge), any direction in both cones
        L = link_cone(p, near)
        if len(G) == 1:
            true = -G[0]
        elif len(L) == 1:
            true = L[0]
        elif cone_angle(n, L) <= CONE_SLACK and cone_angle(-n, G) <= CONE_SLACK:
            true = n
        else:
            true = nearest_in_cone(n, L)
        true_normals.append(true)
        true_angles.append(math.acos(float(np.clip(true @ n, -1.0, 1.0))))
        fnorm = float(np.linalg.norm(f))
        force_angles.append(math.acos(float(np.clip(true @ f / fnorm, -1.0, 1.0))) if fnorm > 1e-6 else 0.0)
    loaded = np.linalg.norm(F, axis=1) > LOADED
    out["positions"] = max(gaps) <= TOL and max(link_gaps) <= TOL
    out["normals"] = max(angles) <= NORMAL_ANGLE
    out["closure"] = force_closure(P, true_normals, mu, com, obj.max_radius)
    out["true_normals"] = max(true_angles) <= NORMAL_ANGLE
    out["real_cones"] = max(force_angles) <= math.atan(mu) + CONE_SLACK
    out["angles"] = [math.degrees(a) for a in angles]
    out["true_angles"] = [math.degrees(a) for a in true_angles]
    out["loaded"] = loaded.tolist()
    out["forces"] = np.linalg.norm(F, axis=1).tolist()
    out["links"] = [c["link"] for c in grasp["contacts"]]
    out["object_gap"], out["link_gap"] = max(gaps), max(link_gaps)
    out["cone_excess"] = [math.degrees(a - math.atan(mu)) for a in force_angles]
    return out


# -- the results folder -------------------------------------------------------------------------


def load_results(folder: Path):
    """(job dict, grasp dict, q {joint: angle}, rank, job id) of every grasp in a results folder.

    Reads both grasp forms: a ``fivehand-grasp/1`` document (q by joint name, the pose as
    position and ``quaternion_xyzw``) and the earlier one (q in Pinocchio's order, with the
    ``grasps/`` file's ``{joint: angle}``, and a 4x4 pose). ``object_pose`` is made 4x4.
    """
    for path in sorted((folder / "jobs").glob("*.json")):
        result = json.loads(path.read_text())
        for rank, grasp in enumerate(result["grasps"], start=1):
            q = grasp["q"]
            if not isinstance(q, dict):
                q = json.loads((folder / "grasps" / f"{result['job_id']}-{rank}.json").read_text())["q"]
            pose = grasp["object_pose"]
            if isinstance(pose, dict):
                from scipy.spatial.transform import Rotation

                T = np.eye(4)
                T[:3, :3] = Rotation.from_quat(pose["quaternion_xyzw"]).as_matrix()
                T[:3, 3] = pose["position"]
                grasp = dict(grasp, object_pose=T.tolist())
            yield result["job"], grasp, q, rank, path.stem


def names_of(folder: Path) -> dict:
    manifest = json.loads((folder / "manifest.json").read_text())
    return {j["job_id"]: j.get("object") or j.get("name") for j in manifest.get("jobs", [])}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", nargs="?", help="a fivehand synthesize results folder")
    ap.add_argument("--synthesize", metavar="JOBS.yaml", help="run fivehand synthesize on it into --out first")
    ap.add_argument("--out", help="results folder for --synthesize")
    ap.add_argument("--json", help="write the per-grasp records here")
    ap.add_argument("--write-meshes", metavar="DIR", help="write the job set's torus and cup STL files and exit")
    args = ap.parse_args(argv)
    if args.write_meshes:
        write_meshes(Path(args.write_meshes))
        return
    folder = Path(args.folder or args.out or "")
    if args.synthesize:
        if not args.out:
            ap.error("--synthesize needs --out")
        subprocess.run(
            [sys.executable, "-m", "fivehand", "synthesize", args.synthesize, "--out", args.out, "--quiet"], check=True
        )
    if not (folder / "jobs").is_dir():
        ap.error(f"{folder} is not a results folder")
    names = names_of(folder)
    hands, objs, records = {}, {}, []
    for job, grasp, q, rank, job_id in load_results(folder):
        hkey = json.dumps(job["hand"], sort_keys=True)
        if hkey not in hands:
            hands[hkey] = hand_model(job["hand"])
        okey = json.dumps(job["object_spec"], sort_keys=True)
        if okey not in objs:
            objs[okey] = make_obj(job["object_spec"])
        r = recheck(hands[hkey], objs[okey], grasp, q, job)
        r.update(
            job_id=job_id,
            rank=rank,
            kind=grasp["kind"],
            object=names.get(job_id, job["object_spec"]["type"]),
            mu=job["mu"],
            side=job["hand"].get("side", "right"),
        )
        records.append(r)
        print(".", end="", flush=True, file=sys.stderr)
    print(file=sys.stderr)
    report(records)
    if args.json:
        Path(args.json).write_text(json.dumps(records, indent=1, default=float))


def report(records) -> None:
    n = len(records)
    print(
        f"\n{n} grasps ({sum(r['kind'] == 'precision' for r in records)} precision, "
        f"{sum(r['kind'] == 'power' for r in records)} power)\n"
    )
    print("| check | grasps passing |\n|---|---|")
    for key, label in ROWS:
        print(f"| {label} | {sum(bool(r[key]) for r in records)} / {n} |")
    for key, what in (("angles", "the real normal cone"), ("true_angles", "the true contact normal")):
        angles = [a for r in records for a, ld in zip(r[key], r["loaded"], strict=False) if ld]
        within = sum(a <= math.degrees(NORMAL_ANGLE) for a in angles)
        print(
            f"\nloaded contacts (> {LOADED * 1e3:g} mN) within 15° of {what}: {within} / {len(angles)}"
            f" ({100 * within / max(len(angles), 1):.1f} %)"
        )
        worst = max(
            (
                (a, r["links"][k], r["object"], r["forces"][k])
                for r in records
                for k, (a, ld) in enumerate(zip(r[key], r["loaded"], strict=False))
                if ld
            ),
            default=None,
        )
        if worst:
            print(f"worst loaded contact: {worst[0]:.2f}° off, {worst[1]} on the {worst[2]}, carrying {worst[3]:.2f} N")
    excess = [(e, r["links"][k], r["object"]) for r in records for k, e in enumerate(r["cone_excess"])]
    e = max(excess)
    print(f"largest force angle beyond atan(mu): {e[0]:.2f}° ({e[1]} on the {e[2]})")
    print(
        f"largest penetration {max(r['penetration'] for r in records) * 1e3:.2f} mm; largest contact gap to the "
        f"object {max(r['object_gap'] for r in records) * 1e3:.2f} mm, to the link "
        f"{max(r['link_gap'] for r in records) * 1e3:.2f} mm"
    )
    print(
        "\n| object | grasps | positions | normals in cone | true normals | closure | real cones |\n"
        "|---|---|---|---|---|---|---|"
    )
    for name in sorted({r["object"] for r in records}):
        sel = [r for r in records if r["object"] == name]
        cells = " | ".join(
            str(sum(bool(r[k]) for r in sel)) for k in ("positions", "normals", "true_normals", "closure", "real_cones")
        )
        print(f"| {name} | {len(sel)} | {cells} |")


# -- the job set's meshes -----------------------------------------------------------------------


def torus() -> trimesh.Trimesh:
    """Torus: major radius 3.5 cm, tube radius 1.2 cm (a 2.3 cm hole), 40 x 20 sections."""
    return trimesh.creation.torus(0.035, 0.012, major_sections=40, minor_sections=20)


def cup() -> trimesh.Trimesh:
    """Open-top cup: outer radius 3 cm, 8 cm high, 4 mm wall, 5 mm bottom; a revolved profile."""
    R, H, w, b = 0.03, 0.08, 0.004, 0.005
    return trimesh.creation.revolve(
        np.array([[0, 0], [R, 0], [R, H], [R - w, H], [R - w, b], [0, b]], float), sections=48
    )


def write_meshes(folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    for name, m in (("torus", torus()), ("cup", cup())):
        assert m.is_watertight and not m.is_convex
        m.export(folder / f"{name}.stl")
        print(f"wrote {folder / name}.stl ({len(m.faces)} triangles)")


if __name__ == "__main__":
    main()

"""Non-convex meshes on their real surface: a torus and an open-top cup, against trimesh.

The synthesiser measures a non-convex mesh through a coal BVH signed by
pseudonormals (:mod:`fivehand.synthesis.distances`); the reference here is
trimesh's own proximity queries (``closest_point``, ``signed_distance``,
``contains``, which use rtree and ray tests, not coal). Synthesised grasps of
both meshes are re-checked against trimesh: every contact on the real surface
(not on the hull's cap over the torus's hole or the cup's opening), normals
in the mesh's normal cone there, penetration and gaps to the real surface.
"""

from __future__ import annotations

import math

import coal
import numpy as np
import pinocchio as pin
import pytest
import trimesh
from scipy.optimize import nnls

import fivehand
from fivehand import HandParameters
from fivehand.objects import MeshObject
from fivehand.objects.pseudonormals import PseudoNormals
from fivehand.synthesis import SynthesisJob, synthesize
from fivehand.synthesis.distances import BOX_ROUNDING, coal_transform, distance_to_object
from fivehand.synthesis.hand_model import ContactShape
from fivehand.synthesis.object_model import object_model

#: Torus: major radius 3.5 cm, tube radius 1.2 cm (hole radius 2.3 cm).
TORUS_R, TORUS_r = 0.035, 0.012
#: Cup: outer radius 3 cm, height 8 cm, wall 4 mm, bottom 5 mm; open at z = 8 cm.
CUP_R, CUP_H, CUP_WALL, CUP_BOTTOM = 0.03, 0.08, 0.004, 0.005


def torus_mesh() -> trimesh.Trimesh:
    return trimesh.creation.torus(TORUS_R, TORUS_r, major_sections=48, minor_sections=24)


def cup_mesh() -> trimesh.Trimesh:
    """The open-top cup: a revolved profile (outer wall, rim, inner wall, inner bottom)."""
    profile = [
        [0.0, 0.0],
        [CUP_R, 0.0],
        [CUP_R, CUP_H],
        [CUP_R - CUP_WALL, CUP_H],
        [CUP_R - CUP_WALL, CUP_BOTTOM],
        [0.0, CUP_BOTTOM],
    ]
    return trimesh.creation.revolve(np.array(profile), sections=48)


MESHES = {"torus": torus_mesh, "cup": cup_mesh}


@pytest.fixture(scope="module", params=sorted(MESHES))
def mesh(request):
    m = MESHES[request.param]()
    assert m.is_watertight and not m.is_convex
    return request.param, m


#: trimesh's queries run on the mesh in millimetres: ``closest_point`` takes two candidate faces
#: whose squared distances differ by less than ``tol.merge`` (1e-8) for the same point and picks
#: one by its normal, which in metres merges faces up to ~1e-5 m apart at sub-millimetre range.
MM = 1000.0


def closest(m, P):
    """trimesh's closest points (n, 3), distances (n,) [m] and triangles of ``P`` (n, 3) [m]."""
    c, d, tri = trimesh.proximity.closest_point(m_mm(m), np.asarray(P) * MM)
    return c / MM, d / MM, tri


def signed(m, P):
    """trimesh's signed distance [m] of ``P`` (n, 3), in the fivehand sign (< 0 inside)."""
    return -trimesh.proximity.signed_distance(m_mm(m), np.asarray(P) * MM) / MM


def m_mm(m):
    key = id(m)
    if _MM.get(key, (None,))[0] is not m:
        _MM[key] = (m, m.copy().apply_scale(MM))
    return _MM[key][1]


_MM: dict = {}


def sphere_shape(r) -> ContactShape:
    return ContactShape("index_tip", "index", coal.Sphere(r), 0, pin.SE3.Identity(), "sphere", r, 0.0, np.zeros(3))


def capsule_shape(r, h) -> ContactShape:
    return ContactShape(
        "index_middle", "index", coal.Capsule(r, 2 * h), 0, pin.SE3.Identity(), "capsule", r, h, np.zeros(3)
    )


def probe_points(name, m, n, rng):
    """Points around and inside the mesh, many where its hull lies: the hole, the cup's cavity."""
    lo, hi = m.bounds
    P = rng.uniform(lo - 0.015, hi + 0.015, size=(n, 3))
    if name == "torus":  # in the hole and just above it
        Q = rng.uniform([-0.02, -0.02, -0.01], [0.02, 0.02, 0.01], size=(n // 3, 3))
    else:  # in the cavity and just over the rim
        rho = (CUP_R - CUP_WALL) * np.sqrt(rng.random(n // 3))
        th = rng.uniform(0, 2 * np.pi, n // 3)
        Q = np.column_stack([rho * np.cos(th), rho * np.sin(th), rng.uniform(CUP_BOTTOM, CUP_H + 0.01, n // 3)])
    return np.vstack([P, Q])


def test_pseudonormal_side_equals_trimesh_containment(mesh):
    name, m = mesh
    P = probe_points(name, m, 600, np.random.default_rng(1))
    nearest, dist, tri = closest(m, P)
    keep = dist > 1e-6  # on the surface the side is 0
    pn = PseudoNormals.of_mesh(m.vertices, m.faces)
    side = np.array([pn.side(x, c, int(t)) for x, c, t in zip(P[keep], nearest[keep], tri[keep], strict=False)])
    inside = m.contains(P[keep])
    assert np.array_equal(side < 0, inside)
    assert inside.any() and (~inside).any()


def test_sphere_distances_equal_trimesh(mesh):
    """Signed distance of a pad (sphere) and its contact point: trimesh's signed distance of the
    centre minus the radius, and trimesh's closest point; the normal from the centre to it."""
    name, m = mesh
    obj = MeshObject(m.vertices, m.faces, mass=0.1)
    om = object_model(obj)
    assert om.hull is not None and not om.is_convex
    r = 0.006
    rng = np.random.default_rng(2)
    P = probe_points(name, m, 150, rng)
    sd = signed(m, P)
    nearest, _, _ = closest(m, P)
    q = rng.standard_normal(4)
    M = pin.SE3(pin.Quaternion(q / np.linalg.norm(q)).matrix(), rng.uniform(-0.1, 0.1, 3)).homogeneous
    shape = sphere_shape(r)
    for x, s, c in zip(P, sd, nearest, strict=False):
        T = np.eye(4)
        T[:3, 3] = x
        d = distance_to_object(shape, coal_transform(M @ T), om, coal_transform(M))
        assert d.distance == pytest.approx(s - r, abs=1e-7), x
        if abs(s) > 1e-4:  # a unique nearest point (the probes are not on the medial axis)
            p = M[:3, :3].T @ (d.point_object - M[:3, 3])
            assert np.allclose(p, c, atol=1e-6)
            n = M[:3, :3].T @ d.normal
            expected = (c - x) / np.linalg.norm(c - x) * (1.0 if s > 0 else -1.0)
            assert np.allclose(n, expected, atol=1e-5)


def test_hull_caps_are_not_the_surface():
    """A pad in the torus's hole or the cup's cavity is where the hull is solid: the real
    distance is the gap to the inner wall (closed forms of the tessellated surfaces)."""
    r = 0.005
    om = object_model(MeshObject(torus_mesh().vertices, torus_mesh().faces, mass=0.1))
    d = distance_to_object(sphere_shape(r), coal_transform(np.eye(4)), om, coal_transform(np.eye(4)))
    # the inner equator is a 48-gon of circumradius R - r_tube: its apothem is the nearest distance
    assert d.distance == pytest.approx((TORUS_R - TORUS_r) * math.cos(math.pi / 48) - r, abs=1e-7)
    cup = cup_mesh()
    om = object_model(MeshObject(cup.vertices, cup.faces, mass=0.1))
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, CUP_BOTTOM + 0.02]  # in the cavity, 2 cm over its bottom
    d = distance_to_object(sphere_shape(r), coal_transform(T), om, coal_transform(np.eye(4)))
    assert d.distance == pytest.approx(0.02 - r, abs=1e-7)
    assert np.allclose(d.normal, [0.0, 0.0, -1.0], atol=1e-9)  # pushing on the cavity's bottom


@pytest.mark.parametrize("gap", [2e-3, 4e-4, -4e-4])
def test_palm_box_on_the_cups_bottom(gap):
    """The palm box (its +z face) under the cup's flat outer bottom (z = 0), also slightly
    into it: the signed distance is the gap, the normal +z, the point on the bottom."""
    from fivehand.synthesis.object_model import box_convex

    h = np.array([0.026, 0.028, 0.0135])
    palm = ContactShape("wrist", None, box_convex(h), 0, pin.SE3.Identity(), "box", 0.0, 0.0, h)
    cup = cup_mesh()
    om = object_model(MeshObject(cup.vertices, cup.faces, mass=0.1))
    T = np.eye(4)
    T[:3, 3] = [0.004, -0.003, -h[2] - gap]
    d = distance_to_object(palm, coal_transform(T), om, coal_transform(np.eye(4)))
    assert d.distance == pytest.approx(gap, abs=1e-9)
    assert np.allclose(d.normal, [0.0, 0.0, 1.0], atol=1e-9)
    assert abs(d.point_object[2]) < 1e-12 and math.hypot(*d.point_object[:2]) <= CUP_R


def test_capsule_distances_bracket_trimesh(mesh):
    """A capsule whose axis stays outside: its signed distance lies between trimesh's on the axis
    sampled at spacing s and that minus s/2 (a distance is 1-Lipschitz), minus the radius. An
    axis that reaches inside: at least the radius deep. Its pair is on the mesh."""
    name, m = mesh
    om = object_model(MeshObject(m.vertices, m.faces, mass=0.1))
    rng = np.random.default_rng(3)
    r, h, n_axis = 0.007, 0.012, 241
    spacing = 2 * h / (n_axis - 1)
    centres = probe_points(name, m, 60, rng)
    for x in centres:
        u = rng.standard_normal(3)
        u /= np.linalg.norm(u)
        T = np.eye(4)
        T[:3, :3] = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), u).matrix()
        T[:3, 3] = x
        d = distance_to_object(capsule_shape(r, h), coal_transform(T), om, coal_transform(np.eye(4)))
        axis = x + np.linspace(-h, h, n_axis)[:, None] * u
        axis_min = float(np.min(signed(m, axis)))
        if axis_min > spacing / 2:  # the axis is outside: the distance is exact
            assert axis_min - r - spacing / 2 - 1e-7 <= d.distance <= axis_min - r + 1e-7
        else:  # the axis reaches inside: at least r deep, and never shallower than it
            assert d.distance <= -r + spacing / 2 + 1e-7
        _, gap, _ = closest(m, d.point_object[None])
        assert gap[0] < 1e-7  # the contact point is on the real surface


# -- synthesised grasps, re-checked against trimesh ------------------------------------------

HAND = HandParameters()
MU = 0.8


@pytest.fixture(scope="module")
def grasps(mesh, tmp_path_factory):
    name, m = mesh
    path = tmp_path_factory.mktemp(name) / f"{name}.stl"
    m.export(path)
    spec = {"type": "mesh", "path": str(path), "mass": 0.08}
    out = []
    for kind in ("precision", "power"):
        res = synthesize(SynthesisJob(HAND, spec, mu=MU, kind=kind, n_grasps=2, seed=3, max_attempts=60))
        out += list(res.grasps)
    assert any(g.kind == "precision" for g in out) and any(g.kind == "power" for g in out)
    return name, spec, trimesh.load(path), out


def link_depths(hand, q, m_wrist, spacing=2e-4, n_surface=40000):
    """{(link, kind): signed distance [m] of its deepest point to the mesh (< 0 inside)}, kind
    ``"box"`` for the palm's boxes and ``"round"`` for the rest.

    Spheres by their centre, URDF cylinders (with their end spheres, capsules) by their axis
    sampled at ``spacing`` (trimesh's signed distances, 1-Lipschitz: at most ``spacing / 2``
    too shallow); a palm box by the depth inside it of ``n_surface`` samples of the mesh's
    surface (closed form). Links far from the mesh are left out.
    """
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    centre, radius = m_wrist.bounding_sphere.primitive.center, m_wrist.bounding_sphere.primitive.radius
    surface, _ = trimesh.sample.sample_surface(m_wrist, n_surface, seed=0)
    out = {}
    for g in hand.collision_model.geometryObjects:
        M = data.oMi[g.parentJoint] * g.placement
        geom = g.geometry
        link = g.name.rsplit("_", 1)[0]
        if isinstance(geom, coal.Box):
            local = (surface - M.translation) @ M.rotation
            depth = np.min(np.asarray(geom.halfSide) - np.abs(local), axis=1)
            d = -float(np.max(depth, initial=0.0)) if np.any(depth > 0) else np.inf
            out[link, "box"] = min(out.get((link, "box"), np.inf), d)
            continue
        if isinstance(geom, coal.Sphere):
            P, r = M.translation[None], geom.radius
        else:
            z = np.linspace(-geom.halfLength, geom.halfLength, int(2 * geom.halfLength / spacing) + 2)
            P, r = M.translation + z[:, None] * M.rotation[:, 2], geom.radius
        if np.min(np.linalg.norm(P - centre, axis=1)) > radius + r + 0.01:
            continue
        d = float(np.min(signed(m_wrist, P))) - r
        out[link, "round"] = min(out.get((link, "round"), np.inf), d)
    return out


def point_to_link(hand, q, link, p) -> float:
    """Distance [m] from ``p`` to the surface of ``link`` 's URDF geometries (closed forms)."""
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    best = np.inf
    for g in hand.collision_model.geometryObjects:
        if g.name.rsplit("_", 1)[0] != link:
            continue
        M = data.oMi[g.parentJoint] * g.placement
        x = M.rotation.T @ (p - M.translation)
        geom = g.geometry
        if isinstance(geom, coal.Sphere):
            d = abs(np.linalg.norm(x) - geom.radius)
        elif isinstance(geom, coal.Cylinder):
            rho, z = math.hypot(x[0], x[1]), abs(x[2])
            if z <= geom.halfLength:
                d = min(abs(rho - geom.radius), geom.halfLength - z) if rho <= geom.radius else rho - geom.radius
            else:
                d = math.hypot(max(rho - geom.radius, 0.0), z - geom.halfLength)
        else:
            h = np.asarray(geom.halfSide)
            out = np.maximum(np.abs(x) - h, 0.0)
            d = float(np.linalg.norm(out)) if np.any(out > 0) else float(np.min(h - np.abs(x)))
        best = min(best, d)
    return best


def normal_cone_angle(m, p, n, tol=1e-6):
    """Angle [rad] from the inward normal ``n`` reversed to the cone spanned by the outward normals
    of the mesh faces within ``tol`` of ``p`` (NNLS projection)."""
    _, dist, _ = closest(m, p[None])
    tri = m.triangles
    # faces whose closest point to p is within tol
    cp = trimesh.triangles.closest_point(tri, np.repeat(p[None], len(tri), axis=0))
    near = np.linalg.norm(cp - p, axis=1) <= tol + dist[0]
    G = m.face_normals[near].T
    lam, _ = nnls(G, -n)
    proj = G @ lam
    return math.acos(np.clip(proj @ -n / np.linalg.norm(proj), -1.0, 1.0))


def test_synthesised_grasps_touch_the_real_surface(grasps):
    name, _, m, found = grasps
    hand = fivehand.load_hand(HAND)
    for g in found:
        mw = m.copy()
        mw.apply_transform(g.object_pose)
        depths = link_depths(hand, g.q, mw)
        # no link more than 1 mm inside the real surface (the sampling errs on the shallow side by
        # at most half the spacing); the synthesiser measures the palm's boxes with their edges
        # rounded by BOX_ROUNDING, which the sharp box overshoots by (sqrt 3 - 1) of it at most
        slack = (math.sqrt(3.0) - 1.0) * BOX_ROUNDING
        assert min(d for (_, kind), d in depths.items() if kind == "round") >= -1e-3 - 1e-6
        assert min(d for (_, kind), d in depths.items() if kind == "box") >= -1e-3 - slack - 1e-6
        deepest = max(-min(d, 0.0) - (slack if kind == "box" else 0.0) for (_, kind), d in depths.items())
        assert g.metrics["max_penetration"] >= deepest - 1e-6
        P = np.array([c.position for c in g.contacts])
        _, on_surface, _ = closest(mw, P)
        assert np.all(on_surface < 1e-6)  # on the mesh, not on a hull face over the hole or opening
        for c in g.contacts:
            within = max(g.metrics["max_gap"], g.metrics["max_penetration"]) + 1e-6  # on the link too
            assert point_to_link(hand, g.q, c.link, np.asarray(c.position)) <= within
            assert normal_cone_angle(mw, np.asarray(c.position), np.asarray(c.normal)) < math.radians(0.5)
        assert g.metrics["max_gap"] <= 1e-3


def test_mesh_synthesis_is_deterministic(grasps):
    """The same job again: the same q, poses, contact points and normals bit for bit; forces and
    metrics to 1e-9 (the force QP's last bits vary between runs in one process, as for every
    object: see tests/test_synthesis.py)."""
    _, spec, _, found = grasps
    again = synthesize(SynthesisJob(HAND, spec, mu=MU, kind="power", n_grasps=2, seed=3, max_attempts=60))
    power = [g for g in found if g.kind == "power"]
    assert len(again.grasps) == len(power) >= 1
    for a, b in zip(again.grasps, power, strict=False):
        assert a.kind == b.kind and np.array_equal(a.q, b.q) and np.array_equal(a.object_pose, b.object_pose)
        assert [(c.link, c.position.tolist(), c.normal.tolist()) for c in a.contacts] == [
            (c.link, c.position.tolist(), c.normal.tolist()) for c in b.contacts
        ]
        np.testing.assert_allclose([c.force for c in a.contacts], [c.force for c in b.contacts], atol=1e-9)
        assert a.metrics == pytest.approx(b.metrics, rel=1e-9, abs=1e-9)

"""Object models: closed-form volumes, COMs and radii; samplers on the surface; validation."""

from __future__ import annotations

import math
import pickle

import coal
import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from fivehand._util.errors import FivehandError, InvalidParameter, ObjectError, UnknownName
from fivehand.objects import (
    OBJECT_TYPES,
    Box,
    MeshObject,
    Pyramid,
    Sphere,
    TriangularPrism,
    make_object,
    object_distance,
)

# -- fixtures: one small object of each primitive type, named by its spec -------------------

SPECS = {
    "box": {"type": "box", "size": [0.04, 0.06, 0.1], "mass": 0.2},
    "cylinder": {"type": "cylinder", "radius": 0.03, "height": 0.08, "density": 700},
    "sphere": {"type": "sphere", "radius": 0.035, "mass": 0.15},
    "pyramid": {"type": "pyramid", "base_side": 0.06, "height": 0.09, "density": 1000},
    "prism": {"type": "prism", "sides": [0.03, 0.04, 0.05], "length": 0.1, "mass": 0.05},
}


def pose(p=(0.0, 0.0, 0.0), R=None) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    if R is not None:
        T[:3, :3] = R
    return T


def rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q *= np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


# -- closed forms ---------------------------------------------------------------------------


def test_box_closed_forms():
    box = make_object(SPECS["box"])
    assert isinstance(box, Box)
    assert box.half_extents == pytest.approx((0.02, 0.03, 0.05))
    assert box.volume == pytest.approx(0.04 * 0.06 * 0.1)
    assert box.density == pytest.approx(0.2 / (0.04 * 0.06 * 0.1))
    assert np.allclose(box.com, 0.0)
    assert box.max_radius == pytest.approx(math.sqrt(0.02**2 + 0.03**2 + 0.05**2))
    assert make_object({"type": "box", "half_extents": [0.02, 0.03, 0.05], "mass": 0.2}) == box


def test_cylinder_closed_forms():
    cyl = make_object(SPECS["cylinder"])
    v = math.pi * 0.03**2 * 0.08
    assert cyl.volume == pytest.approx(v)
    assert cyl.mass == pytest.approx(700 * v)
    assert np.allclose(cyl.com, 0.0)
    assert cyl.max_radius == pytest.approx(math.sqrt(0.03**2 + 0.04**2))  # = 0.05


def test_sphere_closed_forms():
    s = make_object(SPECS["sphere"])
    assert s.volume == pytest.approx(4 / 3 * math.pi * 0.035**3)
    assert s.max_radius == pytest.approx(0.035)
    assert s.mass == 0.15


def test_pyramid_closed_forms():
    b, h = 0.06, 0.09
    p = make_object(SPECS["pyramid"])
    assert isinstance(p, Pyramid)
    assert p.volume == pytest.approx(b * b * h / 3)
    assert p.mass == pytest.approx(1000 * b * b * h / 3)
    assert np.allclose(p.com, [0, 0, h / 4])  # a quarter of the height above the base
    # apex at 3h/4 = 0.0675 from the COM; a base corner at sqrt(2 (b/2)^2 + (h/4)^2) = 0.0483
    assert p.max_radius == pytest.approx(3 * h / 4)
    flat = Pyramid(0.2, 0.01, mass=1.0)
    assert flat.max_radius == pytest.approx(math.sqrt(2 * 0.1**2 + 0.0025**2))
    assert p.side_angle == pytest.approx(math.atan(0.09 / 0.03))
    # coal's own polyhedron integrals agree (and so confirm the faces wind outward)
    g = p.collision_geometry()
    assert g.computeVolume() == pytest.approx(b * b * h / 3)
    assert np.allclose(g.computeCOM(), [0, 0, h / 4])


def test_prism_closed_forms_from_sides():
    # 3-4-5 right triangle: area 6 cm^2, centroid at the origin by construction
    p = make_object(SPECS["prism"])
    assert isinstance(p, TriangularPrism)
    assert p.area == pytest.approx(0.5 * 0.03 * 0.04)
    assert p.volume == pytest.approx(0.5 * 0.03 * 0.04 * 0.1)
    assert np.allclose(p.com, 0.0, atol=1e-15)
    t = np.array(p.triangle)
    sides = sorted(np.linalg.norm(t - np.roll(t, 1, axis=0), axis=1))
    assert sides == pytest.approx([0.03, 0.04, 0.05])
    # the right-angle vertex lies 1/3 of the legs from the centroid; the far acute one is farthest
    far = math.hypot(2 / 3 * 0.04, 1 / 3 * 0.03)
    assert p.max_radius == pytest.approx(math.hypot(far, 0.05))


def test_prism_from_vertices_clockwise_is_reordered():
    tri = [[0.0, 0.0], [0.0, 0.03], [0.06, 0.0]]  # clockwise
    p = make_object({"type": "prism", "vertices": tri, "length": 0.02, "density": 100})
    assert p.area == pytest.approx(0.5 * 0.03 * 0.06)
    assert np.allclose(p.com, [0.02, 0.01, 0.0])
    g = p.collision_geometry()
    assert g.computeVolume() == pytest.approx(0.5 * 0.03 * 0.06 * 0.02)
    assert np.allclose(g.computeCOM(), [0.02, 0.01, 0.0])


def test_coal_geometries_have_the_closed_form_dimensions():
    box, cyl, sph = (make_object(SPECS[k]) for k in ("box", "cylinder", "sphere"))
    assert np.allclose(box.collision_geometry().halfSide, [0.02, 0.03, 0.05])
    c = cyl.collision_geometry()
    assert (c.radius, c.halfLength) == pytest.approx((0.03, 0.04))
    assert sph.collision_geometry().radius == pytest.approx(0.035)


# -- surface samplers -----------------------------------------------------------------------

# A point-like probe. Not a sphere: coal's sphere-cylinder routine gets depths inside a cylinder
# wrong near the caps (radial depth only), while a tiny box goes through GJK/EPA.
PROBE_HALF = 1e-7
PROBE = coal.Box(2 * PROBE_HALF, 2 * PROBE_HALF, 2 * PROBE_HALF)


def probe_distance(geometry, point) -> float:
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    req.enable_signed_distance = True
    req.gjk_tolerance = req.epa_tolerance = 1e-10  # curved shapes converge slowly
    return coal.distance(geometry, coal.Transform3s(), PROBE, coal.Transform3s(np.eye(3), point), req, res)


def check_on_surface(geometry, pts, nrm, delta=1e-4):
    """Probes at p + delta n sit exactly delta outside (so p is on the surface and n is an
    outward normal there, for a convex body); probes at p - delta n are inside, except for a
    few samples within delta of an edge, where moving along -n can leave through the
    neighbouring face."""
    tol = 2 * PROBE_HALF * math.sqrt(3) + 1e-9
    outside = np.array([probe_distance(geometry, p + delta * n) for p, n in zip(pts, nrm, strict=False)])
    inside = np.array([probe_distance(geometry, p - delta * n) for p, n in zip(pts, nrm, strict=False)])
    assert np.allclose(outside, delta, atol=tol)
    assert np.all(inside >= -delta - tol) and np.all(inside <= delta)
    assert np.mean(inside < 0.0) >= 0.9


@pytest.mark.parametrize("kind", sorted(SPECS))
def test_surface_samples_lie_on_the_surface_with_outward_normals(kind):
    obj = make_object(SPECS[kind])
    pts, nrm = obj.surface_points(60, seed=3)
    assert pts.shape == nrm.shape == (60, 3)
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0)
    check_on_surface(obj.collision_geometry(), pts, nrm)


def test_surface_samples_satisfy_the_implicit_surfaces():
    box = make_object(SPECS["box"])
    p, n = box.surface_points(200, seed=1)
    h = np.array([0.02, 0.03, 0.05])
    assert np.allclose(np.max(np.abs(p) / h, axis=1), 1.0)
    assert np.allclose(n * h, np.where(n != 0, p, 0.0))  # normal along the face's axis, sign of the face
    s = make_object(SPECS["sphere"])
    p, n = s.surface_points(200, seed=1)
    assert np.allclose(np.linalg.norm(p, axis=1), 0.035)
    assert np.allclose(n, p / 0.035)
    c = make_object(SPECS["cylinder"])
    p, _ = c.surface_points(400, seed=1)
    on_side = np.isclose(np.hypot(p[:, 0], p[:, 1]), 0.03)
    on_cap = np.isclose(np.abs(p[:, 2]), 0.04)
    assert np.all(on_side | on_cap)
    # area fractions: side 2 pi r h against caps 2 pi r^2 -> 0.08 / 0.11 of the samples on the side
    assert on_side.mean() == pytest.approx(0.08 / 0.11, abs=0.07)


def test_surface_samples_are_seeded():
    p = make_object(SPECS["pyramid"])
    a, b, c = p.surface_points(20, seed=7), p.surface_points(20, seed=7), p.surface_points(20, seed=8)
    assert np.array_equal(a.points, b.points) and np.array_equal(a.normals, b.normals)
    assert not np.allclose(a.points, c.points)


# -- meshes ---------------------------------------------------------------------------------

EXTENTS = np.array([0.04, 0.05, 0.07])
OFFSET = np.array([0.01, -0.02, 0.03])


def box_mesh() -> trimesh.Trimesh:
    m = trimesh.creation.box(extents=EXTENTS)
    m.apply_translation(OFFSET)
    return m


@pytest.mark.parametrize("ext", ["stl", "obj", "ply"])
def test_mesh_box_equals_the_box_closed_form(tmp_path, ext):
    path = tmp_path / f"box.{ext}"
    box_mesh().export(path)
    obj = make_object({"type": "mesh", "path": str(path), "density": 500})
    assert isinstance(obj, MeshObject)
    v = float(np.prod(EXTENTS))
    # STL and binary PLY store float32 vertices: relative errors of ~1e-7
    assert obj.volume == pytest.approx(v, rel=1e-6)
    assert obj.mass == pytest.approx(500 * v, rel=1e-6)
    assert np.allclose(obj.com, OFFSET, atol=1e-8)
    assert obj.max_radius == pytest.approx(np.linalg.norm(EXTENTS / 2))
    assert obj.is_convex
    assert obj.convex_hull().computeVolume() == pytest.approx(v)
    assert obj.bvh().num_tris == 12


def test_mesh_scale_and_relative_path(tmp_path):
    m = trimesh.creation.box(extents=EXTENTS * 1000)  # the file is in millimetres
    m.export(tmp_path / "mm.stl")
    obj = make_object({"type": "mesh", "path": "mm.stl", "scale": 0.001, "mass": 0.3}, base_dir=tmp_path)
    assert obj.volume == pytest.approx(float(np.prod(EXTENTS)))
    assert obj.mass == 0.3


def test_mesh_samples_and_distances(tmp_path):
    path = tmp_path / "box.stl"
    box_mesh().export(path)
    obj = make_object({"type": "mesh", "path": str(path), "mass": 0.1})
    pts, nrm = obj.surface_points(50, seed=2)
    local = pts - OFFSET
    assert np.allclose(np.max(np.abs(local) / (EXTENTS / 2), axis=1), 1.0)
    check_on_surface(obj.convex_hull(), pts, nrm)
    bvh = obj.bvh()
    outside = [probe_distance(bvh, p + 1e-4 * n) for p, n in zip(pts, nrm, strict=False)]
    assert np.allclose(outside, 1e-4, atol=1e-6)


def test_non_convex_mesh_uses_its_bvh(tmp_path):
    # a 32-sided annulus (washer): volume = polygon areas (n/2 R^2 sin(2 pi/n)) difference x height
    n, r_in, r_out, h = 32, 0.02, 0.04, 0.01
    path = tmp_path / "washer.obj"
    trimesh.creation.annulus(r_min=r_in, r_max=r_out, height=h, sections=n).export(path)
    obj = make_object({"type": "mesh", "path": str(path), "mass": 0.02})
    assert obj.volume == pytest.approx(n / 2 * (r_out**2 - r_in**2) * math.sin(2 * math.pi / n) * h, rel=1e-6)
    assert np.allclose(obj.com, 0.0, atol=1e-8)  # the OBJ text keeps ~8 digits
    assert obj.max_radius == pytest.approx(math.hypot(r_out, h / 2), rel=1e-6)
    assert not obj.is_convex
    g = obj.collision_geometry()
    assert isinstance(g, coal.BVHModelOBBRSS)
    # a probe at the centre, in the hole, is outside: the inner wall is at the apothem r_in cos(pi/n)
    assert probe_distance(g, np.zeros(3)) == pytest.approx(r_in * math.cos(math.pi / n) - PROBE_HALF, abs=1e-7)


def test_objects_pickle(tmp_path):
    path = tmp_path / "box.ply"
    box_mesh().export(path)
    for obj in [make_object(spec) for spec in SPECS.values()] + [
        make_object({"type": "mesh", "path": str(path), "mass": 1})
    ]:
        back = pickle.loads(pickle.dumps(obj))
        assert back.volume == obj.volume and back.mass == obj.mass and np.array_equal(back.com, obj.com)


def test_non_watertight_mesh_is_rejected(tmp_path):
    m = box_mesh()
    open_box = trimesh.Trimesh(m.vertices, m.faces[:-1], process=False)
    path = tmp_path / "open.stl"
    open_box.export(path)
    with pytest.raises(ObjectError, match="watertight") as info:
        make_object({"type": "mesh", "path": str(path), "mass": 0.1})
    assert info.value.path == str(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize(
    "name, content, reason",
    [
        ("missing.stl", None, "no such file"),
        ("junk.stl", b"hello, not a mesh", "could not be read as STL"),
        ("box.step", b"ISO-10303-21;", "unsupported mesh format"),
    ],
)
def test_unreadable_mesh_files_are_rejected(tmp_path, name, content, reason):
    path = tmp_path / name
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(ObjectError, match=reason) as info:
        make_object({"type": "mesh", "path": str(path), "mass": 0.1})
    assert info.value.path == str(path)


def test_mesh_object_from_arrays_rejects_an_open_mesh():
    m = box_mesh()
    with pytest.raises(ObjectError, match="watertight"):
        MeshObject(m.vertices, m.faces[:-2], mass=1.0)
    inside_out = MeshObject(m.vertices, m.faces[:, ::-1], density=1.0)
    assert inside_out.volume == pytest.approx(float(np.prod(EXTENTS)))


# -- coal distance --------------------------------------------------------------------------


@pytest.mark.parametrize("gap", [0.05, 0.001, -0.01])
def test_sphere_sphere_distance_and_witnesses(gap):
    rng = np.random.default_rng(11)
    r1, r2 = 0.03, 0.02
    c1 = rng.uniform(-0.1, 0.1, 3)
    u = rng.standard_normal(3)
    u /= np.linalg.norm(u)
    c2 = c1 + (r1 + r2 + gap) * u
    res = object_distance(Sphere(r1, mass=0.1), pose(c1, rotation(rng)), coal.Sphere(r2), pose(c2, rotation(rng)))
    assert res.distance == pytest.approx(np.linalg.norm(c2 - c1) - r1 - r2, abs=1e-9)
    assert np.allclose(res.point_object, c1 + r1 * u, atol=1e-9)
    assert np.allclose(res.point_other, c2 - r2 * u, atol=1e-9)
    assert np.allclose(res.normal, u, atol=1e-9)


def test_box_distance_in_a_rotated_frame():
    # box half extents (0.02, 0.03, 0.05), turned 90 deg about z: its x half extent is now 0.03
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    res = object_distance(make_object(SPECS["box"]), pose((0.1, 0, 0), Rz), coal.Sphere(0.01), pose((0.2, 0, 0)))
    assert res.distance == pytest.approx(0.2 - 0.01 - (0.1 + 0.03))
    assert np.allclose(res.point_object, [0.13, 0, 0])


def test_distance_rejects_a_bad_pose():
    with pytest.raises(InvalidParameter, match="geometry_pose"):
        object_distance(Sphere(0.01, mass=1), np.eye(4), coal.Sphere(0.01), np.eye(3))


# -- validation -----------------------------------------------------------------------------


def test_unknown_type_lists_the_valid_types():
    with pytest.raises(UnknownName) as info:
        make_object({"type": "torus", "radius": 0.1, "mass": 1})
    assert info.value.valid == OBJECT_TYPES
    for t in ("box", "cylinder", "sphere", "pyramid", "prism", "mesh"):
        assert t in str(info.value)
    with pytest.raises(UnknownName):
        make_object({"radius": 0.1, "mass": 1})


def test_unknown_field_is_named():
    with pytest.raises(UnknownName, match="radus"):
        make_object({"type": "sphere", "radus": 0.1, "mass": 1})


# (spec, field named in the error)
BAD_SPECS = [
    ({"type": "sphere", "radius": 0.0, "mass": 1}, "radius"),
    ({"type": "sphere", "radius": -0.1, "mass": 1}, "radius"),
    ({"type": "sphere", "radius": float("nan"), "mass": 1}, "radius"),
    ({"type": "sphere", "radius": "wide", "mass": 1}, "radius"),
    ({"type": "sphere", "radius": True, "mass": 1}, "radius"),
    ({"type": "sphere", "mass": 1}, "radius"),
    ({"type": "sphere", "radius": 0.1, "mass": 0}, "mass"),
    ({"type": "sphere", "radius": 0.1, "mass": float("inf")}, "mass"),
    ({"type": "sphere", "radius": 0.1}, "mass"),
    ({"type": "sphere", "radius": 0.1, "density": -5}, "density"),
    ({"type": "sphere", "radius": 0.1, "mass": 1, "density": 5}, "density"),
    ({"type": "box", "size": [0.1, 0.0, 0.1], "mass": 1}, "size[1]"),
    ({"type": "box", "size": [0.1, 0.1], "mass": 1}, "size"),
    ({"type": "box", "half_extents": [0.1, None, 0.1], "mass": 1}, "half_extents[1]"),
    ({"type": "box", "mass": 1}, "size"),
    ({"type": "cylinder", "radius": 0.1, "height": -1, "mass": 1}, "height"),
    ({"type": "pyramid", "base_side": 0.1, "height": float("nan"), "mass": 1}, "height"),
    ({"type": "pyramid", "base_side": [0.1], "height": 0.1, "mass": 1}, "base_side"),
    ({"type": "prism", "sides": [0.01, 0.02, 0.04], "length": 0.1, "mass": 1}, "sides"),
    ({"type": "prism", "sides": [0.03, 0.04, 0.05], "length": 0, "mass": 1}, "length"),
    ({"type": "prism", "vertices": [[0, 0], [1, 1], [2, 2]], "length": 0.1, "mass": 1}, "triangle"),
    ({"type": "prism", "vertices": [[0, 0], [1, "a"], [2, 0]], "length": 0.1, "mass": 1}, "triangle[1][1]"),
    ({"type": "mesh", "path": "x.stl", "scale": 0, "mass": 1}, "scale"),
    ({"type": "mesh", "path": 3, "mass": 1}, "path"),
]


@pytest.mark.parametrize("spec, field", BAD_SPECS)
def test_bad_specs_name_the_field(spec, field):
    with pytest.raises(InvalidParameter) as info:
        make_object(spec)
    assert field in info.value.name
    assert info.value.allowed
    assert field in str(info.value)


def test_spec_must_be_a_mapping():
    with pytest.raises(InvalidParameter, match="spec"):
        make_object([("type", "sphere")])


@settings(max_examples=60, deadline=None)
@given(
    kind=st.sampled_from(["sphere", "cylinder", "pyramid"]),
    bad=st.one_of(st.floats(max_value=0.0), st.just(float("nan")), st.text(max_size=3), st.none()),
)
def test_non_positive_or_non_numeric_dimensions_raise(kind, bad):
    field = {"sphere": "radius", "cylinder": "height", "pyramid": "base_side"}[kind]
    spec = dict(SPECS[kind])
    spec[field] = bad
    try:
        float(bad)
        numeric_ok = float(bad) > 0 and math.isfinite(float(bad))
    except (TypeError, ValueError):
        numeric_ok = False
    if numeric_ok:  # e.g. the text "1"
        make_object(spec)
        return
    with pytest.raises(InvalidParameter) as info:
        make_object(spec)
    assert info.value.name == field


@settings(max_examples=40, deadline=None)
@given(mass=st.floats(allow_nan=True, allow_infinity=True).filter(lambda m: not (m > 0 and math.isfinite(m))))
def test_bad_masses_raise(mass):
    with pytest.raises(InvalidParameter) as info:
        make_object({"type": "box", "size": [0.1, 0.1, 0.1], "mass": mass})
    assert info.value.name == "mass"


def test_errors_share_the_package_root():
    for exc in (ObjectError, InvalidParameter, UnknownName):
        assert issubclass(exc, FivehandError)


def test_objects_are_frozen():
    s = Sphere(0.02, mass=0.1)
    with pytest.raises(AttributeError):
        s.radius = 0.05  # type: ignore[misc]

"""Real meshes (issue 21): intake that names the defect, the hold test's model of any mesh, and
grasps that do not depend on where the file puts its origin.

References are independent of fivehand's code: closed-form volumes and centres of mass, trimesh
(signed distances, watertightness of the raw files), MuJoCo (it compiles the model and finds the
contacts). Meshes are made here with trimesh; nothing is downloaded.
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

import fivehand
from fivehand._util.errors import ObjectError
from fivehand.objects import MeshObject, make_object

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("coacd")

from fivehand.sim import pieces as pieces_mod  # noqa: E402
from fivehand.sim.pieces import MAX_PIECE_VERTICES, MAX_PIECES, SLIVER_WIDTH, sim_model  # noqa: E402


@pytest.fixture(autouse=True)
def _own_cache(tmp_path, monkeypatch):
    """Every test models its meshes afresh, in a cache of its own."""
    monkeypatch.setenv("FIVEHAND_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(pieces_mod, "_MODELS", {})


def _box(lo, hi) -> trimesh.Trimesh:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return trimesh.creation.box(hi - lo).apply_translation(0.5 * (lo + hi))


def _write(mesh: trimesh.Trimesh, path) -> str:
    # an STL keeps every triangle's own corners: nothing is welded before fivehand reads it
    mesh.export(path)
    return str(path)


def _torus() -> trimesh.Trimesh:
    return trimesh.creation.torus(0.035, 0.012, major_sections=40, minor_sections=20)


def _blob(subdivisions=3) -> trimesh.Trimesh:
    """A lumpy, non-convex, asymmetric body (distinct principal moments, no symmetry)."""
    m = trimesh.creation.icosphere(subdivisions=subdivisions, radius=0.03)
    d = m.vertices / np.linalg.norm(m.vertices, axis=1, keepdims=True)
    r = 0.03 * (1 + 0.3 * np.sin(3 * d[:, 0] + 0.5) * np.cos(2 * d[:, 1]) + 0.15 * np.sin(5 * d[:, 2] + 1))
    return trimesh.Trimesh(d * r[:, None] * [1.3, 1.0, 0.8], m.faces)


def _compile(model) -> mujoco.MjModel:
    assets = "".join(
        f'<mesh name="p{k}" vertex="{" ".join(repr(float(x)) for x in p.ravel())}"/>'
        for k, p in enumerate(model.pieces)
    )
    geoms = "".join(f'<geom type="mesh" mesh="p{k}"/>' for k in range(len(model.pieces)))
    return mujoco.MjModel.from_xml_string(
        f'<mujoco><asset>{assets}</asset><worldbody><body name="o">{geoms}</body></worldbody></mujoco>'
    )


def _probe(model, centre, radius) -> int:
    """MuJoCo contacts between the model's pieces and a ball at ``centre``."""
    assets = "".join(
        f'<mesh name="p{k}" vertex="{" ".join(repr(float(x)) for x in p.ravel())}"/>'
        for k, p in enumerate(model.pieces)
    )
    geoms = "".join(f'<geom type="mesh" mesh="p{k}"/>' for k in range(len(model.pieces)))
    m = mujoco.MjModel.from_xml_string(
        f'<mujoco><asset>{assets}</asset><worldbody><body name="o">{geoms}</body>'
        f'<body pos="{" ".join(repr(float(x)) for x in centre)}"><freejoint/><geom type="sphere" size="{radius}"/>'
        "</body></worldbody></mujoco>"
    )
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return int(d.ncon)


# -- intake: the defect named, the repair that fixes it ------------------------------------------------------------


def test_a_file_of_closed_bodies_sharing_edges_is_one_object_of_those_bodies_not_a_welded_surface(tmp_path):
    """Two boxes stacked on a shared face region and a third touching them along an edge: welding
    their vertices makes edges of 4 triangles (trimesh: not watertight); fivehand keeps the bodies."""
    bodies = [
        _box([0, 0, 0], [0.04, 0.02, 0.02]),
        _box([0, 0, 0.02], [0.02, 0.02, 0.04]),
        _box([0.04, 0.02, 0], [0.06, 0.04, 0.02]),
    ]
    raw = trimesh.util.concatenate(bodies)
    welded = trimesh.Trimesh(raw.vertices, raw.faces, process=True)
    assert not welded.is_watertight  # the weld across bodies opens the surface
    obj = make_object({"type": "mesh", "path": _write(raw, tmp_path / "parts.stl"), "density": 1000})
    assert len(obj.bodies) == 3
    volume = 0.04 * 0.02 * 0.02 + 0.02 * 0.02 * 0.02 + 0.02 * 0.02 * 0.02  # disjoint interiors
    com = (
        0.04 * 0.02 * 0.02 * np.array([0.02, 0.01, 0.01])
        + 0.02**3 * np.array([0.01, 0.01, 0.03])
        + 0.02**3 * np.array([0.05, 0.03, 0.01])
    ) / volume
    assert obj.volume == pytest.approx(volume, rel=1e-6)  # STL stores float32
    assert np.allclose(obj.com, com, atol=1e-8)
    assert obj.mass == pytest.approx(1000 * volume)
    model = sim_model(obj)
    assert model.method == "bodies" and len(model.pieces) == 3
    compiled = _compile(model)
    assert compiled.ngeom == 3


def test_overlapping_bodies_are_one_object_with_the_unions_mass(tmp_path):
    """A VHACD-style file: convex hulls that overlap. Mass properties are the union's (a Monte Carlo
    estimate with trimesh's point containment as the reference), never the sum of the pieces'."""
    rng = np.random.default_rng(3)
    hulls = [
        trimesh.convex.convex_hull(rng.normal(c, 0.008, size=(30, 3)))
        for c in ([0, 0, 0], [0.012, 0, 0], [0.024, 0.004, 0], [0.012, 0.012, 0.004])
    ]
    raw = trimesh.util.concatenate(hulls)
    obj = make_object({"type": "mesh", "path": _write(raw, tmp_path / "vhacd.stl"), "mass": 0.1})
    assert len(obj.bodies) == 4
    lo, hi = raw.bounds
    pts = rng.uniform(lo, hi, size=(200_000, 3))
    inside = np.any([h.contains(pts) for h in hulls], axis=0)
    mc_volume = inside.mean() * np.prod(hi - lo)
    assert obj.volume == pytest.approx(mc_volume, rel=0.02)
    assert obj.volume < 0.97 * sum(h.volume for h in hulls)
    assert np.allclose(obj.com, pts[inside].mean(axis=0), atol=3e-4)
    model = sim_model(obj)
    assert model.method == "bodies" and len(model.pieces) == 4


def test_a_non_manifold_mesh_is_refused_naming_the_edges_and_no_hole_filling(tmp_path):
    """A closed box with a fin: one triangle hanging on a box edge (3 triangles on that edge)."""
    box = _box([0, 0, 0], [0.03, 0.03, 0.03])
    v = np.vstack([box.vertices, [[0.045, 0.015, 0.03]]])
    edge = next(
        e
        for e in box.edges_unique
        if np.allclose(box.vertices[e][:, 2], 0.03) and np.allclose(box.vertices[e][:, 0], 0.03)
    )
    f = np.vstack([box.faces, [[edge[0], edge[1], len(v) - 1]]])
    with pytest.raises(ObjectError) as info:
        make_object(
            {"type": "mesh", "path": _write(trimesh.Trimesh(v, f, process=False), tmp_path / "fin.stl"), "mass": 0.1}
        )
    msg = str(info.value)
    assert "non-manifold edges" in msg and "fill_holes" not in msg and "no repair" in msg


def test_holes_are_counted_and_repair_true_fills_them(tmp_path):
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.03)
    far = [0, int(np.argmax(sphere.triangles_center @ sphere.triangles_center[0] * -1))]  # two far apart faces
    keep = np.ones(len(sphere.faces), bool)
    keep[far] = False
    path = _write(trimesh.Trimesh(sphere.vertices, sphere.faces[keep]), tmp_path / "holes.stl")
    with pytest.raises(ObjectError, match=r"2 holes \(6 open edges\)") as info:
        make_object({"type": "mesh", "path": path, "mass": 0.1})
    assert "repair: true" in str(info.value)
    obj = make_object({"type": "mesh", "path": path, "mass": 0.1, "repair": True})
    assert obj.repairs == ("filled 2 of 2 holes (a fan about each one's centre)",)
    assert obj.volume == pytest.approx(sphere.volume, rel=1e-6)  # the same planes back


def test_a_cut_off_cap_is_one_hole_that_the_repair_closes_flat(tmp_path):
    """A ball of 3 cm with its cap above z = 2 cm cut away (trimesh.repair.fill_holes closes only
    3- and 4-edge holes): closed, its volume the ball's less the cap's (pi h^2 (3r - h) / 3)."""
    r, z = 0.03, 0.02
    sphere = trimesh.creation.icosphere(subdivisions=5, radius=r)
    keep = sphere.vertices[sphere.faces].max(axis=1)[:, 2] < z
    cut = trimesh.Trimesh(sphere.vertices, sphere.faces[keep])
    path = _write(cut, tmp_path / "cut.stl")
    with pytest.raises(ObjectError, match=r"1 holes"):
        make_object({"type": "mesh", "path": path, "mass": 0.1})
    obj = make_object({"type": "mesh", "path": path, "mass": 0.1, "repair": True})
    top = cut.vertices[np.unique(cut.faces)][:, 2].max()  # the cut's rim
    h = r - top
    assert obj.volume == pytest.approx(4 / 3 * np.pi * r**3 - np.pi * h * h * (3 * r - h) / 3, rel=0.01)


def test_inconsistent_winding_is_named_and_repaired(tmp_path):
    box = _box([0, 0, 0], [0.03, 0.02, 0.01])
    f = box.faces.copy()
    f[[0, 5]] = f[[0, 5]][:, ::-1]
    path = _write(trimesh.Trimesh(box.vertices, f, process=False), tmp_path / "wound.ply")
    with pytest.raises(ObjectError, match="inconsistent winding in 1 of 1 bodies"):
        make_object({"type": "mesh", "path": path, "mass": 0.1})
    obj = make_object({"type": "mesh", "path": path, "mass": 0.1, "repair": True})
    assert obj.volume == pytest.approx(0.03 * 0.02 * 0.01, rel=1e-6)
    assert any("re-wound" in r for r in obj.repairs)


def test_an_inside_out_mesh_is_flipped_without_asking(tmp_path):
    box = _box([0, 0, 0], [0.03, 0.02, 0.01])
    path = _write(trimesh.Trimesh(box.vertices, box.faces[:, ::-1], process=False), tmp_path / "inverted.ply")
    obj = make_object({"type": "mesh", "path": path, "mass": 0.1})
    assert obj.volume == pytest.approx(0.03 * 0.02 * 0.01, rel=1e-6) and obj.repairs == ()


def test_degenerate_triangles_are_named(tmp_path):
    box = _box([0, 0, 0], [0.03, 0.02, 0.01])
    f = np.vstack([box.faces, [[0, 0, 1]]])
    with pytest.raises(ObjectError, match="1 degenerate"):
        MeshObject(box.vertices, f, mass=0.1)


# -- the simulation model ---------------------------------------------------------------------------------------------


def test_a_non_convex_mesh_is_decomposed_into_few_convex_pieces_close_to_its_surface():
    mesh = _torus()
    model = sim_model(MeshObject(mesh.vertices, mesh.faces, mass=0.1))
    assert model.method == "coacd" and 2 <= len(model.pieces) <= MAX_PIECES
    assert all(4 <= len(p) <= MAX_PIECE_VERTICES for p in model.pieces)
    # no piece more than 3 mm outside the torus (trimesh's signed distance, < 0 outside)
    points = np.vstack([trimesh.convex.convex_hull(p).sample(100, seed=k) for k, p in enumerate(model.pieces)])
    assert trimesh.proximity.signed_distance(mesh, points).min() > -3e-3
    # the hole stays open and the ring is solid, as MuJoCo sees them
    assert _probe(model, [0, 0, 0], 0.035 - 0.012 - 0.004) == 0
    assert _probe(model, [0.035 + 0.012 + 0.003, 0, 0], 0.004) > 0


def test_the_model_is_made_once_and_read_back_from_the_cache_by_content(monkeypatch):
    mesh = _torus()
    first = sim_model(MeshObject(mesh.vertices, mesh.faces, mass=0.1))
    pieces_mod._MODELS.clear()

    def _no_decomposition(*args, **kwargs):
        raise AssertionError("decomposed again")

    monkeypatch.setattr(pieces_mod, "_coacd", _no_decomposition)
    again = sim_model(MeshObject(mesh.vertices.copy(), mesh.faces.copy(), mass=0.3))  # same shape, other mass
    assert again.digest == first.digest and len(again.pieces) == len(first.pieces)
    assert all(np.array_equal(a, b) for a, b in zip(again.pieces, first.pieces, strict=False))
    moved = mesh.copy().apply_translation([1e-4, 0, 0])
    with pytest.raises(AssertionError, match="decomposed again"):
        sim_model(MeshObject(moved.vertices, moved.faces, mass=0.1))


def test_slivers_are_merged_into_their_neighbour_or_dropped_and_mujoco_compiles_the_rest():
    """A 2 cm cube with a 5 um plate on its top face (merged: it adds 0.03 % to the cube's hull) and
    a 5 um plate 2 cm away (dropped). (Some MuJoCo versions refuse such plates: "mesh volume is
    too small".)"""
    cube = _box([0, 0, 0], [0.02, 0.02, 0.02])
    on_top = _box([0.002, 0.002, 0.02], [0.018, 0.018, 0.020005])
    apart = _box([0.04, 0, 0], [0.05, 0.01, 0.000005])
    obj = MeshObject(*_arrays(trimesh.util.concatenate([cube, on_top, apart])), mass=0.1)
    assert len(obj.bodies) == 3
    model = sim_model(obj)
    assert (model.slivers_merged, model.slivers_dropped, len(model.pieces)) == (1, 1, 1)
    assert _compile(model).ngeom == 1
    assert np.ptp(model.pieces[0], axis=0) == pytest.approx([0.02, 0.02, 0.020005], abs=1e-12)
    assert SLIVER_WIDTH > 5e-6


def _arrays(mesh):
    return np.asarray(mesh.vertices), np.asarray(mesh.faces)


def test_a_mesh_that_is_a_sliver_everywhere_ends_its_job_with_the_reason_and_the_run_goes_on(tmp_path):
    plate = _box([0, 0, 0], [0.05, 0.04, 0.0003])
    path = _write(plate, tmp_path / "foil.stl")
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(),
        {"type": "mesh", "path": path, "mass": 0.01},
        mu=0.8,
        n_grasps=1,
        max_attempts=2,
        seed=0,
        simulate=True,
    )
    result = fivehand.synthesize(job)
    assert result.grasps == () and "hold test" in result.reason and "thinner than 0.5 mm" in result.reason


def test_a_fine_mesh_is_simplified_to_the_budget_before_it_is_modelled():
    fine = trimesh.creation.icosphere(subdivisions=6, radius=0.03)  # 81,920 faces, convex
    model = sim_model(MeshObject(fine.vertices, fine.faces, mass=0.1))
    assert model.faces == 81920 and model.simplified == 1 and model.method == "hull"
    assert len(model.pieces) == 1 and len(model.pieces[0]) <= MAX_PIECE_VERTICES
    r = np.linalg.norm(model.pieces[0], axis=1)  # the simplified hull still is the 3 cm ball, within 0.5 mm
    hull = trimesh.convex.convex_hull(model.pieces[0])
    planes = np.einsum("ij,ij->i", hull.face_normals, hull.triangles[:, 0])  # face planes' distances from 0
    assert r.max() < 0.0301 and planes.min() > 0.0295


def test_the_hold_test_runs_on_a_grasp_of_a_decomposed_mesh(tmp_path):
    path = _write(_torus(), tmp_path / "torus.stl")
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(),
        {"type": "mesh", "path": path, "mass": 0.05},
        mu=1.0,
        kind="power",
        n_grasps=1,
        max_attempts=30,
        seed=0,
    )
    grasp = fivehand.synthesize(job).grasps[0]
    from fivehand.sim import build_scene, hold_test

    scene = build_scene(grasp)
    assert (
        2 <= sum(1 for k in range(scene.model.ngeom) if scene.model.geom_bodyid[k] == scene.object_body) <= MAX_PIECES
    )
    result = hold_test(grasp)
    assert 0 <= result.hold_count <= 6


# -- grasps in the object's own frame ---------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["precision", "power"])
def test_grasps_do_not_depend_on_where_the_file_puts_the_origin_and_axes(tmp_path, kind):
    """The same mesh moved by 20 cm and turned in its file: the same grasps, moved with it.
    Contacts are in the wrist frame (the same), object poses differ by the file's transform.
    (The verified grasps: the execution plan's check is left out, since a margin at its threshold
    may fall either side of it in the two frames' rounding.)"""
    mesh = _blob()
    A = np.eye(4)
    A[:3, :3] = Rotation.from_euler("xyz", [0.7, -1.1, 2.0]).as_matrix()
    A[:3, 3] = [0.2, -0.05, 0.1]
    moved = mesh.copy().apply_transform(A)
    results = []
    for name, m in (("a.stl", mesh), ("b.stl", moved)):
        job = fivehand.SynthesisJob(
            fivehand.HandParameters(),
            {"type": "mesh", "path": _write(m, tmp_path / name), "mass": 0.1},
            mu=0.8,
            kind=kind,
            n_grasps=2,
            max_attempts=60,
            seed=0,
            plan_check=False,
        )
        results.append(fivehand.synthesize(job))
    a, b = results
    assert len(a.grasps) == len(b.grasps) == 2
    for ga, gb in zip(a.grasps, b.grasps, strict=False):
        assert ga.provenance["attempt"] == gb.provenance["attempt"]
        assert np.allclose(gb.pose @ A, ga.pose, atol=1e-6)
        assert [c.link for c in ga.contacts] == [c.link for c in gb.contacts]
        for ca, cb in zip(ga.contacts, gb.contacts, strict=False):
            assert np.allclose(ca.position, cb.position, atol=1e-6)
            assert np.allclose(ca.normal, cb.normal, atol=1e-5)
        assert ga.metrics["epsilon"] == pytest.approx(gb.metrics["epsilon"], abs=1e-6)


# -- repairs on record, failures in jobs.csv, bounded cost ------------------------------------------------------------


def test_a_repaired_mesh_records_what_the_repair_did_in_the_grasp_documents_provenance(tmp_path):
    """A ball with two triangles missing, repair: true: the document says which repair, and says it
    again once written and read back."""
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=0.03)
    keep = np.ones(len(sphere.faces), bool)
    keep[[0, int(np.argmin(sphere.triangles_center @ sphere.triangles_center[0]))]] = False
    path = _write(trimesh.Trimesh(sphere.vertices, sphere.faces[keep]), tmp_path / "holes.stl")
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(),
        {"type": "mesh", "path": path, "mass": 0.1, "repair": True},
        mu=1.0,
        kind="power",
        n_grasps=1,
        max_attempts=40,
        seed=0,
    )
    grasp = fivehand.synthesize(job).grasps[0]
    want = ["filled 2 of 2 holes (a fan about each one's centre)"]
    assert grasp.provenance["mesh_repairs"] == want
    grasp.save(tmp_path / "g.json")
    assert fivehand.Grasp.load(tmp_path / "g.json").provenance["mesh_repairs"] == want
    clean = fivehand.SynthesisJob(
        fivehand.HandParameters(),
        {"type": "sphere", "radius": 0.03, "mass": 0.1},
        mu=1.0,
        kind="power",
        n_grasps=1,
        max_attempts=40,
        seed=0,
    )
    assert "mesh_repairs" not in fivehand.synthesize(clean).grasps[0].provenance


def test_a_mesh_the_hold_test_cannot_model_is_a_row_of_jobs_csv_with_the_reason_and_the_run_goes_on(tmp_path):
    import pandas as pd
    import yaml

    from fivehand.synthesis.batch import load_job_file
    from fivehand.synthesis.batch.runner import run_jobs

    _write(_box([0, 0, 0], [0.05, 0.04, 0.0003]), tmp_path / "foil.stl")
    _write(_box([0, 0, 0], [0.05, 0.04, 0.03]), tmp_path / "block.stl")
    (tmp_path / "jobs.yaml").write_text(
        yaml.safe_dump(
            {
                "objects": [
                    {"name": "foil", "type": "mesh", "path": "foil.stl", "mass": 0.01},
                    {"name": "block", "type": "mesh", "path": "block.stl", "mass": 0.05},
                ],
                "mu": 1.0,
                "simulate": True,
                "grasps": {"kind": "power", "count": 1, "max_attempts": 3},
            }
        )
    )
    summary = run_jobs(load_job_file(tmp_path / "jobs.yaml"), tmp_path / "out", workers=1, progress=False)
    assert summary.total == summary.done == 2 and summary.failed == {}
    rows = pd.read_csv(tmp_path / "out" / "jobs.csv").set_index("object")
    assert rows.loc["foil", "n_found"] == 0
    assert "hold test" in rows.loc["foil", "reason"] and "thinner than 0.5 mm" in rows.loc["foil", "reason"]
    assert "thinner" not in str(rows.loc["block", "reason"])  # modelled: its candidates were hold-tested


def _uv_blob(count) -> trimesh.Trimesh:
    """A lumpy closed UV sphere (3.6 x 3 x 2.4 cm) of about 2 count[0] count[1] faces."""
    base = trimesh.creation.uv_sphere(radius=1.0, count=list(count))
    base = trimesh.Trimesh(base.vertices, base.faces, process=True)
    d = base.vertices / np.linalg.norm(base.vertices, axis=1, keepdims=True)
    r = 0.03 * (1 + 0.25 * np.sin(3 * d[:, 0] + 0.5) * np.cos(2 * d[:, 1]) + 0.12 * np.sin(5 * d[:, 2] + 1))
    return trimesh.Trimesh(d * r[:, None] * [1.2, 1.0, 0.8], base.faces)


_COST_SCRIPT = """
import json, sys, time, psutil
import fivehand
from fivehand.sim import hold_test
from fivehand.sim.pieces import sim_model
grasp = fivehand.Grasp.load(sys.argv[1])
t0 = time.perf_counter()
model = sim_model(grasp.rigid_object)
build = time.perf_counter() - t0
before = psutil.Process().memory_info().rss
t0 = time.perf_counter()
hold_test(grasp)
first = time.perf_counter() - t0  # with the process's one-time set-up (the hand's model, MuJoCo)
t0 = time.perf_counter()
hold_test(grasp)
seconds = time.perf_counter() - t0
try:  # this process's own peak (ru_maxrss would carry pytest's over fork and exec)
    peak = next(int(l.split()[1]) * 1024 for l in open("/proc/self/status") if l.startswith("VmHWM:"))
except OSError:
    import resource
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps({"build": build, "first": first, "seconds": seconds, "peak": peak, "before": before,
                  "pieces": len(model.pieces)}))
"""


def test_the_hold_test_of_a_mesh_at_the_face_limit_costs_at_most_2_s_and_1_gb(tmp_path):
    """A 99,840-face lumpy blob (non-convex): its model is built once (simplified, decomposed), then a
    hold test, on one core, takes <= 2 s and its process stays under 1 GB (the surface-patch shell
    this replaces: ~9000 pieces for a 9k-face ball, 24-53 s and 3 GB). The first test of a fresh
    process also builds the hand's model and loads MuJoCo, once: <= 4 s."""
    import json
    import subprocess
    import sys

    from fivehand._util.input_limits import MAX_MESH_FACES

    mesh = _uv_blob((158, 159))
    assert MAX_MESH_FACES - 1000 < len(mesh.faces) <= MAX_MESH_FACES and not mesh.is_convex
    path = _write(mesh, tmp_path / "blob100k.stl")
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(),
        {"type": "mesh", "path": path, "mass": 0.1},
        mu=1.0,
        kind="power",
        n_grasps=1,
        max_attempts=40,
        seed=0,
    )
    grasp = fivehand.synthesize(job).grasps[0]
    grasp.save(tmp_path / "g.json")
    env = {**__import__("os").environ, "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    cmd = [sys.executable, "-c", _COST_SCRIPT, str(tmp_path / "g.json")]
    first = json.loads(subprocess.run(cmd, env=env, check=True, capture_output=True, text=True).stdout)
    assert first["pieces"] <= MAX_PIECES
    again = json.loads(subprocess.run(cmd, env=env, check=True, capture_output=True, text=True).stdout)
    assert again["build"] < 0.5 * first["build"] + 0.2  # read back from the disk cache
    for run in (first, again):
        assert run["seconds"] <= 2.0, run
        assert run["first"] <= 4.0, run
        assert run["peak"] <= 1 << 30, run


def test_a_convex_mesh_with_a_vertex_of_more_than_255_neighbours_is_accepted_and_grasped(tmp_path):
    """A cone of 400 sections: its apex and its base centre have 400 neighbours, more than coal's
    convex shapes allow ("Too many neighbors"). Its geometry loses a ring's sag of um: coal's
    distances to it are trimesh's distances to the cone within 10 um."""
    import coal

    from fivehand.synthesis.object_model import object_model

    cone = trimesh.creation.cone(radius=0.03, height=0.06, sections=400)
    spec = {"type": "mesh", "path": _write(cone, tmp_path / "cone.stl"), "mass": 0.1}
    om = object_model(make_object(spec))
    rng = np.random.default_rng(1)
    points = rng.normal(0, 1, size=(30, 3))
    points = 0.08 * points / np.linalg.norm(points, axis=1, keepdims=True) + [0, 0, 0.02]
    com = np.asarray(make_object(spec).com)
    for p in points:
        ball = coal.Sphere(1e-4)
        req, res = coal.DistanceRequest(), coal.DistanceResult()
        T = coal.Transform3s()
        T.setTranslation(p)
        coal.distance(om.geometry, coal.Transform3s(), ball, T, req, res)
        want = float(trimesh.proximity.closest_point(cone, [p])[1][0])
        assert res.min_distance + 1e-4 == pytest.approx(want, abs=1e-5)
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(), spec, mu=1.0, kind="power", n_grasps=1, max_attempts=30, seed=0
    )
    assert len(fivehand.synthesize(job).grasps) == 1
    assert np.all(np.isfinite(com))

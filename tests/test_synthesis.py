"""Grasp synthesis: every returned grasp re-verified here from scratch.

Independent sources: force closure by an LP written below (scipy linprog on
primitive wrenches built below from the grasp's contacts), penetration and
gap by fresh coal queries on the hand's own collision model at q (URDF
cylinders and spheres; a sphere object as a coal Ellipsoid so that coal uses
GJK rather than its sphere-cylinder routine), surface membership and
equilibrium by closed forms, self-collision by pinocchio.
"""

from __future__ import annotations

import math

import coal
import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import linprog

import fivehand
from fivehand import HandParameters
from fivehand._util.errors import InvalidParameter, UnknownName
from fivehand.synthesis import SynthesisJob, SynthesisResult, grasp_score, synthesize

HAND = HandParameters()
SPHERE = {"type": "sphere", "radius": 0.03, "mass": 0.1}
BOX = {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.1}
HUGE = {"type": "sphere", "radius": 0.2, "mass": 0.5}
MU = 0.6
TOL = 1e-3  # gap and penetration bound [m] of the issue


def job(spec, kind, seed=1, n=3, **kw):
    return SynthesisJob(HAND, spec, mu=MU, kind=kind, n_grasps=n, seed=seed, max_attempts=80, **kw)


@pytest.fixture(scope="module")
def results():
    return {
        ("sphere", "precision"): synthesize(job(SPHERE, "precision")),
        ("sphere", "power"): synthesize(job(SPHERE, "power", worst_axis=True)),
        ("box", "precision"): synthesize(job(BOX, "precision", n=2)),
        ("box", "power"): synthesize(job(BOX, "power")),
    }


@pytest.fixture(scope="module")
def hand():
    return fivehand.load_hand(HAND)


# -- independent checks ---------------------------------------------------------


def pyramid_edges(n, mu, k=8):
    """The convention's k-edge inscribed pyramid about inward unit normal n."""
    e = np.array([1.0, 0.0, 0.0]) if abs(n[2]) > 0.9 else np.array([0.0, 0.0, 1.0])
    t1 = np.cross(n, e)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    return np.array(
        [n + mu * (math.cos(2 * math.pi * j / k) * t1 + math.sin(2 * math.pi * j / k) * t2) for j in range(k)]
    )


def lp_force_closure_margin(grasp, com, rho):
    """max t s.t. sum l_i w_i = 0, sum l_i = 1, l_i >= t (t > 0 iff force closure)."""
    W = []
    for c in grasp.contacts:
        for f in pyramid_edges(np.asarray(c.normal), MU):
            W.append(np.r_[f, np.cross(np.asarray(c.position) - com, f) / rho])
    W = np.array(W)
    n = len(W)
    A_eq = np.vstack([np.c_[W.T, np.zeros(6)], np.r_[np.ones(n), 0.0]])
    b_eq = np.r_[np.zeros(6), 1.0]
    A_ub = np.c_[-np.eye(n), np.ones(n)]
    r = linprog(
        np.r_[np.zeros(n), -1.0],
        A_ub=A_ub,
        b_ub=np.zeros(n),
        A_eq=A_eq,
        b_eq=b_eq,
        bounds=[(None, None)] * (n + 1),
        method="highs",
    )
    assert r.status == 0
    return float(r.x[-1])


def object_geometry(spec):
    if spec["type"] == "sphere":
        r = spec["radius"]
        return coal.Ellipsoid(r, r, r)
    return coal.Box(*spec["size"])


def on_surface(spec, p_local):
    """Signed closed-form distance of a local point to the object's surface [m]."""
    if spec["type"] == "sphere":
        return float(np.linalg.norm(p_local) - spec["radius"])
    h = np.asarray(spec["size"]) / 2
    return float(np.max(np.abs(p_local) - h))


def hand_link_distances(hand, q, spec, pose):
    """{link: min signed distance of its URDF collision geometries to the object} (fresh coal)."""
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    og = object_geometry(spec)
    To = coal.Transform3s(pose[:3, :3].copy(), pose[:3, 3].copy())
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    out = {}
    for g in hand.collision_model.geometryObjects:
        M = data.oMi[g.parentJoint] * g.placement
        d = coal.distance(og, To, g.geometry, coal.Transform3s(M.rotation, M.translation), req, coal.DistanceResult())
        link = g.name.rsplit("_", 1)[0]
        out[link] = min(out.get(link, np.inf), float(d))
    return out


def point_to_link(hand, q, link, p):
    """Distance [m] from point p to the surface of ``link`` 's geometries (fresh coal, tiny sphere probe)."""
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    probe = coal.Sphere(1e-6)
    Tp = coal.Transform3s(np.eye(3), np.asarray(p, dtype=float))
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    best = np.inf
    for g in hand.collision_model.geometryObjects:
        if g.name.rsplit("_", 1)[0] != link:
            continue
        M = data.oMi[g.parentJoint] * g.placement
        geom = g.geometry
        if isinstance(geom, coal.Cylinder):  # probe vs cylinder through GJK: an ellipsoid probe
            probe_g = coal.Ellipsoid(1e-6, 1e-6, 1e-6)
        else:
            probe_g = probe
        d = coal.distance(probe_g, Tp, geom, coal.Transform3s(M.rotation, M.translation), req, coal.DistanceResult())
        best = min(best, abs(float(d)))
    return best


SPECS = {"sphere": SPHERE, "box": BOX}


def all_grasps(results):
    for (name, kind), res in results.items():
        for g in res.grasps:
            yield name, kind, g


# -- tests ------------------------------------------------------------------------


def test_sphere_and_box_get_both_kinds(results):
    for key, res in results.items():
        assert len(res.grasps) >= 1, (key, res.reason)
        assert all(g.kind == key[1] for g in res.grasps)
    prec = results[("sphere", "precision")].grasps[0]
    assert all(c.link.endswith("_tip") for c in prec.contacts)
    assert any(c.link.endswith("_tip") and c.link.startswith("thumb") for c in prec.contacts)
    power = results[("sphere", "power")].grasps[0]
    assert any(not c.link.endswith("_tip") for c in power.contacts)


def test_force_closure_by_an_independent_lp(results):
    for name, _, g in all_grasps(results):
        obj = fivehand.make_object(SPECS[name])
        com = g.object_pose[:3, :3] @ obj.com + g.object_pose[:3, 3]
        t = lp_force_closure_margin(g, com, obj.max_radius)
        assert t > 1e-7
        assert g.metrics["force_closure"] == 1.0 and g.metrics["epsilon"] > 0.0


def test_gap_and_penetration_by_fresh_coal(results, hand):
    for name, _, g in all_grasps(results):
        spec = SPECS[name]
        d = hand_link_distances(hand, g.q, spec, g.object_pose)
        assert min(d.values()) >= -TOL  # no link, touching or not, is more than 1 mm inside
        R, t = g.object_pose[:3, :3], g.object_pose[:3, 3]
        for c in g.contacts:
            assert d[c.link] <= TOL  # the contact link touches the object
            assert abs(on_surface(spec, R.T @ (c.position - t))) < 1e-6  # point on the object
            assert point_to_link(hand, g.q, c.link, c.position) <= TOL + 1e-6  # and on the link


def test_limits_self_collision_and_forces(results, hand):
    model = hand.model
    for name, _kind, g in all_grasps(results):
        assert np.all(g.q >= hand.lower - 1e-9) and np.all(g.q <= hand.upper + 1e-9)
        data, gdata = model.createData(), pin.GeometryData(hand.collision_model)
        assert not pin.computeCollisions(model, data, hand.collision_model, gdata, g.q, False)
        obj = fivehand.make_object(SPECS[name])
        com = g.object_pose[:3, :3] @ obj.com + g.object_pose[:3, 3]
        F = np.array([c.force for c in g.contacts])
        P = np.array([c.position for c in g.contacts])
        weight = obj.mass * np.array([0.0, 0.0, -9.81])
        assert np.allclose(F.sum(axis=0) + weight, 0.0, atol=1e-6)  # forces hold the weight
        assert np.allclose(np.cross(P - com, F).sum(axis=0), 0.0, atol=1e-6)  # and no torque
        for c in g.contacts:
            fn = float(c.force @ c.normal)
            ft = np.linalg.norm(c.force - fn * c.normal)
            assert fn >= -1e-9 and ft <= MU * fn + 1e-7  # inside the friction cone
        # joint torques tau = J^T f with J from pinocchio's frame Jacobians
        pin.computeJointJacobians(model, data, g.q)
        pin.updateFramePlacements(model, data)
        tau = np.zeros(model.nv)
        for c in g.contacts:
            fid = model.getFrameId(c.link, pin.FrameType.BODY)
            J6 = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            r = c.position - data.oMf[fid].translation
            Jp = J6[:3] - _skew(r) @ J6[3:]
            tau += Jp.T @ c.force
        assert np.max(np.abs(tau)) <= 1.0 + 1e-6  # tau_max of the job
        assert np.isclose(np.max(np.abs(tau)), g.metrics["max_torque_ratio"], atol=1e-6)


def _skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def test_ranked_by_the_documented_score(results):
    for res in results.values():
        scores = [g.metrics["score"] for g in res.grasps]
        assert scores == sorted(scores, reverse=True)
        for g in res.grasps:
            m = g.metrics
            assert math.isclose(m["score"], m["epsilon"] - 1e-3 * m["total_normal_force"] / m["weight"], abs_tol=1e-11)
            assert math.isclose(grasp_score(m), m["score"], abs_tol=1e-11)


def test_worst_axis_reported(results):
    g = results[("sphere", "power")].grasps[0]
    assert g.metrics["worst_axis_total_normal_force"] >= g.metrics["total_normal_force"] - 1e-9
    assert 0 <= g.metrics["worst_axis_infeasible"] <= 6


def test_object_wider_than_the_pad_gap_gets_none():
    res = synthesize(job(HUGE, "any"))
    assert res.grasps == ()
    assert "wider than the hand's pad gap" in res.reason
    assert "40.0 cm" in res.reason  # the object's width, 2 x 0.2 m


def test_same_seed_same_grasps_other_seed_other_grasps(results):
    again = synthesize(job(SPHERE, "precision"))
    first = results[("sphere", "precision")]
    assert again.to_dict()["grasps"] == first.to_dict()["grasps"]
    other = synthesize(job(SPHERE, "precision", seed=2))
    assert [g.q.tolist() for g in other.grasps] != [g.q.tolist() for g in first.grasps]


#: Runs the jobs of argv[1] (a JSON list of [spec, kind, seed]) in one fresh process and prints
#: the grasps of the last one.
_IN_A_FRESH_PROCESS = """
import json, sys
from fivehand import HandParameters
from fivehand.synthesis import SynthesisJob, synthesize
jobs = [SynthesisJob(HandParameters(), spec, mu=0.5, kind=kind, n_grasps=2, seed=seed, max_attempts=60)
        for spec, kind, seed in json.loads(sys.argv[1])]
for j in jobs[:-1]:
    synthesize(j)
print(json.dumps(synthesize(jobs[-1]).to_dict()["grasps"]))
"""


def assert_same_grasps(a, b):
    """Same kinds, q, poses and contact points bit for bit; forces and metrics to 1e-9."""
    assert len(a) == len(b) >= 1
    for ga, gb in zip(a, b, strict=False):
        assert (ga["kind"], ga["q"], ga["object_pose"]) == (gb["kind"], gb["q"], gb["object_pose"])
        assert [(c["link"], c["position"], c["normal"]) for c in ga["contacts"]] == [
            (c["link"], c["position"], c["normal"]) for c in gb["contacts"]
        ]
        np.testing.assert_allclose(
            [c["force"] for c in ga["contacts"]], [c["force"] for c in gb["contacts"]], rtol=1e-9, atol=1e-9
        )
        assert ga["metrics"].keys() == gb["metrics"].keys()
        for name, value in ga["metrics"].items():
            assert value == pytest.approx(gb["metrics"][name], rel=1e-9, abs=1e-9), name


def test_a_job_does_not_depend_on_the_jobs_run_before_it():
    """The box job alone in a fresh process, after a sphere job in another, and here (after the
    module's jobs): the same grasps. (A sphere precision job run first
    once changed the box's grasps by ~1e-10 rad through coal's Box support, see .object_model.)"""
    import json
    import subprocess
    import sys

    box = [BOX, "any", 0]
    runs = [[box], [[SPHERE, "any", 0], box]]
    procs = [
        subprocess.Popen([sys.executable, "-c", _IN_A_FRESH_PROCESS, json.dumps(r)], stdout=subprocess.PIPE, text=True)
        for r in runs
    ]
    alone, after = [json.loads(p.communicate(timeout=600)[0]) for p in procs]
    assert all(p.returncode == 0 for p in procs)
    here = synthesize(SynthesisJob(HAND, BOX, mu=0.5, kind="any", n_grasps=2, seed=0, max_attempts=60))
    assert_same_grasps(alone, after)
    assert_same_grasps(alone, here.to_dict()["grasps"])


def test_a_job_runs_blas_on_one_thread_and_restores_it(monkeypatch):
    """threadpoolctl's own scan of the loaded libraries, inside and after the job: every BLAS at one
    thread while the job runs (a seed must repeat bit for bit), at the caller's count afterwards."""
    import sys

    from threadpoolctl import threadpool_info, threadpool_limits

    def blas_threads():
        return sorted({lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"})

    module = sys.modules["fivehand.synthesis.synthesize"]
    seen = []
    inner = module._synthesize

    def watched(j):
        seen.append(blas_threads())
        return inner(j)

    monkeypatch.setattr(module, "_synthesize", watched)
    tiny = SynthesisJob(HAND, SPHERE, mu=MU, kind="precision", n_grasps=1, seed=0, max_attempts=1)
    with threadpool_limits(limits=2, user_api="blas"):
        for _ in range(2):  # the second call reuses the process's controller
            synthesize(tiny)
            assert blas_threads() == [2]
    assert seen == [[1], [1]]


def test_box_as_a_convex_gives_the_closed_form_distances():
    """The box the synthesiser queries (a coal.Convex, see .object_model) against a small sphere:
    signed distances equal the closed form (outside: to the nearest surface point; inside: minus
    the depth) to GJK/EPA's accuracy."""
    from fivehand.synthesis.object_model import box_convex

    h = np.asarray(BOX["size"]) / 2
    geom, r = box_convex(h), 0.004
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    rng = np.random.default_rng(5)
    for p in rng.uniform(-2 * h, 2 * h, size=(300, 3)):
        outside = np.linalg.norm(np.maximum(np.abs(p) - h, 0.0))
        exact = (outside if outside > 0 else float(np.max(np.abs(p) - h))) - r
        d = coal.distance(
            geom, coal.Transform3s(), coal.Sphere(r), coal.Transform3s(np.eye(3), p), req, coal.DistanceResult()
        )
        assert d == pytest.approx(exact, abs=2e-6), p


def test_result_round_trips_and_the_grasp_document_reads_back_exactly(results, tmp_path):
    from fivehand import Grasp

    res = results[("box", "power")]
    back = SynthesisResult.from_dict(res.to_dict())
    assert np.array_equal(back.grasps[0].q, res.grasps[0].q)
    g = res.grasps[0]
    g.save(tmp_path / "g.json")
    doc = Grasp.load(tmp_path / "g.json")
    assert doc.to_dict() == g.to_dict() and np.array_equal(doc.q, g.q)
    np.testing.assert_allclose(doc.object_pose, g.object_pose, atol=1e-15)  # quaternion round trip
    assert doc.hand == HAND and doc.object == BOX and doc.mu == MU and doc.mass == BOX["mass"]
    assert isinstance(doc.metrics["force_closure"], bool) and isinstance(doc.metrics["n_contacts"], int)
    assert doc.metrics["n_contacts"] == len(doc.contacts)
    assert [c.loaded for c in doc.contacts] == [bool(np.linalg.norm(c.force) > 1e-9) for c in g.contacts]


def test_bad_input():
    with pytest.raises(InvalidParameter):
        synthesize({"hand": "not a job"})
    with pytest.raises(UnknownName):
        synthesize(job({"type": "banana", "mass": 1.0}, "any"))
    with pytest.raises(InvalidParameter):
        SynthesisJob(HAND, SPHERE, mu=-0.1)

"""Compliance of grasp documents: ``fivehand stiffness``, the synthesis metrics, the report section.

Independent values: the stiffness of a rigid hand is the contact springs in parallel,
K = Σ [I; [r_i]ₓ] Ks_i [I, −[r_i]ₓ], written here from the document's contacts and the box's
centre; the wrench response must balance the load (Σ Δλ = −f, Σ r × Δλ = −m); Hertz's law gives how
the pad flags scale the springs (k ∝ E^(2/3), k_θ independent of E, k_n ∝ P^(1/3), k_θ ∝ P); the
synthesised ``stiffness_min`` and ``sigma_min_G`` are recomputed with numpy from SynGrasp's formula,
``fivehand.kinematics.hand_jacobian`` (not the compliance package's Jacobians), the URDF radii as
yourdfpy reads them and the box's closed-form max radius; the compliance ellipsoid in the page is read
back from meshcat's scene tree.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
import umsgpack
from meshcat.servers.tree import find_node

import fivehand
from fivehand import Grasp, HandParameters
from fivehand.cli import main
from fivehand.synthesis import SynthesisJob, synthesize

ROOT = Path(__file__).resolve().parents[1]
BOX = {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.15}
BOX_RADIUS = math.sqrt(0.025**2 + 0.02**2 + 0.03**2)  # the box's max radius about its centre [m]


@pytest.fixture(scope="module")
def docs(tmp_path_factory):
    """A precision and a power grasp of the box, written as documents."""
    root = tmp_path_factory.mktemp("stiffness")
    out = {}
    for kind in ("precision", "power"):
        res = synthesize(SynthesisJob(HandParameters(), BOX, mu=0.8, kind=kind, n_grasps=1, seed=0, max_attempts=60))
        assert res.grasps, res.reason
        out[kind] = root / f"{kind}.json"
        res.grasps[0].save(out[kind])
    return out


def run_json(capsys, *argv):
    assert main(["stiffness", *map(str, argv), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def spring_block(n, kn, kt):
    nn = np.outer(n, n)
    return kn * nn + kt * (np.eye(3) - nn)


def parallel_springs(grasp, kn, kt, which=None):
    """K of rigid fingers: the contact springs in parallel about the box's centre (its pose's origin)."""
    c = grasp.pose[:3, 3]
    K = np.zeros((6, 6))
    for i, contact in enumerate(grasp.contacts):
        if which is not None and i not in which:
            continue
        A = np.hstack([np.eye(3), -skew(contact.position - c)])  # twist -> displacement of the point
        K += A.T @ spring_block(contact.normal / np.linalg.norm(contact.normal), kn, kt) @ A
    return K


# -- fivehand stiffness ---------------------------------------------------------------------------------------


def test_a_rigid_hand_is_its_contact_springs_in_parallel_and_unloaded_contacts_count(docs, capsys):
    grasp = Grasp.load(docs["power"])
    unloaded = [i for i, c in enumerate(grasp.contacts) if c.loaded is False]
    assert unloaded, "the power grasp should have a contact without load"
    d = run_json(capsys, docs["power"], "--kq", "inf", "--ks", "5000,3000")
    K = parallel_springs(grasp, 5000.0, 3000.0)
    np.testing.assert_allclose(d["center"], grasp.pose[:3, 3], atol=1e-15)
    np.testing.assert_allclose(d["stiffness_matrix"], K, rtol=1e-10, atol=1e-10 * np.abs(K).max())
    assert d["n_contacts"] == len(grasp.contacts)
    assert [c["index"] for c in d["contacts"]] == list(range(len(grasp.contacts)))
    assert d["stiffness_min"] == pytest.approx(np.linalg.eigvalsh(K[:3, :3])[0], rel=1e-10)
    assert all(v is None for v in d["joint_stiffness"].values())  # inf: rigid
    loaded = [i for i in range(len(grasp.contacts)) if i not in unloaded]
    d = run_json(capsys, docs["power"], "--kq", "inf", "--ks", "5000,3000", "--loaded-only")
    assert [c["index"] for c in d["contacts"]] == loaded
    K = parallel_springs(grasp, 5000.0, 3000.0, loaded)
    np.testing.assert_allclose(d["stiffness_matrix"], K, rtol=1e-10, atol=1e-10 * np.abs(K).max())


def test_the_wrench_response_balances_the_load(docs, capsys):
    grasp = Grasp.load(docs["precision"])
    c = grasp.pose[:3, 3]
    w = np.array([0.3, -0.2, -1.0, 0.004, 0.0, -0.002])
    d = run_json(capsys, docs["precision"], "--kq", "inf", "--ks", "4000,2500", "--wrench", ",".join(map(str, w)))
    K = parallel_springs(grasp, 4000.0, 2500.0)
    u = np.linalg.solve(K, w)  # the closed form: K u = w
    r = d["response"]
    np.testing.assert_allclose(r["translation"] + r["rotation"], u, rtol=1e-9, atol=1e-12)
    for contact, f in zip(
        grasp.contacts, r["contact_forces"], strict=False
    ):  # each spring pushes back on its displacement
        A = np.hstack([np.eye(3), -skew(contact.position - c)])
        np.testing.assert_allclose(f, -spring_block(contact.normal, 4000.0, 2500.0) @ A @ u, atol=1e-12)
    # the compliant hand (default springs): the contact force changes balance the load, and do positive work
    d = run_json(capsys, docs["precision"], "--wrench", ",".join(map(str, w)))
    F = np.array(d["response"]["contact_forces"])
    P = np.array([contact.position - c for contact in grasp.contacts])
    np.testing.assert_allclose(F.sum(axis=0), -w[:3], atol=1e-12)
    np.testing.assert_allclose(np.cross(P, F).sum(axis=0), -w[3:], atol=1e-12)
    du = np.array(d["response"]["translation"] + d["response"]["rotation"])
    assert w @ du > 0
    push = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0])  # 1 N through the centre moves it at most compliance_max
    d = run_json(capsys, docs["precision"], "--wrench", "0,0,-1,0,0,0")
    assert np.linalg.norm(d["response"]["translation"]) <= d["compliance_max"] * (1 + 1e-12)
    assert d["response"]["wrench"] == push.tolist()


def test_pad_flags_scale_the_springs_as_hertz_says(docs, capsys):
    base = run_json(capsys, docs["precision"])["contacts"]
    stiff = run_json(capsys, docs["precision"], "--pad-modulus", "8e6")["contacts"]
    loaded = run_json(capsys, docs["precision"], "--pad-preload", "8")["contacts"]
    for b, s, p in zip(base, stiff, loaded, strict=False):
        assert s["k_n"] / b["k_n"] == pytest.approx(8 ** (2 / 3), rel=1e-12)  # 2 E* a, a ∝ E*^(-1/3)
        assert s["k_t"] / b["k_t"] == pytest.approx(8 ** (2 / 3), rel=1e-12)
        assert s["k_theta"] / b["k_theta"] == pytest.approx(1.0, rel=1e-12)  # G a³ ∝ E · 1/E
        assert p["k_n"] / b["k_n"] == pytest.approx(2.0, rel=1e-12)  # a ∝ P^(1/3)
        assert p["k_theta"] / b["k_theta"] == pytest.approx(8.0, rel=1e-12)  # a³ ∝ P


def test_spring_flags_set_the_contacts_and_joints_they_name(docs, capsys):
    grasp = Grasp.load(docs["power"])
    base = run_json(capsys, docs["power"])
    last_link = grasp.contacts[-1].link
    d = run_json(
        capsys,
        docs["power"],
        "--ks",
        "1=8000",
        "--ks",
        f"{last_link}=,1500",
        "--kq",
        "0.5,thumb_ip_flex=inf,index_dip_flex=2",
    )
    for i, (b, c) in enumerate(zip(base["contacts"], d["contacts"], strict=False)):
        on_link = grasp.contacts[i].link == last_link
        assert c["k_n"] == (8000.0 if i == 1 else b["k_n"])
        assert c["k_t"] == (1500.0 if on_link else b["k_t"])
        assert c["k_theta"] == b["k_theta"]
    expected = {j: 0.5 for j in fivehand.JOINTS} | {"thumb_ip_flex": None, "index_dip_flex": 2.0}
    assert d["joint_stiffness"] == expected
    assert base["stiffness_min"] == pytest.approx(Grasp.load(docs["power"]).metrics["stiffness_min"], rel=1e-12)


def test_the_table_names_the_numbers(docs, capsys):
    assert main(["stiffness", str(docs["precision"]), "--wrench", "0,0,-1,0,0,0"]) == 0
    text = capsys.readouterr().out
    d = run_json(capsys, docs["precision"], "--wrench", "0,0,-1,0,0,0")
    for needle in (
        "stiffness_min",
        "principal translational stiffness",
        "sigma_min_G",
        "isotropy_G",
        "internal forces",
        "object translation",
        "force change",
        f"{d['stiffness_min']:.6g} N/m",
        f"{d['sigma_min_G']:.6g}",
    ):
        assert needle in text, needle
    for t in d["principal_translational"]:
        assert f"{t['stiffness']:.6g}" in text


def node(scene, path):
    return find_node(scene.vis.window.tree, ["meshcat", "fivehand", *path.split("/")])


def test_the_page_draws_the_closed_form_compliance_ellipsoid(docs, capsys, tmp_path):
    from fivehand.compliance import ContactStiffness
    from fivehand.compliance.document import grasp_compliance
    from fivehand.viewer import Scene
    from fivehand.viewer.ellipsoids import show_grasp_compliance

    grasp = Grasp.load(docs["precision"])
    m = len(grasp.contacts)
    a = grasp_compliance(grasp, ks=ContactStiffness.uniform(m, 4000.0, 2500.0), kq=math.inf)
    scene = Scene()
    marker = show_grasp_compliance(scene, grasp, a, magnification=20.0)
    T = np.array(umsgpack.unpackb(node(scene, "compliance/ellipsoid").transform)["matrix"]).reshape(4, 4).T
    Ct = np.linalg.inv(parallel_springs(grasp, 4000.0, 2500.0))[:3, :3]  # translational compliance [m/N]
    np.testing.assert_allclose(
        np.sort(np.linalg.svd(T[:3, :3], compute_uv=False)), 20.0 * np.linalg.eigvalsh(Ct), rtol=1e-9
    )
    np.testing.assert_allclose(T[:3, 3], grasp.pose[:3, 3], atol=1e-15)
    assert node(scene, "object") is not None and node(scene, "hand") is not None
    assert marker.magnification == 20.0
    page = tmp_path / "k.html"
    assert main(["stiffness", str(docs["power"]), "--html", str(page)]) == 0
    assert f"wrote {page}" in capsys.readouterr().err
    text = page.read_text()
    assert "<script" in text and 'src="http' not in text and text.count("handle_command") > 66


def singular_document(docs, tmp_path):
    """The precision grasp with two hard-finger contacts: free to spin about the line through them.

    The first contact and the one whose normal opposes it most (on the opposite face), so that a
    soft finger's torsion, about each normal, has a component about that line.
    """
    data = json.loads(docs["precision"].read_text())
    normals = np.array([c["normal"] for c in data["contacts"]])
    data["contacts"] = [data["contacts"][0], data["contacts"][int(np.argmin(normals @ normals[0]))]]
    data.pop("metrics")
    data.pop("plan")  # the plan of three contacts is not this document's
    path = tmp_path / "two.json"
    path.write_text(json.dumps(data))
    p = np.array([c["position"] for c in data["contacts"]])
    return path, (p[1] - p[0]) / np.linalg.norm(p[1] - p[0]), p.mean(axis=0)


def test_a_singular_grasp_is_analysed_and_a_load_along_its_free_twist_is_refused(docs, capsys, tmp_path):
    path, axis, mid = singular_document(docs, tmp_path)
    d = run_json(capsys, path)
    assert d["rank_K"] == 5 and len(d["free_motions"]) == 1
    free = np.array(d["free_motions"][0])
    c = np.array(d["center"])
    # the free twist is a rotation about the contact line: ω ∥ axis, v = ω × (c − point on the line)
    omega = free[3:] / np.linalg.norm(free[3:])
    assert abs(abs(omega @ axis) - 1) < 1e-9
    np.testing.assert_allclose(free[:3], np.cross(free[3:], c - mid), atol=1e-9)
    assert main(["stiffness", str(path)]) == 0
    assert "free twist" in capsys.readouterr().out
    m = ",".join(str(x) for x in np.r_[np.zeros(3), 0.01 * axis])
    for argv in (["--wrench", m], ["--html", str(tmp_path / "x.html")]):
        assert main(["stiffness", str(path), *argv]) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and "free along 1 twist" in err, err
    assert not (tmp_path / "x.html").exists()
    assert main(["stiffness", str(path), "--contact-model", "sfc", "--wrench", m]) == 0  # torsion holds it


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["examples/grasps/box_tripod.json"], "hand"),
        (["{doc}", "--wrench", "1,2"], "--wrench"),
        (["{doc}", "--wrench", "0,0,nan,0,0,0"], "--wrench"),
        (["{doc}", "--wrench", "1e308,1e308,0,0,0,0"], "overflow"),  # finite, but its response is not
        (["{doc}", "--kq", "stiff"], "--kq"),
        (["{doc}", "--kq", "index_knuckle=1"], "index_knuckle"),
        (["{doc}", "--kq", "-1"], "--kq"),
        (["{doc}", "--ks", "99=1000"], "contact index"),
        (["{doc}", "--ks", "pinky=1000"], "links are"),
        (["{doc}", "--ks", "1,2,3,4"], "--ks"),
        (["{doc}", "--ks", "0"], "--ks"),
        (["{doc}", "--pad-modulus", "0"], "--pad-modulus"),
        (["{doc}", "--pad-modulus", "1e20"], "modulus"),
        (["{doc}", "--contact-model", "fpc"], "--contact-model"),
        (["{fpc}"], "frictionless"),
        (["{doc}", "--html", "/nonexistent-dir/x.html"], "x.html"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(docs, capsys, tmp_path, argv, needle):
    data = json.loads(docs["precision"].read_text())
    data["contact_model"] = "fpc"
    (tmp_path / "fpc.json").write_text(json.dumps(data))
    argv = [a.format(doc=docs["precision"], fpc=tmp_path / "fpc.json") for a in argv]
    argv = [str(ROOT / a) if a.startswith("examples/") else a for a in argv]
    assert main(["stiffness", *argv]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and needle in err, err


# -- synthesis: the documents' metrics and results.csv ----------------------------------------------------------


def urdf_radii(hand):
    """{link: largest sphere or cylinder radius of its collisions}, read by yourdfpy (None: none)."""
    import yourdfpy

    robot = yourdfpy.URDF.load(io.StringIO(hand.urdf), load_meshes=False, build_scene_graph=False)
    out = {}
    for name, link in robot.link_map.items():
        radii = [
            g.geometry.sphere.radius if g.geometry.sphere is not None else g.geometry.cylinder.radius
            for g in link.collisions
            if g.geometry.sphere is not None or g.geometry.cylinder is not None
        ]
        out[name] = max(radii) if radii else None
    return out


def hertz(R, E=1e6, nu=0.5, P=1.0):
    """Linearised Hertz pad (Johnson 1985; Mindlin 1949): k_n, k_t [N/m]."""
    e_star = E / (1 - nu**2)
    a = (3 * P * R / (4 * e_star)) ** (1 / 3)
    return 2 * e_star * a, 8 * (E / (2 * (1 + nu))) * a / (2 - nu)


def test_synthesis_records_syngrasp_stiffness_and_sigma_min_g(docs):
    from fivehand.hand.actuators import joint_gains
    from fivehand.kinematics import hand_jacobian

    for kind, path in docs.items():
        grasp = Grasp.load(path)
        hand = grasp.load_hand()
        radii = urdf_radii(hand)
        P = np.array([c.position for c in grasp.contacts])
        c = grasp.pose[:3, 3]
        J = hand_jacobian(hand, grasp.q, [(x.link, x.position) for x in grasp.contacts], point_frame="wrist")
        Cs = np.zeros((3 * len(P), 3 * len(P)))
        for i, contact in enumerate(grasp.contacts):
            kn, kt = hertz(radii[contact.link] or 0.02)
            Cs[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = np.linalg.inv(spring_block(contact.normal, kn, kt))
        kp = joint_gains(hand.params).kp
        kq = np.array([kp[j] for j in sorted(hand.q_index, key=hand.q_index.get)])
        G = np.vstack([np.tile(np.eye(3), len(P)), np.hstack([skew(p - c) for p in P])])
        K = G @ np.linalg.inv(Cs + J @ np.diag(1 / kq) @ J.T) @ G.T  # SGgraspStiffness
        assert grasp.metrics["stiffness_min"] == pytest.approx(np.linalg.eigvalsh(K[:3, :3])[0], rel=1e-9), kind
        G[3:] /= BOX_RADIUS
        assert grasp.metrics["sigma_min_G"] == pytest.approx(np.linalg.svd(G, compute_uv=False)[5], rel=1e-9), kind
        assert type(grasp.metrics["stiffness_min"]) is float


def test_results_csv_has_the_columns_and_the_report_a_stiffness_section(tmp_path):
    from fivehand.report import stiffness_rows, write_report
    from fivehand.synthesis.batch.runner import run_jobs

    out = tmp_path / "out"
    jobs = [
        SynthesisJob(HandParameters(), BOX, mu=0.8, kind=kind, n_grasps=2, seed=1, max_attempts=40)
        for kind in ("precision", "power")
    ]
    run_jobs(jobs, out, workers=1, progress=False)
    with open(out / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert rows
    for r in rows:
        doc = Grasp.load(out / r["grasp_file"])
        assert float(r["stiffness_min"]) == doc.metrics["stiffness_min"] > 0
        assert float(r["sigma_min_G"]) == doc.metrics["sigma_min_G"] > 0
    best = stiffness_rows(out)
    assert len(best) == len({r["job_id"] for r in rows})
    for r in best:  # the table's numbers are the documents' own
        assert r["analysis"]["stiffness_min"] == pytest.approx(float(r["stiffness_min"]), rel=1e-12)
        assert r["analysis"]["translational_stiffness"][0] == r["analysis"]["stiffness_min"]
    page = write_report(tmp_path / "rep", figures=False, synthesis=out).read_text()
    section = page[page.index("<h2>Grasp stiffness</h2>") :]
    table = section[: section.index("</table>")]
    assert table.count("<tr") == 1 + len(best)
    for r in best:
        assert f"<td>{r['analysis']['translational_stiffness'][0]:.0f}</td>" in table
        assert f"<td>{r['analysis']['sigma_min_G']:.3f}</td>" in table
    assert "stiffness_min = k₁" in section and "σ_min(G)" in section
    assert (tmp_path / "rep" / "stiffness.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_run_without_grasps_has_a_stiffness_section_that_says_so(tmp_path):
    from fivehand.report import write_report
    from fivehand.synthesis.batch.runner import run_jobs

    crate = {"type": "box", "size": [0.3, 0.3, 0.3], "mass": 0.5}  # wider than the hand's pad gap
    run_jobs([SynthesisJob(HandParameters(), crate, mu=0.8)], tmp_path / "out", workers=1, progress=False)
    page = write_report(tmp_path / "rep", figures=False, synthesis=tmp_path / "out").read_text()
    assert "<h2>Grasp stiffness</h2><p>No job found a grasp" in page
    assert not (tmp_path / "rep" / "stiffness.png").exists()

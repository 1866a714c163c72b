"""The grasp document across synthesize -> analyze -> view, its schemas, and old results folders.

Independent checks: joint torques against finite differences of the contact points'
forward kinematics (virtual work), the drawn hand against the drawn box by the
closed-form point-box distance, the JSON Schemas by the ``jsonschema`` library
(a second validator, not pydantic), the old folder format by its known structure.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import numpy as np
import pinocchio as pin
import pytest
import umsgpack
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from meshcat.servers.tree import find_node

import fivehand
from fivehand import Grasp, HandParameters
from fivehand._util.errors import InvalidParameter
from fivehand.cli import COMMANDS, build_parser, main
from fivehand.document import DocumentError
from fivehand.document.schema import SCHEMAS, json_schema

ROOT = Path(__file__).resolve().parents[1]
BOX = {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.15}
HAND = {"hl": 0.17, "hb": 0.08, "side": "left"}  # not the default hand: the viewer must use the document's


@pytest.fixture(scope="module")
def synthesis(tmp_path_factory):
    """A results folder written by ``fivehand synthesize`` (a box and a crate too wide for the hand)."""
    root = tmp_path_factory.mktemp("doc")
    jobs = root / "jobs.yaml"
    jobs.write_text(
        yaml.safe_dump(
            {
                "objects": [
                    {"name": "block", **BOX},
                    {"name": "crate", "type": "box", "size": [0.3, 0.3, 0.3], "mass": 1},
                ],
                "hands": [HAND],
                "mu": 0.8,
                "grasps": {"kind": "any", "count": 2, "max_attempts": 60},
            }
        )
    )
    assert main(["synthesize", str(jobs), "--out", str(root / "out"), "--workers", "1", "--quiet"]) == 0
    docs = sorted((root / "out" / "grasps").glob("*.json"))
    assert docs, "the box job found no grasp"
    return root / "out", docs


def test_synthesize_analyze_view_on_the_same_files(synthesis, tmp_path, capsys):
    """Each written document analyses to its own metrics (1e-9) with the torques within tau_max, and views."""
    out, docs = synthesis
    for doc in docs:
        assert main(["analyze", str(doc), "--json"]) == 0
        d = json.loads(capsys.readouterr().out)
        written = json.loads(doc.read_text())["metrics"]
        assert set(d["metrics"]) == {
            "force_closure",
            "epsilon",
            "n_contacts",
            "total_normal_force",
            "equilibrium_residual",
            "max_torque_ratio",
            "weight",
            "stiffness_min",
            "sigma_min_G",
        }
        for name, value in d["metrics"].items():
            assert type(value) is type(written[name]), name
            assert value == pytest.approx(written[name], abs=1e-9), name
        assert d["within_tau_max"] is True and d["max_abs_torque"] <= d["tau_max"]
        assert main(["analyze", str(doc)]) == 0
        assert "max |tau|" in capsys.readouterr().out
        page = tmp_path / f"{doc.stem}.html"
        assert main(["view", "--grasp", str(doc), "--html", str(page)]) == 0
        assert page.read_text().count("handle_command") > 66
        capsys.readouterr()
        if "simulate" in COMMANDS:  # the physics step reads the same document (added with `fivehand simulate`)
            assert main(["simulate", str(doc), "--quiet"]) == 0, "fivehand simulate on a synthesised document"


def test_joint_torques_are_the_virtual_work_of_the_contact_forces(synthesis, capsys):
    """tau_i = d/dq_i sum_k f_k . p_k(q), p_k fixed on its link: central differences of forward kinematics."""
    doc = synthesis[1][0]
    grasp = Grasp.load(doc)
    assert main(["analyze", str(doc), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    hand = grasp.load_hand()
    model, data = hand.model, hand.model.createData()
    forces = np.array(d["forces"])
    pin.framesForwardKinematics(model, data, grasp.q)
    local = [(model.getFrameId(c.link), data.oMf[model.getFrameId(c.link)].actInv(c.position)) for c in grasp.contacts]

    def work(q):
        pin.framesForwardKinematics(model, data, q)
        return sum(f @ data.oMf[fid].act(r) for f, (fid, r) in zip(forces, local, strict=False))

    h = 1e-6
    for joint, tau in d["joint_torques"].items():
        i = hand.q_index[joint]
        e = np.zeros(model.nq)
        e[i] = h
        assert tau == pytest.approx((work(grasp.q + e) - work(grasp.q - e)) / (2 * h), abs=1e-7), joint
    assert max(abs(t) for t in d["joint_torques"].values()) == pytest.approx(d["max_abs_torque"])


# -- the view: the document's hand touches the object ------------------------------------------------------


def _shape_samples(scene, name: str, n: int, rng) -> np.ndarray | None:
    """Points on the surface of a drawn hand geometry (wrist frame), from meshcat's own scene tree."""
    node = find_node(scene.vis.window.tree, ["meshcat", "fivehand", "hand", "visuals", name])
    obj = umsgpack.unpackb(node.object)["object"]
    g = obj["geometries"][0]
    T = np.array(umsgpack.unpackb(node.transform)["matrix"]).reshape(4, 4).T
    T = T @ np.array(obj["object"]["matrix"]).reshape(4, 4).T
    u = rng.standard_normal((n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    if g["type"] == "SphereGeometry":
        local = g["radius"] * u
    elif g["type"] == "CylinderGeometry":  # along local y, centred
        theta = rng.uniform(0, 2 * np.pi, n)
        r = g["radiusTop"]
        local = np.column_stack([r * np.cos(theta), rng.uniform(-0.5, 0.5, n) * g["height"], r * np.sin(theta)])
    elif g["type"] == "BoxGeometry":
        h = 0.5 * np.array([g["width"], g["height"], g["depth"]])
        local = rng.uniform(-h, h, (n, 3))
        axis = rng.integers(0, 3, n)
        local[np.arange(n), axis] = np.sign(rng.standard_normal(n)) * h[axis]
    else:
        return None
    return local @ T[:3, :3].T + T[:3, 3]


def _box_signed_distance(points: np.ndarray, T: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Closed-form signed distance (negative inside) from points to a posed box of half extents ``half``."""
    local = (points - T[:3, 3]) @ T[:3, :3]
    excess = np.abs(local) - half
    outside = np.linalg.norm(np.maximum(excess, 0.0), axis=1)
    return np.where(outside > 0, outside, excess.max(axis=1))


def test_the_view_draws_the_document_hand_with_its_contact_links_on_the_object(synthesis):
    from fivehand.cli.view_cmd import build_scene

    rng = np.random.default_rng(0)
    for doc in synthesis[1]:
        grasp = Grasp.load(doc)
        scene = build_scene(build_parser().parse_args(["view", "--grasp", str(doc), "--geometry", "collision"]))
        obj = find_node(scene.vis.window.tree, ["meshcat", "fivehand", "object"])
        box = umsgpack.unpackb(obj.object)["object"]["geometries"][0]
        half = 0.5 * np.array([box["width"], box["height"], box["depth"]])
        T_obj = np.array(umsgpack.unpackb(obj.transform)["matrix"]).reshape(4, 4).T
        np.testing.assert_allclose(half, 0.5 * np.array(BOX["size"]))
        hand = fivehand.load_hand(HandParameters(**HAND))
        for contact in grasp.contacts:
            names = [
                g.name
                for g in hand.collision_model.geometryObjects
                if hand.model.frames[g.parentFrame].name == contact.link
            ]
            samples = [s for s in (_shape_samples(scene, name, 4000, rng) for name in names) if s is not None]
            assert samples, contact.link
            d = _box_signed_distance(np.vstack(samples), T_obj, half)
            # touching: the nearest surface point within 1 mm (+ sampling), no penetration beyond 1 mm
            assert -1.1e-3 <= d.min() <= 1.5e-3, (doc.name, contact.link, d.min())
            assert abs(_box_signed_distance(contact.position[None], T_obj, half)[0]) < 1e-6  # on the surface


# -- schemas --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", SCHEMAS)
def test_fivehand_schema_prints_a_valid_json_schema(name, capsys):
    assert main(["schema", name]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema == json_schema(name)


def test_every_example_and_every_written_file_is_valid_against_its_schema(synthesis):
    grasp, job, obj = (jsonschema.Draft202012Validator(json_schema(n)) for n in ("grasp", "job", "object"))
    examples = sorted((ROOT / "examples" / "grasps").glob("*.json"))
    jobs = sorted((ROOT / "examples" / "jobs").glob("*.yaml"))
    assert examples and jobs
    for path in examples + synthesis[1]:
        grasp.validate(json.loads(path.read_text()))
        Grasp.load(path)  # and the reader takes it
    for path in jobs:
        data = yaml.safe_load(path.read_text())
        job.validate(data)
        for spec in data["objects"]:
            obj.validate({k: v for k, v in spec.items() if k != "name"})
    manifest = json.loads((synthesis[0] / "manifest.json").read_text())
    for entry in manifest["jobs"]:
        obj.validate(entry["job"]["object_spec"])


@pytest.mark.parametrize(
    "mutate",
    [
        lambda d: d.update(spare=1),
        lambda d: d.update(mu="high"),
        lambda d: d["contacts"][0].update(normal=[1, 0, 0, 0]),
        lambda d: d.update(friction_edges=2),
        lambda d: d["object"].update(density=1000.0),  # mass and density
        lambda d: d["object"].update(type="cone"),
        lambda d: d["object_pose"].update(quaternion_xyzw=[0, 0, 1]),
        lambda d: d["metrics"].update(force_closure=[1]),
        lambda d: d.update(q=[0.0] * 25),  # a list needs its order (the reader says so; the schema only allows it)
    ],
)
def test_the_schema_and_the_reader_refuse_the_same_documents(synthesis, mutate):
    data = json.loads(synthesis[1][0].read_text())
    mutate(data)
    with pytest.raises(InvalidParameter):
        Grasp.from_dict(data)
    if not isinstance(data.get("q"), list):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate(data, json_schema("grasp"))


# -- the document ------------------------------------------------------------------------------------------------


def test_document_fields_types_and_provenance(synthesis):
    out, docs = synthesis
    data = json.loads(docs[0].read_text())
    assert data["format"] == "fivehand-grasp/2" and data["frame"] == "wrist"
    assert data["units"] == {
        "length": "m",
        "angle": "rad",
        "mass": "kg",
        "force": "N",
        "torque": "N m",
        "acceleration": "m/s^2",
    }
    assert data["hand"] == {**{"proportions": "paper", "radius_scale": 1.0, "density": 1100.0}, **HAND}
    assert list(data["q"]) == list(fivehand.JOINTS)
    assert data["object"] == BOX and data["mass"] == BOX["mass"]
    assert data["gravity"] == [0.0, 0.0, -9.81] and data["mu"] == 0.8 and data["tau_max"] == 1.0
    assert data["metrics"]["force_closure"] is True and type(data["metrics"]["n_contacts"]) is int
    for c in data["contacts"]:
        assert c["loaded"] == (np.linalg.norm(c["force"]) > 1e-9)
    prov = data["provenance"]
    assert prov["fivehand_version"] == fivehand.__version__ and prov["seed"] == 0
    assert prov["created_by"].startswith("fivehand synthesize ") and prov["created_by"].endswith("jobs.yaml")
    assert (out / "jobs" / f"{prov['job_id']}.json").is_file()
    job = json.loads((out / "jobs" / f"{prov['job_id']}.json").read_text())
    assert job["grasps"][int(docs[0].stem.rsplit("-", 1)[1]) - 1] == data  # the job file holds the same document


def test_hand_fields_are_every_handparameters_field():
    from dataclasses import fields

    from fivehand.document.hand import HandRecord

    assert list(HandRecord.model_fields) == [f.name for f in fields(HandParameters)]


vec = st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(vec, vec.filter(lambda n: np.linalg.norm(n) > 1e-3), vec), min_size=1, max_size=6),
    st.floats(0, 2),
)
def test_bare_documents_round_trip(contacts, mu):
    g = Grasp(contacts=tuple(fivehand.GraspContact(None, p, n, f) for p, n, f in contacts), mu=mu)
    back = Grasp.from_dict(json.loads(g.to_json()))
    assert back.to_dict() == g.to_dict()
    for c, (_p, n, f) in zip(back.contacts, contacts, strict=False):
        np.testing.assert_allclose(c.normal, np.array(n) / np.linalg.norm(n), atol=1e-15)
        assert c.loaded == (np.linalg.norm(f) > 1e-9)


def test_a_frictionless_bare_document_analyses_and_prints(tmp_path, capsys):
    """fpc contacts have no cone margin (null in JSON): the table says n/a instead of crashing."""
    doc = json.loads((ROOT / "examples" / "grasps" / "box_tripod.json").read_text())
    doc.update(contact_model="fpc", min_normal_force=0.0, max_normal_force=None, external_wrench=None)
    path = tmp_path / "fpc.json"
    path.write_text(json.dumps(doc))
    assert main(["analyze", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["cone_margin"] is None
    assert main(["analyze", str(path)]) == 0
    assert "smallest cone margin n/a" in capsys.readouterr().out


def test_file_reads_go_through_the_one_reading_function():
    """Only fivehand/document/read.py parses JSON or YAML files (hand/data.py and grasp_types/template.py
    read the package's own data; object.py decodes its own cache key)."""
    allowed = {"document/read.py", "hand/data.py", "grasp_types/template.py", "document/object.py"}
    for path in (ROOT / "fivehand").rglob("*.py"):
        rel = path.relative_to(ROOT / "fivehand").as_posix()
        text = path.read_text()
        if rel not in allowed:
            assert not re.search(r"json\.loads?\(|yaml\.(safe_)?load\(", text), rel


# -- migration of fivehand-batch/1 folders ------------------------------------------------------------------


def _old_folder(root: Path, job_file: Path) -> Path:
    """A results folder as fivehand 0.1 wrote it: manifest fivehand-batch/1, grasp files in the viewer format."""
    job = {
        "hand": {
            "hl": 0.19,
            "hb": 0.09,
            "side": "right",
            "proportions": "paper",
            "radius_scale": 1.0,
            "density": 1100.0,
        },
        "object_spec": {"type": "sphere", "radius": 0.03, "mass": 0.1},
        "mu": 0.5,
        "kind": "any",
        "n_grasps": 1,
        "seed": 0,
        "gravity": [0.0, 0.0, -9.81],
        "worst_axis": False,
        "tau_max": 1.0,
        "max_attempts": 20,
    }
    (root / "jobs").mkdir(parents=True)
    (root / "grasps").mkdir()
    (root / "manifest.json").write_text(
        json.dumps(
            {
                "format": "fivehand-batch/1",
                "job_file": str(job_file),
                "jobs": [{"job_id": "0123456789abcdef", "object": "ball", "job": job}],
            }
        )
    )
    grasp = {
        "kind": "precision",
        "q": [0.0] * 25,
        "object_pose": np.eye(4).tolist(),
        "metrics": {"force_closure": 1.0},
        "contacts": [{"link": "index_tip", "position": [0.1, 0, 0], "normal": [0, 0, 1], "force": [0, 0, 1]}],
    }
    (root / "jobs" / "0123456789abcdef.json").write_text(
        json.dumps(
            {"job_id": "0123456789abcdef", "job": job, "grasps": [grasp], "attempts": 3, "seconds": 0.1, "reason": None}
        )
    )
    view = {
        "q": {j: 0.0 for j in fivehand.JOINTS},
        "contacts_frame": "wrist",
        "mu": 0.5,
        "object": {"type": "sphere", "radius": 0.03, "pose": {"position": [0.1, 0, 0], "quaternion": [0, 0, 0, 1]}},
        "contacts": grasp["contacts"],
    }
    (root / "grasps" / "0123456789abcdef-1.json").write_text(json.dumps(view))
    (root / "results.csv").write_text("job_id,rank\n0123456789abcdef,1\n")
    (root / "jobs.csv").write_text("job_id\n0123456789abcdef\n")
    return root


def test_an_old_results_folder_is_refused_with_how_to_rerun_it(tmp_path, capsys):
    job_file = tmp_path / "jobs.yaml"
    job_file.write_text(
        yaml.safe_dump({"objects": [{"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1}], "mu": 0.5})
    )
    old = _old_folder(tmp_path / "old", job_file)
    rerun = f"fivehand synthesize {job_file} --out NEWDIR"
    for argv in (
        ["synthesize", str(job_file), "--out", str(old), "--resume", "--quiet"],
        ["synthesize", str(job_file), "--out", str(old), "--quiet"],
        ["report", "--out", str(tmp_path / "rep"), "--no-figures", "--synthesis", str(old)],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "fivehand-batch/1" in err and rerun in err, err
    assert not (tmp_path / "rep").exists()
    assert json.loads((old / "manifest.json").read_text())["format"] == "fivehand-batch/1"  # left untouched
    for argv in (
        ["view", "--grasp", str(old / "grasps" / "0123456789abcdef-1.json"), "--html", str(tmp_path / "v")],
        ["analyze", str(old / "grasps" / "0123456789abcdef-1.json")],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "older fivehand" in err and "fivehand synthesize JOBFILE" in err, err
    with pytest.raises(DocumentError, match="format='<missing>'"):
        Grasp.load(old / "grasps" / "0123456789abcdef-1.json")


def test_the_documented_grasp_document_is_valid(capsys, tmp_path):
    """The example of docs/grasp-document.md is a valid, complete grasp document."""
    text = (ROOT / "docs" / "grasp-document.md").read_text(encoding="utf-8")
    (block,) = [b for b in re.findall(r"```json\n(.*?)```", text, flags=re.S) if "fivehand-grasp/2" in b]
    data = json.loads(block)
    jsonschema.validate(data, json_schema("grasp"))
    grasp = Grasp.from_dict(data)
    assert grasp.hand == HandParameters() and grasp.kind == "precision"
    assert set(data) == set(Grasp.from_dict(data).to_dict())  # every field a document has is shown
    path = tmp_path / "example.json"
    path.write_text(block)
    assert main(["analyze", str(path), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["force_closure"] is True and d["within_tau_max"] is True  # rounded, still a grasp

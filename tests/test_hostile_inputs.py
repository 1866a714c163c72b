"""Hostile and large input (issue 16): every file refused in bounded time and memory, or a correct result.

A seeded corpus (``tests/data/hostile/``: the reported reproductions and one
file per case of the issue) runs through ``fivehand analyze`` in both output
modes and ``fivehand synthesize``; inputs that cannot live in a repository
(devices, FIFOs, a 16 MB mesh, a 5 MB string, symbolic links) are made here.
Hypothesis then mutates grasp documents and job files. Outcomes are judged by
:mod:`hostile_check`: exit 2 with one line of at most 300 characters and no
traceback, or exit 0 with forces that satisfy the document's own equilibrium,
friction pyramids and bounds. Peak memory is bounded with ``resource``:
RLIMIT_DATA headroom in this process, and each child's own peak RSS.
"""

from __future__ import annotations

import copy
import json
import os
import resource
import tempfile
from pathlib import Path

import pytest
import yaml
from hostile_check import CORPUS, ROOT, assert_refusal, check_analysis, run_cli, run_process
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fivehand._util.input_limits import MAX_CONTACTS, MAX_DOCUMENT_BYTES, MAX_MESH_FACES, MAX_MESSAGE_CHARS, MAX_MU
from fivehand.synthesis.batch import load_job_file
from fivehand.synthesis.batch.jobfile import JobFileError

EXAMPLES = ROOT / "examples" / "grasps"
#: Corpus files that must give a result (the rest of the corpus must be refused). The planar
#: frictionless grasp once ran ~100 s of ProxQP; the QP's budget now ends it as infeasible in ms.
MUST_WORK = {"fpc_table_crash.json", "planar_fpc_qp_max_iter.json"}
#: Peak RSS allowed to one refused run of the command line [MB] (the interpreter and imports take ~200).
CHILD_RSS_MB = 800
#: Memory this process may grow by while fuzzing [bytes] (RLIMIT_DATA headroom).
FUZZ_HEADROOM = 1 << 30


def _grasp_files():
    return sorted(p.name for p in CORPUS.glob("*.json"))


def _job_files():
    return sorted(p.name for p in CORPUS.glob("*.yaml"))


def _load(path: Path):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError, RecursionError):
        return None


@pytest.fixture
def memory_headroom():
    """Cap this process's data segment at its current size + FUZZ_HEADROOM while the test runs:
    a memory blow-up becomes a MemoryError (a failure), never a machine out of memory."""
    with open("/proc/self/status") as fh:
        vmdata = next(int(line.split()[1]) * 1024 for line in fh if line.startswith("VmData:"))
    soft, hard = resource.getrlimit(resource.RLIMIT_DATA)
    resource.setrlimit(resource.RLIMIT_DATA, (vmdata + FUZZ_HEADROOM, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_DATA, (soft, hard))


# -- the corpus -----------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", _grasp_files())
def test_corpus_grasp_documents(name, memory_headroom):
    path = CORPUS / name
    doc = _load(path)
    refuse = "_refuse_" in name
    check_analysis(path, doc)
    rc, out, err, _ = run_cli(["analyze", str(path), "--json"])
    if refuse:
        line = assert_refusal(rc, out, err, "analyze")
        assert name in line  # the file is named
    elif name.startswith("grasp_ok_") or name in MUST_WORK:
        assert rc == 0, err


@pytest.mark.parametrize("name", _job_files())
def test_corpus_job_files(name, tmp_path, memory_headroom):
    out_dir = tmp_path / "out"
    rc, out, err, caught = run_cli(["synthesize", str(CORPUS / name), "--out", str(out_dir), "--quiet"])
    line = assert_refusal(rc, out, err, "synthesize")
    assert name in line and not out_dir.exists() and not caught, line


def test_the_reported_cases_give_the_reported_fixes(tmp_path):
    """The issue's own reproductions, each with the line that now replaces its failure."""
    rc, out, err, _ = run_cli(["analyze", str(CORPUS / "fpc_table_crash.json")])
    assert rc == 0 and "smallest cone margin n/a" in out  # was: TypeError in the table
    for name, field in (
        ("grasp_refuse_friction_edges_2pow63.json", "friction_edges="),  # was: wrong and confident
        ("grasp_refuse_mu_401_digits.json", "mu=<an integer of 401 digits>"),  # OverflowError
        ("grasp_refuse_mu_5000_digits.json", "mu=<an integer of 5000 digits>"),  # ValueError
        ("grasp_refuse_sphere_radius_1e300.json", "object.radius=1e+300"),  # OverflowError
        ("grasp_refuse_sphere_radius_1e-300.json", "object.radius=1e-300"),  # ZeroDivisionError
        ("grasp_refuse_deep_nesting.json", "nested deeper than 32"),  # RecursionError
        ("grasp_refuse_positions_1e306.json", "contacts[0].position[0]="),  # RuntimeWarnings
        ("grasp_refuse_key_newline.json", "contacts\\nTraceback"),  # 2 lines, a fake traceback
        ("grasp_refuse_mesh_nul_path.json", "object.path='part\\x00.stl'"),
    ):  # ValueError
        rc, out, err, _ = run_cli(["analyze", str(CORPUS / name)])
        assert field in assert_refusal(rc, out, err, "analyze"), name
    for name in ("yaml_alias_bomb_seed.yaml", "yaml_alias_bomb_mu.yaml"):  # 2 GB hang; a 312 MB line
        rc, out, err, _ = run_cli(["synthesize", str(CORPUS / name), "--out", str(tmp_path / "o"), "--quiet"])
        assert "YAML aliases expanded" in assert_refusal(rc, out, err, "synthesize")


def test_normals_of_any_finite_size_give_the_unit_normals_answer():
    """A normal is a direction: [1e300, 0, 0] and [1e-300, 0, 0] analyse exactly as [1, 0, 0] (no warning)."""
    base = json.loads(run_cli(["analyze", str(EXAMPLES / "box_tripod.json"), "--json"])[1])
    for name in ("grasp_ok_normals_1e300.json", "grasp_ok_normals_1e-300.json"):
        rc, out, err, caught = run_cli(["analyze", str(CORPUS / name), "--json"])
        assert rc == 0 and not err and not caught
        d = json.loads(out)
        assert d["total_normal_force"] == pytest.approx(base["total_normal_force"], rel=1e-12)
        assert d["force_closure"] == base["force_closure"] and d["rank"] == base["rank"]


# -- inputs made here ------------------------------------------------------------------------------------------------


def test_devices_fifos_and_directories_are_refused_without_reading(tmp_path, memory_headroom):
    """/dev/zero took 4 GB, a FIFO blocked: each now exits 2 at once (the first and last in a child of
    bounded memory and time, the others here under the memory cap)."""
    fifo = tmp_path / "grasp.fifo"
    os.mkfifo(fifo)
    rc, out, err, seconds, rss = run_process(["analyze", "/dev/zero"], timeout=60)
    assert "a character device, not a regular file" in assert_refusal(rc, out, err, "analyze")
    assert rss < CHILD_RSS_MB, rss
    for target, kind in (("/dev/urandom", "a character device"), (str(fifo), "a FIFO"), (str(tmp_path), "a directory")):
        for argv in (["analyze", target], ["view", "--q", target, "--html", str(tmp_path / "v.html")]):
            line = assert_refusal(*run_cli(argv)[:3], argv[0])
            assert f"{kind}, not a regular file" in line, line
    assert not (tmp_path / "v.html").exists()
    rc, out, err, seconds, rss = run_process(["synthesize", str(fifo), "--out", str(tmp_path / "o")], timeout=60)
    assert "a FIFO, not a regular file" in assert_refusal(rc, out, err, "synthesize")
    assert not (tmp_path / "o").exists() and rss < CHILD_RSS_MB


@pytest.mark.parametrize("name", ["yaml_alias_bomb_seed.yaml", "job_refuse_merge_key_bomb.yaml"])
def test_alias_bombs_stay_small_in_a_child(name, tmp_path):
    rc, out, err, seconds, rss = run_process(["synthesize", str(CORPUS / name), "--out", str(tmp_path / "o")])
    assert_refusal(rc, out, err, "synthesize")
    assert rss < CHILD_RSS_MB, rss


def test_size_limits_and_long_values(tmp_path):
    big = tmp_path / "big.json"
    big.write_bytes(b"{" + b" " * MAX_DOCUMENT_BYTES + b"}")
    line = assert_refusal(*run_cli(["analyze", str(big)])[:3], "analyze")
    assert f"{MAX_DOCUMENT_BYTES + 2} bytes (at most 10 MB)" in line
    doc = json.loads((EXAMPLES / "box_tripod.json").read_text())
    long = tmp_path / "long.json"
    long.write_text(json.dumps({**doc, "contact_model": "x" * 5_000_000}))
    line = assert_refusal(*run_cli(["analyze", str(long)])[:3], "analyze")
    assert "contact_model='xxx" in line and "(5000000 characters)" in line  # abbreviated, not echoed
    many = tmp_path / "many.json"
    many.write_text(json.dumps({**doc, "contacts": doc["contacts"][:1] * 10_000}))
    line = assert_refusal(*run_cli(["analyze", str(many)])[:3], "analyze")
    assert f"{MAX_CONTACTS} or fewer" in line


def _job(tmp_path: Path, spec: dict, name: str = "job.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump({"objects": [spec], "mu": 0.5, "grasps": {"count": 1, "max_attempts": 1}}))
    return path


def test_mesh_files_are_regular_files_within_the_limits(tmp_path):
    import trimesh

    os.symlink("/dev/zero", tmp_path / "zero.stl")
    os.mkfifo(tmp_path / "pipe.stl")
    trimesh.creation.icosphere(subdivisions=7, radius=0.03).export(tmp_path / "fine.stl")  # 16 MB, 327,680 faces
    trimesh.creation.box(extents=[50.0, 40.0, 60.0]).export(tmp_path / "mm.stl")
    for mesh, words in (
        ("zero.stl", "a character device"),
        ("pipe.stl", "a FIFO"),
        ("fine.stl", f"327680 triangles, more than {MAX_MESH_FACES}"),
        ("mm.stl", "set scale to the metres per file unit"),
    ):
        job = _job(tmp_path, {"type": "mesh", "path": mesh, "mass": 0.1})
        with pytest.raises(JobFileError) as info:
            load_job_file(job)
        assert words in str(info.value) and "\n" not in str(info.value), str(info.value)


def test_mesh_paths_outside_the_job_folder_are_read_as_documented(tmp_path):
    """Absolute paths, ``..`` and symbolic links are allowed (docs/jobs.md): the mesh read is the one named."""
    import trimesh

    meshes = tmp_path / "meshes"
    jobs = tmp_path / "a" / "b"
    meshes.mkdir()
    jobs.mkdir(parents=True)
    trimesh.creation.box(extents=[0.05, 0.04, 0.06]).export(meshes / "box.stl")
    os.symlink(meshes / "box.stl", jobs / "link.stl")
    for path in ("../../meshes/box.stl", str(meshes / "box.stl"), "link.stl"):
        jl = load_job_file(_job(jobs, {"type": "mesh", "path": path, "mass": 0.15}))
        spec = jl.jobs[0].object_spec
        assert spec["path"] == str((meshes / "box.stl").resolve())  # stored absolute, links followed
        from fivehand.objects import make_object

        assert make_object(spec).volume == pytest.approx(0.05 * 0.04 * 0.06, rel=1e-6)  # STL: float32


# -- fuzzing -----------------------------------------------------------------------------------------------------


def _bases() -> list[dict]:
    tripod = json.loads((EXAMPLES / "box_tripod.json").read_text())
    rectangle = json.loads((EXAMPLES / "paper_rectangle.json").read_text())
    sphere = {
        **copy.deepcopy(tripod),
        "object": {"type": "sphere", "radius": 0.03, "mass": 0.2},
        "external_wrench": None,
        "center": None,
    }
    hand = {
        "hand": {"hl": 0.19, "hb": 0.09},
        "q": {"index_pip_flex": 0.3},
        "tau_max": 1.0,
        "mu": 0.8,
        "contacts": [
            {"link": "index_tip", "position": [0.15, 0.01, -0.02], "normal": [0.0, 0.0, 1.0]},
            {"link": "thumb_tip", "position": [0.12, 0.05, -0.05], "normal": [0.0, 0.0, -1.0]},
        ],
        "external_wrench": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    }
    return [tripod, rectangle, sphere, hand]


BASES = _bases()
KEYS = sorted(
    {k for b in BASES for k in b}
    | {
        "format",
        "units",
        "frame",
        "object_pose",
        "mass",
        "gravity",
        "gamma",
        "objective",
        "metrics",
        "provenance",
        "kind",
        "order",
    }
)
CONTACT_KEYS = ("position", "normal", "force", "loaded", "mu", "gamma", "link")

_text = st.text(alphabet=st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=30)
_floats = st.floats(allow_nan=True, allow_infinity=True)
_hostile = st.one_of(
    _floats,
    st.integers(-(10**30), 10**30),
    st.integers(0, 600).map(lambda n: int("9" * max(1, n))),
    st.sampled_from([0, 1, 2, 3, 8, 64, 65, 2**63, -1, 0.5, 1e-300, 1e300, 5e-324, "pcwf", "sfc", "fpc", True]),
    _text,
    st.booleans(),
    st.none(),
    st.lists(_floats, max_size=7),
    st.lists(st.integers(-5, 5), max_size=4),
    st.recursive(
        st.integers(0, 3), lambda s: st.lists(s, max_size=3) | st.dictionaries(_text, s, max_size=2), max_leaves=8
    ),
)


@st.composite
def grasp_documents(draw) -> dict:
    doc = copy.deepcopy(draw(st.sampled_from(BASES)))
    for _ in range(draw(st.integers(1, 3))):
        what = draw(st.sampled_from(["key", "contact", "count", "scale", "drop"]))
        if what == "key":
            doc[draw(st.sampled_from(KEYS) | _text)] = draw(_hostile)
        elif what == "contact" and isinstance(doc.get("contacts"), list) and doc["contacts"]:
            c = draw(st.sampled_from(doc["contacts"]))
            if isinstance(c, dict):
                c[draw(st.sampled_from(CONTACT_KEYS))] = draw(_hostile)
        elif what == "count" and isinstance(doc.get("contacts"), list) and doc["contacts"]:
            n = draw(st.integers(0, 12))
            doc["contacts"] = [copy.deepcopy(doc["contacts"][i % len(doc["contacts"])]) for i in range(n)]
        elif what == "scale" and isinstance(doc.get("contacts"), list):
            s = draw(st.sampled_from([1e-300, 1e-12, 1e-3, 1e3, 1e9, 1e300]))
            for c in doc["contacts"]:
                if isinstance(c, dict) and isinstance(c.get("position"), list):
                    c["position"] = [x * s if isinstance(x, (int, float)) else x for x in c["position"]]
        elif doc:
            doc.pop(draw(st.sampled_from(sorted(doc, key=str))))
    return doc


@settings(
    max_examples=150,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(grasp_documents())
def test_fuzzed_grasp_documents_are_refused_in_one_line_or_analysed_correctly(doc):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "g.json"
        path.write_text(json.dumps(doc))  # NaN / Infinity as JSON's non-standard literals
        check_analysis(path, doc)


_job_keys = ("objects", "hands", "mu", "grasps", "seed", "gravity", "worst_axis", "tau_max")
BASE_JOB = {
    "objects": [{"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1}],
    "mu": 0.5,
    "grasps": {"kind": "precision", "count": 1, "max_attempts": 1},
}


@st.composite
def job_files(draw) -> dict:
    job = copy.deepcopy(BASE_JOB)
    for _ in range(draw(st.integers(1, 3))):
        what = draw(st.sampled_from(["key", "object", "hand", "grasps"]))
        if what == "key":
            job[draw(st.sampled_from(_job_keys) | _text)] = draw(_hostile)
        elif (
            what == "object"
            and isinstance(job.get("objects"), list)
            and job["objects"]
            and isinstance(job["objects"][0], dict)
        ):
            job["objects"][0][draw(st.sampled_from(["type", "radius", "mass", "density", "name", "size", "path"]))] = (
                draw(_hostile)
            )
        elif what == "hand":
            job["hands"] = [{draw(st.sampled_from(["hl", "hb", "side", "density", "radius_scale"])): draw(_hostile)}]
        elif what == "grasps":
            job["grasps"] = {draw(st.sampled_from(["kind", "count", "max_attempts"])): draw(_hostile)}
    return job


@settings(
    max_examples=80,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(job_files(), st.booleans())
def test_fuzzed_job_files_are_refused_in_one_line_or_valid(job, as_json):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / ("jobs.json" if as_json else "jobs.yaml")
        try:
            path.write_text(json.dumps(job) if as_json else yaml.safe_dump(job))
        except (ValueError, yaml.YAMLError):
            return
        try:
            jobs = load_job_file(path)
        except JobFileError as exc:
            assert "\n" not in str(exc) and "\r" not in str(exc)
            out = Path(tmp) / "out"
            rc, stdout, err, caught = run_cli(["synthesize", str(path), "--out", str(out), "--quiet"])
            assert_refusal(rc, stdout, err, "synthesize")
            assert not out.exists() and not caught
            return
        for j in jobs.jobs:  # accepted: every field within its documented range
            assert 0 <= j.mu <= MAX_MU and 1 <= j.n_grasps <= 10_000 and j.tau_max > 0
            assert j.object_spec["type"] in ("sphere", "box", "cylinder", "pyramid", "prism", "mesh")
        assert len(str(jobs.path)) < MAX_MESSAGE_CHARS * 10

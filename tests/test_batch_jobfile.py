"""Job files: expansion into jobs, and bad input stopped before any work with the field named."""

from __future__ import annotations

import json

import pytest
import trimesh
import yaml

from fivehand import HandParameters
from fivehand.cli import main
from fivehand.synthesis.batch import JobFileError, expand_jobs, load_job_file

SPHERE = {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1}
BOX = {"name": "block", "type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.15}


def write(tmp_path, data, name="jobs.yaml"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def test_expansion_is_objects_x_hands_x_mu_x_grasps(tmp_path):
    data = {
        "objects": [SPHERE, BOX],
        "hands": [{"hl": 0.19, "hb": 0.09}, {"hl": 0.17, "hb": 0.08, "side": "left"}],
        "mu": [0.5, 1.0, 0.3],
        "grasps": [{"kind": "precision", "count": 2}, {"kind": "power", "count": 1, "max_attempts": 7}],
        "seed": 3,
        "gravity": [0, -9.81, 0],
        "tau_max": 2.0,
        "worst_axis": True,
    }
    jobs = load_job_file(write(tmp_path, data))
    assert len(jobs) == 2 * 2 * 3 * 2
    assert len({j.job_id for j in jobs.jobs}) == 24
    # Objects outermost, then hands, mu, grasps.
    first = jobs.jobs[0]
    assert first.object_spec == {"type": "sphere", "radius": 0.03, "mass": 0.1}  # name stripped
    assert first.hand == HandParameters(0.19, 0.09)
    assert (first.mu, first.kind, first.n_grasps, first.max_attempts) == (0.5, "precision", 2, 200)
    assert jobs.jobs[1].kind == "power" and jobs.jobs[1].max_attempts == 7
    assert jobs.jobs[2].mu == 1.0 and jobs.jobs[6].hand.side == "left"
    assert all(j.object_spec["type"] == "box" for j in jobs.jobs[12:])
    assert all((j.seed, j.gravity, j.tau_max, j.worst_axis) == (3, (0.0, -9.81, 0.0), 2.0, True) for j in jobs.jobs)
    assert [jobs.names[j.job_id] for j in jobs.jobs] == ["ball"] * 12 + ["block"] * 12
    assert jobs.path == (tmp_path / "jobs.yaml").absolute()


def test_defaults_json_and_scalar_mu(tmp_path):
    path = write(
        tmp_path,
        json.dumps({"objects": [{"type": "cylinder", "radius": 0.02, "height": 0.1, "density": 500}], "mu": 0.7}),
        "jobs.json",
    )
    (job,) = load_job_file(path).jobs
    assert job.hand == HandParameters(0.19, 0.09)
    assert (job.mu, job.kind, job.n_grasps, job.seed, job.gravity) == (0.7, "any", 5, 0, (0.0, 0.0, -9.81))
    assert load_job_file(path).names[job.job_id] == "cylinder0"


def test_mesh_path_is_relative_to_the_job_file_and_stored_absolute(tmp_path, monkeypatch):
    (tmp_path / "meshes").mkdir()
    trimesh.creation.box(extents=(0.04, 0.05, 0.06)).export(tmp_path / "meshes" / "part.stl")
    path = write(
        tmp_path, {"objects": [{"name": "part", "type": "mesh", "path": "meshes/part.stl", "mass": 0.1}], "mu": 0.5}
    )
    monkeypatch.chdir(tmp_path / "meshes")  # the working folder does not matter
    (job,) = load_job_file(path).jobs
    assert job.object_spec["path"] == str((tmp_path / "meshes" / "part.stl").resolve())


def _open_mesh(tmp_path):
    m = trimesh.creation.box(extents=(0.04, 0.05, 0.06))
    trimesh.Trimesh(m.vertices, m.faces[:-1], process=False).export(tmp_path / "open.stl")
    return "open.stl"


def _bad_inputs(tmp_path):
    ok = {"objects": [SPHERE], "mu": 0.5}
    return {
        "unknown object type": (
            {**ok, "objects": [{"type": "cone", "radius": 0.1, "mass": 1}]},
            "objects[0] (cone0): type='cone' is invalid: allowed one of box | cylinder",
        ),
        "non-positive mass": ({**ok, "objects": [{**SPHERE, "mass": -0.1}]}, "objects[0] (ball): mass=-0.1 is invalid"),
        "zero mass": ({**ok, "objects": [BOX, {**SPHERE, "mass": 0}]}, "objects[1] (ball): mass=0 is invalid"),
        "negative mu": ({**ok, "mu": [0.5, -0.2]}, "mu[1]=-0.2 is invalid: allowed [0, 10]"),
        "no objects": ({**ok, "objects": []}, "objects=[] is invalid: allowed a list of 1 or more items"),
        "no mu": ({**ok, "mu": []}, "mu=[] is invalid: allowed a list of 1 or more items"),
        "no hands": ({**ok, "hands": []}, "hands=[] is invalid: allowed a list of 1 or more items"),
        "bad hand": ({**ok, "hands": [{"hl": 0.19, "hb": 0.2}]}, "hands[0]: hb/hl=1.052632 is invalid"),
        "unknown hand field": (
            {**ok, "hands": [{"hl": 0.19, "HB": 0.09}]},
            "hands[0].HB=0.09 is invalid: allowed one of the keys hl, hb, side, proportions, radius_scale, density",
        ),
        "bad kind": (
            {**ok, "grasps": {"kind": "pinch"}},
            "grasps.kind='pinch' is invalid: allowed one of any | precision | power",
        ),
        "bad count": ({**ok, "grasps": {"count": 0}}, "grasps.count=0 is invalid: allowed [1, 10000]"),
        "unknown key": (
            {**ok, "object": []},
            "object=[] is invalid: allowed one of the keys objects, hands, mu, grasps, seed, gravity, worst_axis, "
            "simulate, plan_check, tau_max",
        ),
        "missing mesh": (
            {**ok, "objects": [{"type": "mesh", "path": "nope.stl", "mass": 1}]},
            f"objects[0] (mesh0): object '{tmp_path / 'nope.stl'}' cannot be used: no such file",
        ),
        "open mesh": ({**ok, "objects": [{"type": "mesh", "path": _open_mesh(tmp_path), "mass": 1}]}, "watertight"),
        "duplicate name": (
            {**ok, "objects": [SPHERE, {**BOX, "name": "ball"}]},
            "objects[1] (ball).name: 'ball' is already the name of objects[0]",
        ),
        "duplicate job": ({**ok, "mu": [0.5, 0.5]}, "repeats a job of object 'ball'"),
        "not a mapping": ([SPHERE], "a job file must be a mapping"),
        "bad seed": ({**ok, "seed": -1}, "seed=-1 is invalid"),
    }


def test_bad_input_names_the_field(tmp_path):
    for label, (data, message) in _bad_inputs(tmp_path).items():
        with pytest.raises(JobFileError) as info:
            load_job_file(write(tmp_path, data))
        assert message in str(info.value), label
        assert str(info.value).startswith(str(tmp_path / "jobs.yaml")), label


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(JobFileError, match="cannot read: No such file"):
        load_job_file(tmp_path / "missing.yaml")
    with pytest.raises(JobFileError, match="not valid YAML/JSON at line 3"):
        load_job_file(write(tmp_path, "objects: [\n  {type: sphere\n"))
    with pytest.raises(JobFileError, match="must be a mapping"):
        expand_jobs(None)


@pytest.mark.parametrize(
    "label",
    ["unknown object type", "non-positive mass", "negative mu", "no objects", "bad hand", "open mesh", "missing mesh"],
)
def test_cli_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, label):
    data, message = _bad_inputs(tmp_path)[label]
    out = tmp_path / "out"
    assert main(["synthesize", str(write(tmp_path, data)), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("fivehand synthesize: error: ") and message in err
    assert not out.exists()


def test_cli_bad_options_exit_2(tmp_path, capsys):
    jobs = write(tmp_path, {"objects": [SPHERE], "mu": 0.5})
    out = tmp_path / "out"
    for extra, message in (
        (["--workers", "0"], "--workers='0' is invalid"),
        (["--workers", "two"], "--workers='two' is invalid"),
        (["--scheduler", "127.0.0.1:8786"], "scheduler='127.0.0.1:8786' is invalid"),
    ):
        assert main(["synthesize", str(jobs), "--out", str(out), *extra]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err
    assert not out.exists()

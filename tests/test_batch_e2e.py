"""``fivehand synthesize`` end to end with the real synthesiser: local processes, and a real
Dask scheduler with 2 workers on 127.0.0.1 giving the very same results."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from fivehand import Grasp
from fivehand.cli import main
from fivehand.synthesis import synthesize
from fivehand.synthesis.batch import load_job_file
from fivehand.synthesis.job import SynthesisResult

EXAMPLE = Path(__file__).parents[1] / "examples" / "jobs" / "primitives.yaml"
JOBS = {
    "objects": [
        {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1},
        {"name": "block", "type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.15},
        {"name": "crate", "type": "box", "size": [0.3, 0.3, 0.3], "mass": 0.5},
    ],  # wider than the pad gap
    "mu": [0.5, 1.0],
    "grasps": {"kind": "any", "count": 2, "max_attempts": 60},
}


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    """The job file and the folder of its run on 2 local processes."""
    root = tmp_path_factory.mktemp("synth")
    path = root / "jobs.yaml"
    path.write_text(yaml.safe_dump(JOBS))
    out = root / "local"
    assert main(["synthesize", str(path), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    return path, out


def _results(out: Path) -> dict[str, dict]:
    """Job files without their wall time."""
    results = {}
    for p in sorted((out / "jobs").glob("*.json")):
        d = json.loads(p.read_text())
        del d["seconds"]
        results[p.stem] = d
    return results


#: Contact forces and the metrics computed from them come from the force QP, whose last digits
#: vary from one process to another (up to ~1e-11 N seen between two local runs, after the
#: synthesiser rounds them to 12 decimals); everything else (q, poses, contacts, ranks) must match exactly.
QP_RTOL, QP_ATOL = 1e-9, 1e-9  # [N] for forces


def assert_same_results(a: dict[str, dict], b: dict[str, dict]) -> None:
    assert sorted(a) == sorted(b)
    for job_id in a:
        ra, rb = a[job_id], b[job_id]
        assert (ra["job"], ra["attempts"], ra["reason"]) == (rb["job"], rb["attempts"], rb["reason"])
        assert len(ra["grasps"]) == len(rb["grasps"])
        for ga, gb in zip(ra["grasps"], rb["grasps"], strict=False):
            assert (ga["kind"], ga["q"], ga["object_pose"]) == (gb["kind"], gb["q"], gb["object_pose"])
            assert [(c["link"], c["position"], c["normal"]) for c in ga["contacts"]] == [
                (c["link"], c["position"], c["normal"]) for c in gb["contacts"]
            ]
            np.testing.assert_allclose(
                [c["force"] for c in ga["contacts"]], [c["force"] for c in gb["contacts"]], rtol=QP_RTOL, atol=QP_ATOL
            )
            assert ga["metrics"].keys() == gb["metrics"].keys()
            for name, value in ga["metrics"].items():
                assert value == pytest.approx(gb["metrics"][name], rel=QP_RTOL, abs=QP_ATOL), name


def test_local_run_writes_results_pandas_opens_and_the_viewer_replays(local_run, right_hand, capsys):
    path, out = local_run
    jobs = load_job_file(path)
    results = {job_id: SynthesisResult.from_dict(d | {"seconds": 0}) for job_id, d in _results(out).items()}
    assert sorted(results) == sorted(j.job_id for j in jobs.jobs)
    table = pd.read_csv(out / "results.csv")
    assert len(table) == sum(len(r.grasps) for r in results.values())
    assert table["job_id"].isin(list(results)).all()
    for job in jobs.jobs:
        result = results[job.job_id]
        rows = table[table["job_id"] == job.job_id].sort_values("rank")
        if jobs.names[job.job_id] == "crate":
            assert result.grasps == () and "pad gap" in result.reason and rows.empty
            continue
        assert len(result.grasps) >= 1, f"no grasp of {jobs.names[job.job_id]}: {result.reason}"
        assert list(rows["rank"]) == list(range(1, len(result.grasps) + 1))
        for (_, row), grasp in zip(rows.iterrows(), result.grasps, strict=False):
            assert row["force_closure"] == 1 and row["max_gap"] <= 1e-3 and row["max_penetration"] <= 1e-3
            assert row["score"] == grasp.metrics["score"] and row["epsilon"] == grasp.metrics["epsilon"]
            replay = Grasp.load(out / row["grasp_file"])
            np.testing.assert_allclose(replay.q, grasp.q, atol=1e-12)
            assert replay.to_dict() == grasp.to_dict()  # the grasp file is the job file's grasp
        assert list(rows["score"]) == sorted(rows["score"], reverse=True)  # best first
    # A worker process gives what the function gives in this process.
    job = next(j for j in jobs.jobs if jobs.names[j.job_id] == "block")
    here = synthesize(job).to_dict()
    del here["seconds"]
    assert_same_results({job.job_id: here}, {job.job_id: _results(out)[job.job_id]})
    per_job = pd.read_csv(out / "jobs.csv")
    assert len(per_job) == len(jobs) and set(per_job["object"]) == {"ball", "block", "crate"}


def test_dask_cluster_on_localhost_gives_the_local_results(local_run):
    import distributed  # in the test extra: a missing install fails here rather than skipping
    import psutil  # a dependency of distributed

    path, local = local_run
    out = local.parent / "dask"
    me = psutil.Process()
    before = {p.pid for p in me.children(recursive=True)}
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        assert len(cluster.scheduler_info["workers"]) == 2
        assert main(["synthesize", str(path), "--out", str(out), "--scheduler", address, "--quiet"]) == 0
    assert_same_results(_results(out), _results(local))  # same grasps, same metrics
    table, local_table = pd.read_csv(out / "results.csv"), pd.read_csv(local / "results.csv")
    assert list(table.columns) == list(local_table.columns) and len(table) == len(local_table) > 0
    for name in table.columns:
        if not pd.api.types.is_numeric_dtype(table[name]):
            assert table[name].equals(local_table[name]), name
        else:
            np.testing.assert_allclose(table[name], local_table[name], rtol=QP_RTOL, atol=QP_ATOL, err_msg=name)
    grasp_files = sorted(p.name for p in (local / "grasps").glob("*.json"))
    assert grasp_files and sorted(p.name for p in (out / "grasps").glob("*.json")) == grasp_files
    # No scheduler, nanny or worker left; multiprocessing's resource tracker (one per parent
    # process, started by the cluster's spawned workers) stays until pytest exits.
    left = [
        p
        for p in me.children(recursive=True)
        if p.pid not in before and "multiprocessing.resource_tracker" not in " ".join(p.cmdline())
    ]
    _, alive = psutil.wait_procs(left, timeout=10)
    assert not alive, f"leaked processes: {[p.cmdline() for p in alive]}"


def test_example_job_file_is_valid():
    jobs = load_job_file(EXAMPLE)
    assert len(jobs) == 16 and set(jobs.names.values()) == {"ball", "block", "can", "crate"}

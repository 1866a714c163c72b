"""The batch runner's mechanics with a stand-in synthesiser (tests/batch_fakes.py):
files and tables, resume, refusing to mix runs, failed jobs, kill and Ctrl-C.

The real synthesiser runs in tests/test_batch_e2e.py.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from batch_fakes import GATE_ENV, fake_synthesize, wrong_result
from processes import group_gone

from fivehand import Grasp
from fivehand._util.atomic import OutputError
from fivehand.synthesis.batch import expand_jobs, load_job_file
from fivehand.synthesis.batch import runner as runner_mod
from fivehand.synthesis.batch.runner import MissingDependency, SchedulerError, run_jobs
from fivehand.synthesis.job import SynthesisResult

TESTS = Path(__file__).parent
#: Run the CLI with the fake synthesiser in place of the real one.
#: (fivehand.synthesis re-exports the function under the module's name, hence sys.modules.)
PRELUDE = (
    f"import sys; sys.path.insert(0, {str(TESTS)!r}); import batch_fakes, fivehand.synthesis.synthesize; "
    "sys.modules['fivehand.synthesis.synthesize'].synthesize = batch_fakes.fake_synthesize; "
    "from fivehand.cli import main; sys.exit(main(sys.argv[1:]))"
)


def job_data(n_mu=2, delay_ms=1, counts=(2, 5)):
    """Spheres x n_mu values of mu x grasp counts; the fake sleeps delay_ms per job."""
    return {
        "objects": [
            {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1},
            {"name": "big", "type": "sphere", "radius": 0.04, "mass": 0.2},
        ],
        "mu": [round(0.1 * (i + 1), 2) for i in range(n_mu)],
        "grasps": [{"kind": "precision", "count": c, "max_attempts": delay_ms} for c in counts],
    }


def snapshot(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((out / "jobs").glob("*.json"))}


def test_run_writes_job_files_grasp_files_and_tables(tmp_path, right_hand, capsys):
    jobs = expand_jobs(job_data(), tmp_path / "jobs.yaml")
    out = tmp_path / "out"
    summary = run_jobs(jobs, out, synthesize_fn=fake_synthesize, workers=2)
    assert (summary.total, summary.done, summary.skipped, summary.failed) == (8, 8, 0, {})
    expected = {j.job_id: fake_synthesize(j) for j in jobs.jobs}
    assert sorted(p.stem for p in (out / "jobs").glob("*.json")) == sorted(expected)
    n_grasps = 0
    for job_id, want in expected.items():
        got = SynthesisResult.from_dict(json.loads((out / "jobs" / f"{job_id}.json").read_text()))
        assert got.job == want.job and got.attempts == want.attempts and got.reason == want.reason
        assert [g.metrics for g in got.grasps] == [g.metrics for g in want.grasps]
        for k, g in enumerate(want.grasps, start=1):
            grasp = Grasp.load(out / "grasps" / f"{job_id}-{k}.json")  # what fivehand view replays
            np.testing.assert_array_equal(grasp.q, g.q)
            np.testing.assert_allclose([c.position for c in grasp.contacts], [c.position for c in g.contacts], atol=0)
        n_grasps += len(want.grasps)
    assert summary.grasps == n_grasps == 2 * 2 * (2 + 3)
    assert len(list((out / "grasps").glob("*.json"))) == n_grasps

    table = pd.read_csv(out / "results.csv")
    assert len(table) == n_grasps and table["job_id"].nunique() == 8
    for _, row in table.iterrows():
        want = expected[row["job_id"]].grasps[row["rank"] - 1]
        for name, value in want.metrics.items():
            assert row[name] == value, name  # exact: floats are written with repr
        assert row["object"] == jobs.names[row["job_id"]] and row["links"] == "thumb_tip;index_tip"
        assert (out / row["grasp_file"]).is_file()
    assert list(table["mu"].unique()) == [0.1, 0.2]
    per_job = pd.read_csv(out / "jobs.csv")
    assert len(per_job) == 8 and set(per_job["n_found"]) == {2, 3}
    assert (
        per_job["reason"].fillna("") == np.where(per_job["n_grasps"] == 5, "the fake makes at most 3 grasps", "")
    ).all()
    assert "synthesis: 8 of 8 jobs in " in capsys.readouterr().err  # a log gets one plain line
    assert not list(out.rglob("*.tmp"))


def test_folder_with_results_needs_resume_and_the_same_jobs(tmp_path):
    jobs = expand_jobs(job_data(), tmp_path / "jobs.yaml")
    out = tmp_path / "out"
    run_jobs(jobs, out, synthesize_fn=fake_synthesize, workers=2, progress=False)
    before = snapshot(out)
    csv_before = (out / "results.csv").read_bytes()
    with pytest.raises(OutputError, match="already holds the results of a run .8 finished jobs.: pass --resume"):
        run_jobs(jobs, out, synthesize_fn=fake_synthesize, progress=False)
    other = expand_jobs(job_data(n_mu=3), tmp_path / "other.yaml")
    with pytest.raises(OutputError, match="holds the results of another job file"):
        run_jobs(other, out, synthesize_fn=fake_synthesize, resume=True, progress=False)
    fewer = expand_jobs(job_data(n_mu=1), tmp_path / "fewer.yaml")
    with pytest.raises(OutputError, match="holds the results of another job file .4 of its jobs"):
        run_jobs(fewer, out, synthesize_fn=fake_synthesize, resume=True, progress=False)
    summary = run_jobs(jobs, out, synthesize_fn=wrong_result, resume=True, progress=False)  # nothing left to run
    assert (summary.skipped, summary.done, summary.failed, summary.grasps) == (8, 0, {}, 20)
    assert snapshot(out) == before and (out / "results.csv").read_bytes() == csv_before


def test_resume_reruns_missing_and_unloadable_results_only(tmp_path):
    jobs = expand_jobs(job_data(), tmp_path / "jobs.yaml")
    out = tmp_path / "out"
    run_jobs(jobs, out, synthesize_fn=fake_synthesize, workers=2, progress=False)
    before = snapshot(out)
    csv_before = (out / "results.csv").read_bytes()
    lost, broken, foreign = jobs.jobs[1].job_id, jobs.jobs[4].job_id, jobs.jobs[6].job_id
    (out / "jobs" / f"{lost}.json").unlink()
    (out / "grasps" / f"{lost}-1.json").unlink()
    (out / "jobs" / f"{broken}.json").write_bytes(before[f"{broken}.json"][:100])  # truncated
    other = json.loads(before[f"{lost}.json"])  # loads, but is the result of another job
    (out / "jobs" / f"{foreign}.json").write_text(json.dumps(other))
    (out / "results.csv").unlink()
    summary = run_jobs(jobs, out, synthesize_fn=fake_synthesize, workers=2, resume=True, progress=False)
    assert (summary.skipped, summary.done, summary.failed) == (5, 3, {})
    assert snapshot(out) == before
    assert (out / "results.csv").read_bytes() == csv_before
    assert (out / "grasps" / f"{lost}-1.json").is_file()


def test_failed_jobs_are_reported_and_the_others_kept(tmp_path):
    data = job_data(n_mu=2, counts=(2,))
    data["mu"] = [0.0, 0.5]  # the fake fails on mu = 0
    jobs = expand_jobs(data, tmp_path / "jobs.yaml")
    out = tmp_path / "out"
    summary = run_jobs(jobs, out, synthesize_fn=fake_synthesize, workers=2, progress=False)
    failed = {j.job_id for j in jobs.jobs if j.mu == 0}
    assert set(summary.failed) == failed and summary.done == 2
    assert all("RuntimeError: fake failure for mu = 0" == e for e in summary.failed.values())
    assert {p.stem for p in (out / "jobs").glob("*.json")} == {j.job_id for j in jobs.jobs} - failed
    assert len(pd.read_csv(out / "results.csv")) == 4
    summary = run_jobs(jobs, out, synthesize_fn=wrong_result, workers=1, resume=True, progress=False)
    assert set(summary.failed) == failed and "not the SynthesisResult of this job" in next(
        iter(summary.failed.values())
    )


def test_bad_arguments_and_missing_dask_write_nothing(tmp_path, monkeypatch):
    jobs = expand_jobs(job_data(), tmp_path / "jobs.yaml")
    out = tmp_path / "out"
    for kwargs, message in (
        ({"workers": 0}, "workers=0 is invalid"),
        ({"workers": 2, "scheduler": "tcp://127.0.0.1:1"}, "only without a scheduler"),
        ({"scheduler": "localhost"}, "scheduler='localhost' is invalid"),
    ):
        with pytest.raises(ValueError, match=message):
            run_jobs(jobs, out, synthesize_fn=fake_synthesize, **kwargs)
    with pytest.raises(ValueError, match="at least one job"):
        run_jobs([], out, synthesize_fn=fake_synthesize)
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    with pytest.raises(MissingDependency, match=r"pip install fivehand\[dask\]"):
        run_jobs(jobs, out, synthesize_fn=fake_synthesize, scheduler="tcp://127.0.0.1:1")
    assert not out.exists()


def test_unreachable_scheduler_writes_nothing(tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(runner_mod, "CONNECT_TIMEOUT", 1.0)
    jobs = expand_jobs(job_data(), tmp_path / "jobs.yaml")
    with pytest.raises(SchedulerError, match="cannot reach the Dask scheduler at 'tcp://127.0.0.1:9'"):
        run_jobs(jobs, tmp_path / "out", synthesize_fn=fake_synthesize, scheduler="tcp://127.0.0.1:9")
    assert not (tmp_path / "out").exists()


# -- kill and Ctrl-C, on a real `fivehand synthesize` process ---------------------------------------------------


def _start(tmp_path, *extra):
    """A run of 6 jobs on 2 workers in which the first job finishes and the others wait at a gate
    (batch_fakes.GATE_ENV) that stays shut: once the first result is written, the run certainly
    has jobs left, so killing or interrupting it does not race the jobs, however loaded the machine."""
    path = tmp_path / "jobs.yaml"
    path.write_text(yaml.safe_dump(job_data(n_mu=3, delay_ms=10, counts=(2,))))
    out = tmp_path / "out"
    gate = tmp_path / "gate"
    gate.mkdir()
    proc = subprocess.Popen(
        [sys.executable, "-c", PRELUDE, "synthesize", str(path), "--out", str(out), "--workers", "2", *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
        env={**os.environ, GATE_ENV: str(gate)},
    )
    deadline = time.monotonic() + 60
    while not list((out / "jobs").glob("*.json")):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.01)
    return proc, path, out


def _resume_and_check(path, out, finished_before):
    env = {k: v for k, v in os.environ.items() if k != GATE_ENV}  # no gate: every job runs
    done = subprocess.run(
        [sys.executable, "-c", PRELUDE, "synthesize", str(path), "--out", str(out), "--resume"],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    assert done.returncode == 0, done.stderr
    assert f"{len(finished_before)} finished before" in done.stderr
    jobs = load_job_file(path)
    files = sorted((out / "jobs").glob("*.json"))
    assert sorted(p.stem for p in files) == sorted(j.job_id for j in jobs.jobs)  # none lost, none twice
    for name, data in finished_before.items():
        assert (out / "jobs" / name).read_bytes() == data  # not rewritten
    table = pd.read_csv(out / "results.csv")
    assert len(table) == 2 * len(jobs) and table.groupby("job_id").size().eq(2).all()
    assert len(pd.read_csv(out / "jobs.csv")["job_id"].unique()) == len(jobs) == 6
    assert len(list((out / "grasps").glob("*.json"))) == 12 and not list(out.rglob("*.tmp"))


def test_killed_run_resumes_with_every_job_done_once(tmp_path):
    proc, path, out = _start(tmp_path)
    try:
        os.kill(proc.pid, signal.SIGKILL)  # the main process only: its workers must not outlive it
        proc.wait(timeout=10)
        assert group_gone(proc.pid), "worker processes outlived the killed run"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    finished = snapshot(out)
    assert len(finished) == 1  # the job through the gate; the others were waiting at it
    for data in finished.values():
        SynthesisResult.from_dict(json.loads(data))  # every finished result loads
    _resume_and_check(path, out, finished)


def test_ctrl_c_stops_the_workers_keeps_finished_results_and_exits_130(tmp_path):
    proc, path, out = _start(tmp_path)
    try:
        os.kill(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        assert proc.returncode == 130, err
        assert group_gone(proc.pid), "worker processes outlived the interrupted run"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    finished = snapshot(out)
    assert len(finished) == 1  # the job through the gate; the others were waiting at it
    assert f"interrupted: {len(finished)} of 6 jobs finished and kept in {out}" in err.decode()
    assert len(pd.read_csv(out / "results.csv")) == 2 * len(finished)  # the table matches the kept jobs
    _resume_and_check(path, out, finished)

"""``fivehand simulate DIR``: the hold test of every grasp of a results folder.

With a stand-in hold test (tests/batch_fakes.py, verdicts from each grasp's mu, worked out there
independently): a SIGKILL of the whole process group mid-run and ``--resume`` lose and repeat
nothing; a failing grasp is recorded and the run goes on; bad input exits 2 writing nothing.
With MuJoCo on two real synthesised grasps: the columns are those of ``hold_test`` run here on
each grasp file, ``results.csv`` is byte for byte the same on 1 process, 2 processes and a Dask
LocalCluster of 2 workers, and the rest of the table is the synthesis table unchanged.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from batch_fakes import fake_counts, fake_hold_test, fake_synthesize, passing_fake_hold_test
from processes import group_gone

from fivehand import Grasp
from fivehand._util.atomic import OutputError
from fivehand._util.input_limits import MAX_DOCUMENT_BYTES, MAX_MU
from fivehand.cli import main
from fivehand.synthesis.batch import expand_jobs
from fivehand.synthesis.batch.runner import run_jobs
from fivehand.synthesis.batch.simulate import SUMMARY_COLUMNS, run_simulations
from fivehand.synthesis.batch.store import SIM_COLUMNS, FolderInUse, ResultStore

TESTS = Path(__file__).parent
#: Run the CLI with the slow stand-in hold test in place of the real one.
PRELUDE = (
    f"import sys; sys.path.insert(0, {str(TESTS)!r}); import batch_fakes, fivehand.synthesis.batch.simulate as s; "
    "s.simulate_task = batch_fakes.slow_fake_hold_test; "
    "from fivehand.cli import main; sys.exit(main(sys.argv[1:]))"
)
MUS = (0.1, 0.3, 0.5)


def fake_folder(root: Path, mus=MUS) -> Path:
    """A results folder of the stand-in synthesiser: 2 spheres x mus x 2 grasps (open hand, q = 0)."""
    data = {
        "objects": [
            {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1},
            {"name": "big", "type": "sphere", "radius": 0.04, "mass": 0.2},
        ],
        "mu": list(mus),
        "grasps": {"kind": "precision", "count": 2, "max_attempts": 1},
    }
    out = root / "fake"
    run_jobs(expand_jobs(data, root / "jobs.yaml"), out, synthesize_fn=fake_synthesize, workers=1, progress=False)
    return out


def rows(out: Path) -> list[dict]:
    with open(out / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def sim_files(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((out / "sim").glob("*.json"))}


# -- mechanics, with the stand-in hold test --------------------------------------------------------------------


def test_a_killed_run_resumes_losing_and_repeating_nothing(tmp_path):
    out = fake_folder(tmp_path)  # 12 grasps of 0.25 s on 2 workers
    synthesis_rows = rows(out)
    proc = subprocess.Popen(
        [sys.executable, "-c", PRELUDE, "simulate", str(out), "--workers", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 60
        while not list((out / "sim").glob("*.json")):
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.01)
        os.killpg(proc.pid, signal.SIGKILL)  # the whole group: the run and its workers, mid-run
        proc.wait(timeout=10)
        assert group_gone(proc.pid)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    before = sim_files(out)
    assert 1 <= len(before) < 12
    for data in before.values():
        assert json.loads(data)["format"] == "fivehand-sim/1"  # every written result is whole
    again = subprocess.run(
        [sys.executable, "-c", PRELUDE, "simulate", str(out)], capture_output=True, text=True, timeout=120
    )
    assert again.returncode == 2 and "--resume" in again.stderr  # the tested grasps are not silently redone
    done = subprocess.run(
        [sys.executable, "-c", PRELUDE, "simulate", str(out), "--resume", "--workers", "2"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert f"12 grasps ({12 - len(before)} tested, {len(before)} tested before)" in done.stdout
    after = sim_files(out)
    assert sorted(after) == sorted(f"{r['job_id']}-{r['rank']}.json" for r in synthesis_rows)  # none lost
    assert all(after[name] == data for name, data in before.items())  # none tested twice (wall time differs)
    table = rows(out)
    assert len(table) == 12 and len({(r["job_id"], r["rank"]) for r in table}) == 12
    for row, old in zip(table, synthesis_rows, strict=False):
        assert {k: row[k] for k in old} == old  # the synthesis columns unchanged
        assert {c: int(row[c]) for c in SIM_COLUMNS} == fake_counts(float(row["mu"]))
    assert not list(out.rglob(".*.tmp"))


def test_ctrl_c_stops_the_workers_keeps_the_results_and_exits_130(tmp_path):
    out = fake_folder(tmp_path)
    proc = subprocess.Popen(
        [sys.executable, "-c", PRELUDE, "simulate", str(out), "--workers", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 60
        while not list((out / "sim").glob("*.json")):
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        assert proc.returncode == 130, err
        assert group_gone(proc.pid), "worker processes outlived the interrupted run"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    kept = sim_files(out)
    assert 1 <= len(kept) < 12
    assert f"interrupted: {len(kept)} grasps tested and kept in {out}" in err.decode()
    tested = {f"{r['job_id']}-{r['rank']}.json" for r in rows(out) if r["sim_hold_6"] != ""}
    assert tested == set(kept)  # the table was rebuilt from the results on disk


def test_a_failing_grasp_is_recorded_the_others_kept_and_resume_retries_it(tmp_path):
    out = fake_folder(tmp_path, mus=(0.1, 0.2))  # mu = 0.2 raises in the stand-in
    summary = run_simulations(out, workers=1, progress=False, test_fn=fake_hold_test)
    assert summary.total == 8 and summary.done == 4 and len(summary.failed) == 4
    assert all("fake hold-test failure" in e for e in summary.failed.values())
    table = rows(out)
    for row in table:
        if float(row["mu"]) == 0.2:
            assert all(row[c] == "" for c in SIM_COLUMNS)
            assert f"{row['job_id']}-{row['rank']}" in summary.failed
        else:
            assert {c: int(row[c]) for c in SIM_COLUMNS} == fake_counts(0.1)
    rates = {(r["object"], r["kind"]): r for r in csv.DictReader(open(out / "sim_summary.csv"))}
    assert rates[("all", "all")]["grasps"] == "8" and rates[("all", "all")]["tested"] == "4"
    summary = run_simulations(out, workers=1, resume=True, progress=False, test_fn=passing_fake_hold_test)
    assert summary.skipped == 4 and summary.done == 4 and not summary.failed
    assert all(int(r["sim_hold_6"]) == fake_counts(float(r["mu"]))["sim_hold_6"] for r in rows(out))


def test_the_hold_rates_per_object_and_kind_are_the_counts_of_the_verdicts(tmp_path):
    out = fake_folder(tmp_path)
    run_simulations(out, workers=1, progress=False, test_fn=fake_hold_test)
    with open(out / "sim_summary.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames) == SUMMARY_COLUMNS
        got = {(r["object"], r["kind"]): r for r in reader}
    assert list(got) == [
        ("ball", "precision"),
        ("big", "precision"),
        ("ball", "all"),
        ("big", "all"),
        ("all", "precision"),
        ("all", "all"),
    ]
    n = [round(10 * mu) % 7 for mu in MUS]  # 1, 3, 5 directions held; -z (gravity) in none of them
    for obj in ("ball", "big", "all"):
        r = got[(obj, "all")]
        k = 2 * (2 if obj == "all" else 1)  # grasps per mu
        assert int(r["grasps"]) == int(r["tested"]) == k * len(MUS)
        assert int(r["held_gravity"]) == 0 and float(r["gravity_rate"]) == 0.0
        assert int(r["directions_held"]) == k * sum(n)
        assert float(r["direction_rate"]) == round(k * sum(n) / (6 * k * len(MUS)), 4)
        assert int(r["held_all_6"]) == 0


# -- bad input -------------------------------------------------------------------------------------------------


def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # paths as a user types them (a message longer than 300 characters is cut)
    empty = Path("empty")
    empty.mkdir()
    assert main(["simulate", str(empty)]) == 2
    err = capsys.readouterr().err
    assert "'empty' is not a fivehand synthesize results folder (no manifest.json)" in err and err.count("\n") == 1
    assert list(empty.iterdir()) == []
    (empty / "manifest.json").write_text('{"format": "fivehand-design/1"}')
    assert main(["simulate", str(empty)]) == 2
    assert (
        "'empty' is a design study, not a fivehand synthesize results folder (its synthesis runs are in "
        "'empty/synthesis')" in capsys.readouterr().err
    )
    assert [p.name for p in empty.iterdir()] == ["manifest.json"]

    out = fake_folder(Path("."))
    table = (out / "results.csv").read_bytes()
    bad = out / "grasps" / f"{rows(out)[3]['job_id']}-2.json"
    good = bad.read_text()
    bare = json.loads(good)
    for key in ("hand", "q", "object", "object_pose"):
        del bare[key]
    too_slippery = {**json.loads(good), "mu": MAX_MU * 2}
    for text, says in (
        (json.dumps(bare), "hand='<missing>' is invalid"),
        ("{", "not valid JSON"),
        (json.dumps(too_slippery), f"mu={MAX_MU * 2!r} is invalid"),
        (None, "file too large"),
    ):  # the limits of every document apply
        if text is None:
            bad.write_text("")
            os.truncate(bad, MAX_DOCUMENT_BYTES + 1)  # sparse: nothing is written to disk
        else:
            bad.write_text(text)
        assert main(["simulate", str(out)]) == 2
        err = capsys.readouterr().err
        assert str(bad) in err and says in err and err.count("\n") == 1 and "Traceback" not in err
        assert not (out / "sim").exists() and (out / "results.csv").read_bytes() == table
    bad.write_text(good)

    grasp = out / "grasps" / bad.name
    for argv, says in (
        (["simulate", str(out), "--json"], "--json=True is invalid: allowed only with a grasp document"),
        (["simulate", str(out), "--html", "x.html"], "--html='x.html' is invalid"),
        (["simulate", str(grasp), "--workers", "2"], "--workers='2' is invalid: allowed only with a results folder"),
        (["simulate", str(grasp), "--resume"], "--resume=True is invalid"),
        (["simulate", str(out), "--workers", "0"], "--workers='0' is invalid: allowed an integer >= 1"),
        (
            ["simulate", str(out), "--workers", "2", "--scheduler", "tcp://127.0.0.1:9"],
            "workers=2 is invalid: allowed only without a scheduler",
        ),
    ):
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert says in err and err.count("\n") == 1, err
    assert not (out / "sim").exists()

    holder = ResultStore.existing(out)
    holder.lock()  # another run holds the folder
    try:
        assert main(["simulate", str(out)]) == 2
        assert f"is in use by another fivehand run (pid {os.getpid()})" in capsys.readouterr().err
        with pytest.raises(FolderInUse):
            run_simulations(out, progress=False, test_fn=fake_hold_test)
    finally:
        holder.unlock()
    assert not (out / "sim").exists()
    with pytest.raises(OutputError, match="is not a directory"):
        run_simulations(out / "results.csv", progress=False)


# -- the real hold test ----------------------------------------------------------------------------------------

JOBS = {
    "objects": [
        {"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1},
        {"name": "block", "type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.15},
    ],
    "mu": 0.8,
    "grasps": {"kind": "any", "count": 1, "max_attempts": 20},
}


@pytest.fixture(scope="module")
def synthesised(tmp_path_factory):
    root = tmp_path_factory.mktemp("simdir")
    (root / "jobs.yaml").write_text(yaml.safe_dump(JOBS))
    out = root / "synth"
    assert main(["synthesize", str(root / "jobs.yaml"), "--out", str(out), "--workers", "1", "--quiet"]) == 0
    assert len(rows(out)) == 2
    return out


def copy(folder: Path, name: str) -> Path:
    dest = folder.parent / name
    shutil.copytree(folder, dest)
    return dest


def test_the_columns_are_the_hold_tests_of_the_grasp_files_and_identical_on_1_and_2_processes(synthesised, capsys):
    from fivehand.sim import AXES, hold_test

    one, two = copy(synthesised, "one"), copy(synthesised, "two")
    assert main(["simulate", str(one), "--workers", "1", "--quiet"]) == 0
    assert main(["simulate", str(two), "--workers", "2"]) == 0
    printed = capsys.readouterr().out
    assert (one / "results.csv").read_bytes() == (two / "results.csv").read_bytes()
    assert (one / "sim_summary.csv").read_bytes() == (two / "sim_summary.csv").read_bytes()
    before, table = rows(synthesised), rows(one)
    assert [list(r)[: -len(SIM_COLUMNS)] for r in table] == [list(r) for r in before]
    assert list(table[0])[-len(SIM_COLUMNS) :] == list(SIM_COLUMNS)
    for row, old in zip(table, before, strict=False):
        assert {k: row[k] for k in old} == old
        here = hold_test(Grasp.load(one / row["grasp_file"]))  # in this process, from the grasp file
        assert int(row["sim_hold_gravity"]) == here.held_gravity and int(row["sim_hold_6"]) == here.hold_count
        for label, run in zip(AXES, here.axes, strict=False):
            assert int(row[f"sim_held_{'p' if label[0] == '+' else 'm'}{label[1]}"]) == run.held
        record = json.loads((one / "sim" / f"{row['job_id']}-{row['rank']}.json").read_text())
        assert record["grasp_file"] == row["grasp_file"]
        assert record["result"]["hold_count"] == here.hold_count
        # distances agree to the last digits only from one process to another (seen: 1.5e-19 m of
        # 3.3e-4 m, a worker against this process); results.csv holds verdicts, never distances
        assert [r["translation"] for r in record["result"]["axes"]] == pytest.approx(
            [r.translation for r in here.axes], rel=1e-9, abs=1e-12
        )
    held = sum(int(r["sim_hold_gravity"]) for r in table)
    line = next(line.split() for line in printed.splitlines() if line.split()[:2] == ["all", "all"])
    assert line[2:4] == ["2/2", f"{100 * held / 2:.0f}"]
    # synthesize's own rebuild of the tables (e.g. on --resume) keeps the hold-test columns
    store = ResultStore.existing(one)
    store.prepare()
    store.unlock()
    assert (one / "results.csv").read_bytes() == (two / "results.csv").read_bytes()


def test_a_dask_local_cluster_gives_the_same_table(synthesised):
    import distributed

    ref, out = copy(synthesised, "ref"), copy(synthesised, "dask")
    assert main(["simulate", str(ref), "--workers", "1", "--quiet"]) == 0
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        assert main(["simulate", str(out), "--scheduler", cluster.scheduler_address, "--quiet"]) == 0
    assert (out / "results.csv").read_bytes() == (ref / "results.csv").read_bytes()
    assert (out / "sim_summary.csv").read_bytes() == (ref / "sim_summary.csv").read_bytes()
    assert sorted(sim_files(out)) == sorted(sim_files(ref))

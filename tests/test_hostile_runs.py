"""Runs and files under hostile conditions (issue 16): concurrent runs, full disks, odd output targets,
bit-identical results across processes, the viewer's host.

The lock and determinism tests run real processes (concurrency and hash
seeds only show there); the stand-in synthesiser of ``batch_fakes`` keeps the
lock tests fast, the determinism test runs the real synthesiser on one small
job twice with different ``PYTHONHASHSEED`` values and compares bytes.
"""

from __future__ import annotations

import errno
import os
import resource
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from hostile_check import ROOT, assert_refusal, run_cli

from fivehand._util import atomic
from fivehand._util.atomic import OutputError, write_text_atomic
from fivehand.synthesis.batch import load_job_file
from fivehand.synthesis.batch.store import LOCK, FolderInUse, ResultStore

TESTS = Path(__file__).parent
#: The CLI with the stand-in synthesiser (it sleeps max_attempts ms per job).
PRELUDE = (
    f"import sys; sys.path.insert(0, {str(TESTS)!r}); import batch_fakes, fivehand.synthesis.synthesize; "
    "sys.modules['fivehand.synthesis.synthesize'].synthesize = batch_fakes.fake_synthesize; "
    "from fivehand.cli import main; sys.exit(main(sys.argv[1:]))"
)


def _fake_jobs(tmp_path: Path, delay_ms: int = 400, n_mu: int = 4) -> Path:
    path = tmp_path / "jobs.yaml"
    path.write_text(
        yaml.safe_dump(
            {
                "objects": [{"name": "ball", "type": "sphere", "radius": 0.03, "mass": 0.1}],
                "mu": [round(0.1 * (i + 1), 2) for i in range(n_mu)],
                "grasps": {"kind": "precision", "count": 1, "max_attempts": delay_ms},
            }
        )
    )
    return path


def _start(path: Path, out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        [
            sys.executable,
            "-c",
            PRELUDE,
            "synthesize",
            str(path),
            "--out",
            str(out),
            "--workers",
            "1",
            "--quiet",
            *extra,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


# -- one run per results folder -----------------------------------------------------------------------------------


HOLDER = (
    "import sys; from fivehand.synthesis.batch import load_job_file; "
    "from fivehand.synthesis.batch.store import ResultStore; "
    "store = ResultStore.open(sys.argv[2], load_job_file(sys.argv[1]).jobs); store.lock(); "
    "print('locked', flush=True); sys.stdin.read()"
)


def test_a_second_run_or_resume_on_a_folder_in_use_is_refused_naming_the_holder(tmp_path):
    path, out = _fake_jobs(tmp_path, delay_ms=1), tmp_path / "out"
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLDER, str(path), str(out)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "locked"
        for extra in (["--resume"], []):
            second = subprocess.run(
                [sys.executable, "-c", PRELUDE, "synthesize", str(path), "--out", str(out), "--quiet", *extra],
                capture_output=True,
                text=True,
                timeout=120,
            )
            line = assert_refusal(second.returncode, second.stdout, second.stderr, "synthesize")
            assert f"is in use by another fivehand run (pid {holder.pid})" in line, line
        assert sorted(p.name for p in out.iterdir()) == [LOCK]  # the refusals wrote nothing
    finally:
        holder.communicate("", timeout=60)  # the holder exits: the kernel releases its lock
    done = subprocess.run(
        [sys.executable, "-c", PRELUDE, "synthesize", str(path), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0 and f"({len(load_job_file(path))} run)" in done.stderr, done.stderr


def test_two_fresh_starts_into_one_folder_run_each_job_once(tmp_path):
    path, out = _fake_jobs(tmp_path), tmp_path / "out"
    a, b = _start(path, out), _start(path, out)
    (_ra, ea), (_rb, eb) = a.communicate(timeout=120), b.communicate(timeout=120)
    assert sorted([a.returncode, b.returncode]) == [0, 2], (ea, eb)
    loser = ea if a.returncode == 2 else eb
    assert "in use by another fivehand run (pid" in loser or "already holds the results" in loser, loser
    jobs = load_job_file(path)  # the winner ran every job (its --quiet leaves the summary out), the other none
    assert sorted(p.stem for p in (out / "jobs").glob("*.json")) == sorted(j.job_id for j in jobs.jobs)


def test_a_killed_run_releases_its_folder_and_resume_loses_nothing(tmp_path):
    path, out = _fake_jobs(tmp_path, delay_ms=300, n_mu=6), tmp_path / "out"
    holder = _start(path, out)
    deadline = time.monotonic() + 60
    while not list((out / "jobs").glob("*.json")):
        assert holder.poll() is None and time.monotonic() < deadline, holder.communicate()
        time.sleep(0.01)
    holder.send_signal(signal.SIGKILL)
    holder.communicate()
    kept = {p.name: p.read_bytes() for p in (out / "jobs").glob("*.json")}
    done = subprocess.run(
        [sys.executable, "-c", PRELUDE, "synthesize", str(path), "--out", str(out), "--resume", "--quiet"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    jobs = load_job_file(path)
    assert sorted(p.stem for p in (out / "jobs").glob("*.json")) == sorted(j.job_id for j in jobs.jobs)
    assert all((out / "jobs" / name).read_bytes() == data for name, data in kept.items())


def test_the_lock_in_this_process_refuses_the_command_line(tmp_path):
    path, out = _fake_jobs(tmp_path, delay_ms=1), tmp_path / "out"
    store = ResultStore.open(out, load_job_file(path).jobs)
    store.lock()
    try:
        assert (out / LOCK).read_text().strip() == str(os.getpid())
        rc, stdout, err, _ = run_cli(["synthesize", str(path), "--out", str(out), "--quiet", "--resume"])
        assert f"(pid {os.getpid()})" in assert_refusal(rc, stdout, err, "synthesize")
        with pytest.raises(FolderInUse):
            ResultStore.open(out, load_job_file(path).jobs, resume=True).lock()
    finally:
        store.unlock()
    assert sorted(p.name for p in out.iterdir()) == [LOCK]  # a refusal wrote nothing


# -- output targets and disk errors ----------------------------------------------------------------------------------


def test_o_refuses_what_is_not_a_regular_file(tmp_path):
    target = tmp_path / "kept.urdf"
    target.write_text("keep")
    os.symlink(target, tmp_path / "link.urdf")
    os.mkfifo(tmp_path / "pipe.urdf")
    (tmp_path / "dir.urdf").mkdir()
    cases = {
        "link.urdf": "is a symbolic link: not replaced (pass --force",
        "pipe.urdf": "is a FIFO, not a regular",
        "dir.urdf": "is a directory, not a regular file",
        "": "the output path is empty",
        "nope/x.urdf": "does not exist",
    }
    try:  # a device node like /dev/null, made here (root may; never touch the real ones)
        os.mknod(tmp_path / "null.urdf", 0o666 | stat.S_IFCHR, os.makedev(1, 3))
        cases["null.urdf"] = "is a character device, not a regular file: not replaced"
    except (PermissionError, OSError):
        pass
    for name, words in cases.items():
        o = str(tmp_path / name) if name else ""
        for argv in (
            ["urdf", "-o", o],
            ["analyze", str(ROOT / "examples/grasps/box_tripod.json"), "-o", o],
            ["schema", "grasp", "-o", o],
        ):
            line = assert_refusal(*run_cli(argv)[:3], argv[0])
            assert words in line, line
    assert target.read_text() == "keep" and os.path.islink(tmp_path / "link.urdf")
    assert stat.S_ISFIFO(os.lstat(tmp_path / "pipe.urdf").st_mode)
    if "null.urdf" in cases:
        assert stat.S_ISCHR(os.lstat(tmp_path / "null.urdf").st_mode)
    rc, out, err, _ = run_cli(["urdf", "-o", str(tmp_path / "link.urdf"), "--force"])
    assert rc == 0 and not os.path.islink(tmp_path / "link.urdf") and target.read_text() == "keep"
    assert (tmp_path / "link.urdf").read_text().startswith("<?xml")  # the link itself was replaced


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EACCES, errno.EROFS, errno.EDQUOT])
def test_a_failed_write_is_one_line_and_leaves_nothing(tmp_path, monkeypatch, code):
    target = tmp_path / "hand.urdf"
    target.write_text("old")
    real = os.fdopen

    class Full:
        def __init__(self, fd, mode):
            self.fh = real(fd, mode)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

        def write(self, data):
            raise OSError(code, os.strerror(code))

    monkeypatch.setattr(atomic.os, "fdopen", Full)
    rc, out, err, _ = run_cli(["urdf", "-o", str(target)])
    line = assert_refusal(rc, out, err, "urdf")
    assert os.strerror(code) in line and "(nothing written)" in line
    assert target.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["hand.urdf"]


def test_a_real_file_size_limit_is_one_line_and_leaves_nothing(tmp_path):
    """The kernel refuses the write (RLIMIT_FSIZE, EFBIG): the same path as a full disk, for real."""

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))

    out = tmp_path / "hand.urdf"
    p = subprocess.run(
        [sys.executable, "-m", "fivehand", "urdf", "-o", str(out)],
        capture_output=True,
        text=True,
        preexec_fn=limit,
        timeout=120,
    )
    assert "File too large (nothing written)" in assert_refusal(p.returncode, p.stdout, p.stderr, "urdf")
    assert list(tmp_path.iterdir()) == []


def test_atomic_writes_refuse_special_targets_in_code(tmp_path):
    os.mkfifo(tmp_path / "f")
    with pytest.raises(OutputError, match="a FIFO"):
        write_text_atomic(tmp_path / "f", "x")
    with pytest.raises(OutputError, match="NUL"):
        write_text_atomic(str(tmp_path / "a\0b"), "x")


# -- determinism -------------------------------------------------------------------------------------------------


def test_results_csv_is_byte_identical_across_processes_and_hash_seeds(tmp_path):
    job = tmp_path / "jobs.yaml"
    job.write_text(
        yaml.safe_dump(
            {
                "objects": [{"name": "can", "type": "cylinder", "radius": 0.025, "height": 0.1, "mass": 0.2}],
                "hands": [{"hl": 0.17, "hb": 0.08}],
                "mu": 0.5,
                "grasps": {"kind": "any", "count": 3, "max_attempts": 150},
            }
        )
    )
    csvs = []
    for seed in ("1", "4"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        out = tmp_path / f"out{seed}"
        p = subprocess.run(
            [sys.executable, "-m", "fivehand", "synthesize", str(job), "--out", str(out), "--quiet", "--workers", "1"],
            capture_output=True,
            text=True,
            env=env,
            timeout=600,
        )
        assert p.returncode == 0, p.stderr
        csvs.append((out / "results.csv").read_bytes())
    assert csvs[0] == csvs[1]
    assert csvs[0].count(b"\n") == 4  # three grasps were found


def test_one_qp_solved_under_many_heap_layouts_gives_the_same_bits():
    """The root cause: ProxSuite's SIMD sums follow where its buffers land. Solving one grasp-force QP
    while the heap keeps changing gave two different answers in 40 solves before the KKT polish."""
    from fivehand.grasp import Contact, build_grasp_force_qp, solve_grasp_force_qp

    rng = np.random.default_rng(3)
    contacts = [
        Contact([0.03, 0.0, 0.0], [-1, 0, 0], 0.5),
        Contact([-0.03, 0.01, 0.0], [1, 0, 0], 0.5),
        Contact([-0.03, -0.01, 0.005], [1, 0, 0], 0.5),
        Contact([0.0, 0.0, -0.02], [0, 0, 1], 0.5),
    ]
    qp = build_grasp_force_qp(contacts, np.array([0.1, 0.2, -1.962, 0.0, 0.0, 0.0]), objective="normal")
    answers, junk = set(), []
    for _ in range(40):
        junk.append(np.empty(int(rng.integers(1, 300))))  # moves every later allocation
        answers.add(solve_grasp_force_qp(qp, repeatable=True).x.tobytes())
    assert len(answers) == 1


# -- viewer ------------------------------------------------------------------------------------------------------


def test_view_warns_off_loopback_and_names_a_bad_host(tmp_path, monkeypatch):
    import fivehand.viewer as viewer

    served = []
    monkeypatch.setattr(viewer, "serve", lambda window, host, port: served.append(host))
    rc, out, err, _ = run_cli(["view", "--host", "0.0.0.0"])
    assert rc == 0 and served == ["0.0.0.0"]
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(
        "fivehand view: warning: serving on 0.0.0.0 without authentication"
    ), err
    rc, out, err, _ = run_cli(["view"])
    assert rc == 0 and not err and served[-1] == "127.0.0.1"  # loopback: no warning, the default
    for host, words in (
        ("no-such-host.invalid", "is not a known host"),
        ("192.0.2.1", "is not an address of this machine"),
        ("a b", "is not a host"),
    ):
        line = assert_refusal(*run_cli(["view", "--host", host])[:3], "view")
        assert words in line and "available port" not in line, line
    assert len(served) == 2

"""Re-run issue 16's table: hostile and large input, concurrent runs, full disks, odd output targets.

    python bench/hostile_table.py [--quick] [--json OUT]

Every hand-written case runs ``fivehand`` as a process (``python -m fivehand``)
with a 60 s timeout, and records its exit code, stderr, wall time and its own
peak RSS (``os.wait4``). The generated cases (thousands of documents) run in
one worker process per area that calls ``fivehand.cli.main`` in-process, each
run timed, under an RLIMIT_DATA cap of 3 GB (a blow-up is then a MemoryError,
counted as "memory"). A run is:

* clean: exit 2 with one line of at most 300 characters naming the problem and
  no traceback (nothing written where it should not be), or exit 0 with a
  correct result (``analyze --json``: the forces checked against the
  document's own equilibrium, friction pyramids and bounds;
  ``synthesize``: the folder complete);
* a traceback (any other exit code, or "Traceback" starting a line), a hang
  (> 60 s), a memory blow-up (> 1 GB peak RSS, or MemoryError), wrong (exit
  0 with a result that fails its check, or a device replaced), unclear (exit
  2 with more than one line or more than 300 characters), or a duplicate job
  run (two runs into one folder ran one job twice).

Mounts a 64 KB tmpfs for the full-disk and read-only cases when it may
(root); otherwise those cases use RLIMIT_FSIZE (EFBIG) instead.
"""

from __future__ import annotations

import argparse
import collections
import copy
import json
import os
import random
import resource
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "data" / "hostile"
sys.path.insert(0, str(ROOT / "tests"))

TIMEOUT = 60.0
RSS_LIMIT_MB = 1024.0
MAX_LINE = 300
PRELUDE = (
    f"import sys; sys.path.insert(0, {str(ROOT / 'tests')!r}); import batch_fakes, "
    "fivehand.synthesis.synthesize; sys.modules['fivehand.synthesis.synthesize'].synthesize = "
    "batch_fakes.fake_synthesize; from fivehand.cli import main; sys.exit(main(sys.argv[1:]))"
)


# -- running ------------------------------------------------------------------------------------------------------


def run(argv: list[str], *, prelude: str | None = None, env=None, preexec=None, timeout=TIMEOUT) -> dict:
    """One CLI process: rc, stdout, stderr, seconds, peak RSS [MB], or rc None on a hang."""
    cmd = [sys.executable, "-c", prelude, *argv] if prelude else [sys.executable, "-m", "fivehand", *argv]
    t0 = time.perf_counter()
    with tempfile.TemporaryFile("w+") as fo, tempfile.TemporaryFile("w+") as fe:
        p = subprocess.Popen(
            cmd, stdout=fo, stderr=fe, stdin=subprocess.DEVNULL, env=env, preexec_fn=preexec, start_new_session=True
        )
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() - t0 > timeout:
                os.killpg(p.pid, signal.SIGKILL)
                _, status, usage = os.wait4(p.pid, 0)
                fo.seek(0), fe.seek(0)
                return {
                    "rc": None,
                    "out": fo.read()[-2000:],
                    "err": fe.read()[-2000:],
                    "s": timeout,
                    "rss": usage.ru_maxrss / 1024,
                }
            time.sleep(0.01)
        p.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0), fe.seek(0)
        return {
            "rc": p.returncode,
            "out": fo.read(),
            "err": fe.read(),
            "s": time.perf_counter() - t0,
            "rss": usage.ru_maxrss / 1024,
        }


def verdict(r: dict, ok=None) -> str:
    """clean | traceback | hang | memory | unclear | wrong (see the module doc)."""
    if r["rc"] is None:
        return "hang"
    if r["rss"] > RSS_LIMIT_MB or "MemoryError" in r["err"]:
        return "memory"
    lines = r["err"].splitlines()
    if any(line.startswith("Traceback") for line in lines) or r["rc"] not in (0, 2):
        return "traceback"
    if r["rc"] == 2:
        errs = [line for line in lines if ": error: " in line]
        return "clean" if len(lines) == 1 and len(errs) == 1 and len(lines[0]) <= MAX_LINE else "unclear"
    if ok is not None and not ok(r):
        return "wrong"
    return "clean"


# -- generated documents (in a worker process) --------------------------------------------------------------------


WORKER = r"""
import json, resource, sys, time, traceback
sys.path.insert(0, sys.argv[1])
resource.setrlimit(resource.RLIMIT_DATA, (3 << 30, resource.RLIM_INFINITY))
from hostile_check import run_cli, check_forces
for line in sys.stdin:
    job = json.loads(line)
    t0 = time.perf_counter()
    try:
        rc, out, err, caught = run_cli(job["argv"])
    except MemoryError:
        rc, out, err, caught = -1, "", "MemoryError", []
    except BaseException as exc:
        rc, out, err, caught = -1, "", "Traceback\n" + "".join(traceback.format_exception(exc))[-1500:], []
    rec = {"rc": rc, "err": err[-1500:], "s": time.perf_counter() - t0, "rss": 0.0, "warnings": len(caught)}
    doc = job.get("doc")
    if rc == 0 and doc is not None and job.get("check"):
        try:
            res = json.loads(out)
            if res["status"] == "solved" and "object" not in doc and "hand" not in doc:
                check_forces(doc, res)
            rec["ok"] = True
        except AssertionError as exc:
            rec["ok"] = False
            rec["err"] = "check failed: " + str(exc)[:300]
    print(json.dumps(rec), flush=True)
"""


def run_worker(jobs: list[dict]) -> list[dict]:
    p = subprocess.Popen(
        [sys.executable, "-c", WORKER, str(ROOT / "tests")],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    out = []
    for job in jobs:
        p.stdin.write(json.dumps(job) + "\n")
        p.stdin.flush()
        line = p.stdout.readline()
        if not line:  # the worker died (a crash the worker could not report)
            out.append({"rc": -9, "err": "Traceback: worker died", "s": 0.0, "rss": 0.0})
            p = subprocess.Popen(
                [sys.executable, "-c", WORKER, str(ROOT / "tests")],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
            continue
        out.append(json.loads(line))
    p.stdin.close()
    p.wait()
    worker_rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    for r in out:
        r["rss"] = 0.0 if r.get("err") != "MemoryError" else RSS_LIMIT_MB + 1
    return out, worker_rss


def generated_grasps(n: int, seed: int, valid_only: bool) -> list[dict]:
    """Mutations of the example grasps (the tests' hypothesis strategy, drawn with a seeded RNG)."""
    import test_hostile_inputs as T
    from hypothesis import strategies as st  # noqa: F401  (the strategy module needs it)

    rng = random.Random(seed)
    docs = []
    base = [b for b in T.BASES]
    hostile = [
        0,
        1,
        3,
        8,
        64,
        65,
        1000,
        10**9,
        10**20,
        2**63,
        -1,
        0.5,
        1e-300,
        1e300,
        5e-324,
        float("nan"),
        float("inf"),
        "pcwf",
        "sfc",
        "fpc",
        "",
        "\x1b[2J\nTraceback",
        True,
        None,
        [],
        [0.0] * 7,
        {"a": [1]},
        int("9" * 450),
        [[[[1]]]],
    ]
    for _ in range(n):
        doc = copy.deepcopy(rng.choice(base))
        if valid_only:
            m = rng.randint(2, 12)
            doc = {
                "mu": round(rng.uniform(0.1, 1.5), 3),
                "contact_model": rng.choice(["fpc", "pcwf", "sfc"]),
                "friction_edges": rng.randint(3, 16),
                "center": [0.0, 0.0, 0.0],
                "external_wrench": [rng.uniform(-2, 2) for _ in range(6)],
                "contacts": [
                    {
                        "position": [rng.uniform(-0.05, 0.05) for _ in range(3)],
                        "normal": [rng.uniform(-1, 1) for _ in range(3)],
                    }
                    for _ in range(m)
                ],
                "min_normal_force": rng.choice([0.0, 0.1]),
                "max_normal_force": rng.choice([None, 50.0]),
            }
            if doc["contact_model"] == "sfc":
                doc["gamma"] = 0.01
        else:
            for _ in range(rng.randint(1, 3)):
                what = rng.random()
                if what < 0.4:
                    doc[rng.choice(T.KEYS + ["junk", "contacts\n"])] = rng.choice(hostile)
                elif what < 0.7 and isinstance(doc.get("contacts"), list) and doc["contacts"]:
                    c = rng.choice(doc["contacts"])
                    if isinstance(c, dict):
                        c[rng.choice(T.CONTACT_KEYS)] = rng.choice(hostile)
                elif what < 0.85 and isinstance(doc.get("contacts"), list) and doc["contacts"]:
                    k = rng.randint(0, 12)
                    doc["contacts"] = [copy.deepcopy(doc["contacts"][i % len(doc["contacts"])]) for i in range(k)]
                else:
                    s = rng.choice([1e-300, 1e-12, 1e3, 1e9, 1e300])
                    for c in doc["contacts"] if isinstance(doc.get("contacts"), list) else []:
                        if isinstance(c, dict) and isinstance(c.get("position"), list):
                            c["position"] = [x * s if isinstance(x, (int, float)) else x for x in c["position"]]
        docs.append(doc)
    return docs


def area_generated(tmp: Path, n: int, seed: int, mode: list[str], valid_only: bool):
    docs = generated_grasps(n, seed, valid_only)
    jobs = []
    for i, doc in enumerate(docs):
        path = tmp / f"gen{seed}_{i}.json"
        path.write_text(json.dumps(doc))
        jobs.append({"argv": ["analyze", str(path), *mode], "doc": doc, "check": "--json" in mode})
    results, rss = run_worker(jobs)
    verdicts = []
    for r in results:
        v = verdict({**r, "out": ""}, ok=(lambda r: r.get("ok", True)))
        verdicts.append("unclear" if v == "clean" and r.get("warnings") else v)  # a warning on stderr
    return verdicts, rss


# -- hand-written cases (processes) --------------------------------------------------------------------------------


def hand_written_grasps(tmp: Path) -> list[list[str]]:
    fifo = tmp / "g.fifo"
    os.mkfifo(fifo)
    big = tmp / "big.json"
    big.write_bytes(b"{" + b" " * (12 << 20) + b"}")
    tripod = json.loads((ROOT / "examples/grasps/box_tripod.json").read_text())
    long = tmp / "long.json"
    long.write_text(json.dumps({**tripod, "contact_model": "x" * 9_000_000}))
    dup = tmp / "dup.json"
    dup.write_text(json.dumps({**tripod, "contacts": tripod["contacts"][:1] * 10_000}))
    cases = [["analyze", str(p)] for p in sorted(CORPUS.glob("*.json"))]
    cases += [["analyze", str(p), "--json"] for p in sorted(CORPUS.glob("*.json"))]
    for target in (
        "/dev/zero",
        "/dev/urandom",
        str(fifo),
        str(tmp),
        str(big),
        str(long),
        str(dup),
        str(tmp / "missing.json"),
    ):
        cases += [["analyze", target], ["analyze", target, "--json"]]
    cases += [
        ["view", "--q", "/dev/zero", "--html", str(tmp / "v.html")],
        ["view", "--grasp", str(fifo), "--html", str(tmp / "v.html")],
    ]
    return cases


def hand_written_jobs(tmp: Path) -> list[list[str]]:
    import trimesh

    fifo = tmp / "j.fifo"
    os.mkfifo(fifo)
    os.symlink("/dev/zero", tmp / "zero.stl")
    trimesh.creation.icosphere(subdivisions=7, radius=0.03).export(tmp / "fine.stl")
    trimesh.creation.icosphere(subdivisions=6, radius=0.03).export(tmp / "ok81920.stl")
    cases = [["synthesize", str(p), "--out", str(tmp / f"o_{p.stem}")] for p in sorted(CORPUS.glob("*.yaml"))]
    for target in ("/dev/zero", "/dev/urandom", str(fifo), str(tmp)):
        cases.append(["synthesize", target, "--out", str(tmp / "o_dev")])
    for mesh in ("zero.stl", "fine.stl", "ok81920.stl", "../nope.stl"):
        job = tmp / f"job_{mesh.replace('/', '_')}.yaml"
        job.write_text(
            f"objects:\n  - {{type: mesh, path: {mesh}, mass: 0.1}}\nmu: 0.5\n"
            "grasps: {kind: precision, count: 1, max_attempts: 3}\n"
        )
        cases.append(["synthesize", str(job), "--out", str(tmp / f"o_{job.stem}"), "--quiet", "--workers", "1"])
    return cases


def bad_hand_values() -> list[list[str]]:
    cases = []
    for hl in ("nan", "inf", "-0.19", "1e400", "", "0x10", "1" + "0" * 400, "0.19\n", "1e-300", "abc"):
        cases += [["info", "--hl", hl], ["urdf", "--hl", hl]]
    for host in ("0.0.0.0x", "no-such-host.invalid", "192.0.2.1", "", "a b", "::g"):
        cases.append(["view", "--host", host])
    cases += [["view", "--port", "70000"], ["view", "--port", "0"]]
    return cases


def output_targets(tmp: Path) -> list[tuple[list[str], callable]]:
    d = tmp / "targets"
    d.mkdir()
    (d / "keep.txt").write_text("keep")
    os.symlink(d / "keep.txt", d / "link.urdf")
    os.mkfifo(d / "pipe.urdf")
    (d / "dir.urdf").mkdir()
    device = None
    try:
        os.mknod(d / "null.urdf", 0o666 | stat.S_IFCHR, os.makedev(1, 3))
        device = d / "null.urdf"
    except OSError:
        pass

    def intact(r):
        return (
            (d / "keep.txt").read_text() == "keep"
            and os.path.islink(d / "link.urdf")
            and stat.S_ISFIFO(os.lstat(d / "pipe.urdf").st_mode)
            and (device is None or stat.S_ISCHR(os.lstat(device).st_mode))
        )

    grasp = str(ROOT / "examples/grasps/box_tripod.json")
    cases = []
    for o in ("link.urdf", "pipe.urdf", "dir.urdf", "null.urdf", "", "nope/x.urdf"):
        target = str(d / o) if o else ""
        cases += [(["urdf", "-o", target], intact), (["analyze", grasp, "-o", target], intact)]
    cases.append((["view", "--html", str(d / "dir.urdf")], intact))
    cases.append((["view", "--html", str(d / "link.urdf")], intact))
    cases.append((["schema", "job", "-o", str(d / "pipe.urdf")], intact))
    return cases


# -- runs and disks ------------------------------------------------------------------------------------------------


def fake_job(tmp: Path, name: str, delay_ms: int, n_mu: int) -> Path:
    path = tmp / name
    mus = ", ".join(f"{0.1 * (i + 1):.2f}" for i in range(n_mu))
    path.write_text(
        f"objects:\n  - {{name: ball, type: sphere, radius: 0.03, mass: 0.1}}\nmu: [{mus}]\n"
        f"grasps: {{kind: precision, count: 1, max_attempts: {delay_ms}}}\n"
    )
    return path


def kill_and_resume(tmp: Path, trials: int) -> tuple[int, int, int]:
    """(trials, kills, trials that lost or duplicated a job)."""
    bad = kills = 0
    for t in range(trials):
        job, out = fake_job(tmp, f"kill{t}.yaml", 150, 8), tmp / f"kill{t}"
        for attempt in range(2):
            p = subprocess.Popen(
                [
                    sys.executable,
                    "-c",
                    PRELUDE,
                    "synthesize",
                    str(job),
                    "--out",
                    str(out),
                    "--workers",
                    "2",
                    "--quiet",
                    *(["--resume"] if attempt else []),
                ],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
            deadline = time.monotonic() + 60
            while len(list((out / "jobs").glob("*.json"))) < 2 + 2 * attempt and time.monotonic() < deadline:
                time.sleep(0.01)
            time.sleep(random.Random(t).uniform(0, 0.3))
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            kills += 1
        done = subprocess.run(
            [sys.executable, "-c", PRELUDE, "synthesize", str(job), "--out", str(out), "--resume", "--quiet"],
            capture_output=True,
            text=True,
            timeout=120,
        )
        files = sorted(p.stem for p in (out / "jobs").glob("*.json"))
        rows = (out / "results.csv").read_text().count("\n") - 1 if (out / "results.csv").exists() else -1
        if done.returncode != 0 or len(files) != 8 or rows != 8:
            bad += 1
    return trials, kills, bad


def concurrent(tmp: Path, trials: int) -> tuple[int, int, int]:
    """(trials, clean, trials in which a job ran twice): two fresh starts, or a run and a --resume, at once."""
    dup = clean = 0
    for t in range(trials):
        job, out = fake_job(tmp, f"conc{t}.yaml", 200, 6), tmp / f"conc{t}"
        second = ["--resume"] if t % 2 else []
        a = subprocess.Popen(
            [sys.executable, "-c", PRELUDE, "synthesize", str(job), "--out", str(out), "--workers", "1", "--quiet"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        if t % 2:
            time.sleep(3.0)  # the run has started: resume into it
        b = subprocess.Popen(
            [
                sys.executable,
                "-c",
                PRELUDE,
                "synthesize",
                str(job),
                "--out",
                str(out),
                "--workers",
                "1",
                "--quiet",
                *second,
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        (oa, ea), (ob, eb) = a.communicate(timeout=300), b.communicate(timeout=300)
        ran = 0
        for o in (oa, ob):
            for word in o.split("(")[1:]:
                if " run" in word.split(")")[0]:
                    ran += int(word.split(" run")[0].split()[-1])
        if ran > 6:
            dup += 1
        elif sorted([a.returncode, b.returncode]) in ([0, 2], [0, 0]) and all(
            len(e.splitlines()) <= 1 for e in (ea, eb)
        ):
            clean += 1
    return trials, clean, dup


def disks(tmp: Path) -> list[dict]:
    """Full disk, read-only folder, out dir that is a file: (name, result) of each."""
    out = []
    small = tmp / "small"
    small.mkdir()
    mounted = (
        subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(small)], capture_output=True).returncode
        == 0
    )
    try:
        if mounted:
            (small / "fill").write_bytes(b"\0" * (60 << 10))
            out.append(("urdf -o on a full disk", run(["urdf", "-o", str(small / "h.urdf")])))
            job = fake_job(tmp, "disk.yaml", 1, 2)
            out.append(
                (
                    "synthesize --out on a full disk",
                    run(["synthesize", str(job), "--out", str(small / "o")], prelude=PRELUDE),
                )
            )
            out.append(("schema -o on a full disk", run(["schema", "grasp", "-o", str(small / "s.json")])))
            subprocess.run(["mount", "-o", "remount,ro", str(small)], check=False)
            out.append(("urdf -o on a read-only folder", run(["urdf", "-o", str(small / "h2.urdf")])))
        else:

            def fsize():
                signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
                resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))

            out.append(("urdf -o over RLIMIT_FSIZE", run(["urdf", "-o", str(tmp / "h.urdf")], preexec=fsize)))
    finally:
        if mounted:
            subprocess.run(["umount", str(small)], check=False)
    (tmp / "afile").write_text("x")
    job = fake_job(tmp, "disk2.yaml", 1, 2)
    out.append(("synthesize --out FILE", run(["synthesize", str(job), "--out", str(tmp / "afile")], prelude=PRELUDE)))
    out.append(("workspace --out FILE", run(["workspace", "--out", str(tmp / "afile"), "--grid", "2"])))
    out.append(("paper --out FILE", run(["paper", "--out", str(tmp / "afile")])))
    return out


# -- the table -----------------------------------------------------------------------------------------------------


def summarise(name: str, verdicts: list[str]) -> dict:
    c = collections.Counter(verdicts)
    return {
        "area": name,
        "tried": len(verdicts),
        **{k: c.get(k, 0) for k in ("clean", "traceback", "hang", "memory", "wrong", "unclear")},
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer generated documents and trials")
    ap.add_argument("--json", default=None, help="also write the rows and every non-clean case here")
    args = ap.parse_args(argv)
    n_gen, trials = (200, 3) if args.quick else (1500, 10)
    rows, bad = [], []
    tmp = Path(tempfile.mkdtemp(prefix="hostile-"))
    try:
        for name, mode, valid, seed in (
            ("analyze --json, generated", ["--json"], False, 1),
            ("analyze table, fuzzed valid grasps", [], True, 2),
            ("analyze --json, fuzzed valid grasps", ["--json"], True, 3),
            ("analyze table, generated", [], False, 4),
        ):
            verdicts, _ = area_generated(tmp, n_gen, seed, mode, valid)
            rows.append(summarise(name, verdicts))
        for name, cases in (
            ("analyze / view, hand-written", hand_written_grasps(tmp)),
            ("synthesize job files", hand_written_jobs(tmp)),
            ("bad HL/HB values, viewer", bad_hand_values()),
        ):
            vs = []
            for argv in cases:
                r = run(argv)
                vs.append(verdict(r))
                if vs[-1] != "clean":
                    bad.append(
                        {
                            "area": name,
                            "argv": argv,
                            "verdict": vs[-1],
                            **{k: r[k] for k in ("rc", "s", "rss")},
                            "err": r["err"][-600:],
                        }
                    )
            rows.append(summarise(name, vs))
        vs = []
        for argv, ok in output_targets(tmp):
            r = run(argv)
            vs.append(verdict(r, ok=ok) if r["rc"] == 2 and not ok(r) else verdict(r))
            if r["rc"] == 2 and not ok(r):
                vs[-1] = "wrong"
            if vs[-1] != "clean":
                bad.append({"area": "-o / --html targets", "argv": argv, "verdict": vs[-1], "err": r["err"][-600:]})
        rows.append(summarise("-o / --html targets", vs))
        vs = []
        for name, r in disks(tmp):
            vs.append(verdict(r))
            if vs[-1] != "clean":
                bad.append({"area": "disks", "case": name, "verdict": vs[-1], "err": r["err"][-600:]})
        rows.append(summarise("read-only or full disk, out dir is a file", vs))
        t, kills, lost = kill_and_resume(tmp, max(2, trials // 2))
        rows.append(
            {
                "area": f"SIGKILL + --resume ({kills} kills)",
                "tried": t,
                "clean": t - lost,
                "traceback": 0,
                "hang": 0,
                "memory": 0,
                "wrong": lost,
                "unclear": 0,
            }
        )
        t, clean, dup = concurrent(tmp, trials)
        rows.append(
            {
                "area": "concurrent runs into one folder",
                "tried": t,
                "clean": clean,
                "traceback": 0,
                "hang": 0,
                "memory": 0,
                "wrong": 0,
                "unclear": t - clean - dup,
                "duplicate job runs": dup,
            }
        )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    cols = ("tried", "clean", "traceback", "hang", "memory", "wrong", "unclear")
    print("| area | " + " | ".join(cols) + " | duplicate job runs |")
    print("|---|" + "---|" * (len(cols) + 1))
    for r in rows:
        print(f"| {r['area']} | " + " | ".join(str(r[c]) for c in cols) + f" | {r.get('duplicate job runs', '')} |")
    total = {c: sum(r[c] for r in rows) for c in cols}
    print(
        "| **total** | "
        + " | ".join(str(total[c]) for c in cols)
        + f" | {sum(r.get('duplicate job runs', 0) for r in rows)} |"
    )
    for b in bad[:40]:
        print(json.dumps(b)[:700], file=sys.stderr)
    if args.json:
        Path(args.json).write_text(json.dumps({"rows": rows, "not_clean": bad}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

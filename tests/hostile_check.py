"""Helpers of the hostile-input tests: run the CLI in-process or as a process, judge the outcome.

"Clean" (issue 16) is one of two outcomes: exit 2 with one line naming the
problem (no traceback, at most 300 characters, nothing written), or exit 0 with
a result that is correct. :func:`check_forces` judges a solved ``analyze
--json`` result against the document itself (equilibrium, friction pyramids,
normal-force bounds, the total), not against fivehand's own residuals.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from fivehand._util.input_limits import MAX_HINT_CHARS, MAX_MESSAGE_CHARS
from fivehand.cli import main

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "data" / "hostile"


def run_cli(argv: list[str]) -> tuple[int, str, str, list]:
    """``fivehand ARGV`` in this process: (exit code, stdout, stderr, warnings raised)."""
    out, err = io.StringIO(), io.StringIO()
    with (
        warnings.catch_warnings(record=True) as caught,
        contextlib.redirect_stdout(out),
        contextlib.redirect_stderr(err),
    ):
        warnings.simplefilter("always")
        try:
            rc = main(argv)
        except SystemExit as exc:  # argparse
            rc = exc.code if isinstance(exc.code, int) else 1
    ours = [w for w in caught if not issubclass(w.category, DeprecationWarning)]
    return rc, out.getvalue(), err.getvalue(), ours


def assert_refusal(rc: int, out: str, err: str, command: str) -> str:
    """Exit 2, nothing on stdout, one line on stderr, no traceback: at most 300 characters before
    fivehand's advice (a final parenthesis), and the advice bounded too."""
    assert rc == 2, (rc, err[-500:])
    lines = err.splitlines()
    assert len(lines) == 1, err[:2000]
    line = lines[0]
    assert len(line) <= MAX_MESSAGE_CHARS + MAX_HINT_CHARS + 3, line
    assert line.startswith(f"fivehand {command}: error: "), line
    assert not out, out[:500]
    assert all(ord(c) >= 32 for c in line), repr(line)
    return line


def run_process(argv: list[str], timeout: float = 120.0, env: dict | None = None, cwd=None):
    """``fivehand ARGV`` as a process: (exit code, stdout, stderr, seconds, the child's own peak RSS [MB]
    from ``os.wait4``'s rusage)."""
    t0 = time.perf_counter()
    with tempfile.TemporaryFile("w+") as fo, tempfile.TemporaryFile("w+") as fe:
        p = subprocess.Popen(
            [sys.executable, "-m", "fivehand", *argv], stdout=fo, stderr=fe, stdin=subprocess.DEVNULL, env=env, cwd=cwd
        )
        deadline = t0 + timeout
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                p.kill()
                os.wait4(p.pid, 0)
                raise AssertionError(f"fivehand {' '.join(argv)} did not finish in {timeout} s")
            time.sleep(0.02)
        p.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        return p.returncode, fo.read(), fe.read(), time.perf_counter() - t0, usage.ru_maxrss / 1024.0


def check_forces(doc: dict, result: dict, tol: float = 1e-6) -> None:
    """A solved ``analyze --json`` result of a bare-contact document is right, from the document alone.

    Equilibrium sum f + w_f = 0 and sum (p - c) x f + w_t = 0 (not for sfc, whose torsion is not
    in ``forces``), each force inside its contact's friction pyramid (inscribed or circumscribed,
    so within mu / cos(pi / k)), frictionless contacts pushing along the normal only, the normal
    forces within their bounds, and the total their sum.
    """
    assert result["status"] == "solved"
    planar = bool(doc.get("planar", False))
    dim = 2 if planar else 3
    model = doc.get("contact_model", "pcwf")
    k = doc.get("friction_edges", 8)
    f = np.array(result["forces"], dtype=float)
    P = np.array([c["position"] for c in doc["contacts"]], dtype=float)
    N = np.array([c["normal"] for c in doc["contacts"]], dtype=float)
    N = N / np.max(np.abs(N), axis=1, keepdims=True)
    N = N / np.linalg.norm(N, axis=1, keepdims=True)
    mu = np.array([c.get("mu", doc.get("mu")) for c in doc["contacts"]], dtype=float)
    scale = 1.0 + float(np.max(np.abs(f)))
    fn = np.einsum("ij,ij->i", f, N)
    assert np.allclose(fn, result["normal_forces"], atol=tol * scale)
    assert math.isclose(float(fn.sum()), result["total_normal_force"], abs_tol=tol * scale * len(fn))
    lo = doc.get("min_normal_force", 0.0)
    hi = doc.get("max_normal_force")
    assert np.all(fn >= lo - tol * scale)
    if hi is not None:
        assert np.all(fn <= hi + tol * scale)
    ft = np.linalg.norm(f - fn[:, None] * N, axis=1)
    if model == "fpc":
        assert np.all(ft <= tol * scale)
    else:
        assert np.all(ft <= mu * fn / math.cos(math.pi / k) + tol * scale)
    w = np.array(doc.get("external_wrench") or np.zeros(3 if planar else 6), dtype=float)
    assert np.allclose(f.sum(axis=0) + w[:dim], 0.0, atol=tol * scale * len(f))
    if model != "sfc":
        c = np.array(doc.get("center") or np.zeros(dim), dtype=float)
        r = P - c
        if planar:
            moment = float(np.sum(r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]))
            assert abs(moment + w[2]) <= tol * scale * len(f)
        else:
            assert np.allclose(np.cross(r, f).sum(axis=0) + w[3:], 0.0, atol=tol * scale * len(f))


def check_analysis(doc_path: Path, doc: dict | None) -> None:
    """``fivehand analyze DOC`` in both output modes, in-process: refused cleanly, or correct."""
    for mode in ([], ["--json"]):
        rc, out, err, caught = run_cli(["analyze", str(doc_path), *mode])
        assert not caught, [str(w.message) for w in caught]
        if rc == 2:
            assert_refusal(rc, out, err, "analyze")
            continue
        assert rc == 0 and not err, (rc, err[-2000:])
        if not mode:
            assert out.startswith("force closure        ") and "force QP status" in out, out[:500]
            continue
        result = json.loads(out)
        if doc is not None and result["status"] == "solved" and "object" not in doc and "hand" not in doc:
            check_forces(doc, result)

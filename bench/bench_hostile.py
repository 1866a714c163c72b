"""What the hostile-input work costs or saves (issue 16), each against its peer, interleaved.

    python bench/bench_hostile.py

1. ``solve_grasp_force_qp(repeatable=True)`` (the KKT polish: bit-identical answers,
   what the synthesiser uses) against the default solve, on the synthesiser's kind of
   QP (4-8 contacts, pcwf, 8 edges, the "normal" objective).
2. ``face_widths`` (graph walks) against the direct (vertices x faces) product, in
   blocks so it fits in memory, on icosphere hulls of 5,120 to 81,920 faces.
3. ``read_value`` (regular-file check, size, depth, value count, integer digits)
   against ``json.loads(open(f).read())`` on a grasp document ``synthesize`` wrote.

Medians of interleaved repeats; ratios fivehand / peer.
"""

from __future__ import annotations

import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np


def median_time(fn, repeats: int) -> float:
    return statistics.median(_once(fn) for _ in range(repeats))


def _once(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def bench_polish(repeats: int = 7) -> None:
    from fivehand.grasp import Contact, build_grasp_force_qp, solve_grasp_force_qp

    rng = np.random.default_rng(0)
    qps = []
    while len(qps) < 60:
        m = int(rng.integers(4, 9))
        n = rng.normal(size=(m, 3))
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        contacts = [Contact(-0.04 * ni, ni, 0.8) for ni in n]
        qp = build_grasp_force_qp(contacts, np.r_[0.0, 0.0, -1.5, 0.0, 0.0, 0.0], objective="normal")
        if solve_grasp_force_qp(qp).solved:
            qps.append(qp)
    with_p, without = [], []
    for _ in range(repeats):
        for flag in (True, False):
            t = _once(lambda flag=flag: [solve_grasp_force_qp(q, repeatable=flag) for q in qps]) / len(qps)
            (with_p if flag else without).append(t)
    a, b = statistics.median(with_p), statistics.median(without)
    print(
        f"force QP, {len(qps)} solved problems: with polish {a * 1e6:.0f} us, without {b * 1e6:.0f} us, "
        f"ratio {a / b:.2f}"
    )


def bench_widths() -> None:
    import trimesh

    from fivehand.synthesis.width import face_widths

    def direct(v, f):
        t = v[f]
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        block = max(1, (1 << 22) // len(v))
        return np.concatenate([np.ptp(v @ n[k : k + block].T, axis=0) for k in range(0, len(n), block)])

    for sub, repeats in ((4, 5), (5, 3), (6, 1)):
        h = trimesh.creation.icosphere(subdivisions=sub, radius=0.03).convex_hull
        v, f = np.asarray(h.vertices), np.asarray(h.faces)
        ours, peer = [], []
        for _ in range(repeats):
            ours.append(_once(lambda v=v, f=f: face_widths(v, f)))
            peer.append(_once(lambda v=v, f=f: direct(v, f)))
        assert np.allclose(face_widths(v, f), direct(v, f), rtol=0, atol=1e-14)
        a, b = statistics.median(ours), statistics.median(peer)
        print(f"hull widths, {len(f)} faces: graph walks {a:.3f} s, direct product {b:.3f} s, ratio {a / b:.3f}")


def bench_read(repeats: int = 200) -> None:
    from fivehand.document.read import read_value
    from fivehand.hand.parameters import HandParameters
    from fivehand.synthesis.job import SynthesisJob
    from fivehand.synthesis.synthesize import synthesize

    job = SynthesisJob(HandParameters(), {"type": "sphere", "radius": 0.03, "mass": 0.1}, 0.5, count=1, max_attempts=40)
    grasp = synthesize(job).grasps[0]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "g.json"
        grasp.save(path)
        size = path.stat().st_size
        ours, peer = [], []
        for _ in range(repeats):
            ours.append(_once(lambda: read_value(path)))
            peer.append(_once(lambda: json.loads(path.read_text())))
    a, b = statistics.median(ours), statistics.median(peer)
    print(
        f"read a grasp document ({size} bytes): read_value {a * 1e6:.0f} us, "
        f"json.loads {b * 1e6:.0f} us, ratio {a / b:.2f}"
    )


if __name__ == "__main__":
    bench_polish()
    bench_widths()
    bench_read()

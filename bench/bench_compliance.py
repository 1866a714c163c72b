"""Compliance benchmarks: fivehand.compliance vs SynGrasp's formulas transcribed in numpy/scipy.

SynGrasp (MATLAB) has no Python counterpart; the peer here is the direct
transcription a user porting it would write: ``SGgraspStiffness``,
``SGquasistaticMaps``, ``SGrbMotions``, ``SGgraspAnalysis``, the two
manipulability ellipsoids and the quality indices, with numpy's ``inv``/``eig``
and scipy.linalg's ``null_space``/``orth``, on the same G, J and springs (the
same Pinocchio Jacobians: the peer's G and J are built by fivehand and given to it).

(a) one grasp's full analysis, 5 fingertip contacts (hard and soft fingers),
    from (hand, q, contacts): ``analyze_compliance(...).compute()`` against the
    peer (whose time excludes building G, J and the springs);
(b) what synthesis would record per grasp: ``stiffness_min`` and ``sigma_min_G``,
    one grasp at a time (``analyze_compliance(...).columns()``);
(c) a batch on arrays: ``stiffness_batch`` on B grasps, in grasps/s, against (b) in a loop;
(d) what synthesis pays for them: ``compliance_columns`` on synthesised grasps of a box (precision
    and power, 3-8 contacts) against the synthesis time per grasp found, same run;
(e) where (a)'s time goes: each stage timed in sequence (as ``compute()`` runs them) and on its
    own in a loop, with the dense decompositions it makes timed alone (``--only e``).

Every timing is the median over problems of the best of 3 back-to-back runs, the
methods interleaved per problem (order rotated) so that the load of other jobs on
this shared machine falls on all alike. Run: .venv/bin/python bench/bench_compliance.py
"""

from __future__ import annotations

import os
import statistics
import sys
import time

import numpy as np
import scipy.linalg as sla

import fivehand
from fivehand.compliance import analyze_compliance, build_compliance_problem, stiffness_batch
from fivehand.hand.poses import pose_q

N_PROBLEMS = 150
BATCH = 2000


def grasps(hand, n, seed=0):
    """n five-fingertip grasps about the power pose, normals to the tips' centroid."""
    rng = np.random.default_rng(seed)
    base = pose_q(hand, "power")
    out = []
    for _ in range(n):
        q = np.clip(base + rng.normal(0, 0.08, hand.nq), hand.lower, hand.upper)
        tips = hand.tip_positions(q)
        P = np.array([tips[f] for f in fivehand.FINGERS])
        c = P.mean(axis=0)
        out.append((q, [(f"{f}_tip", P[i], c - P[i]) for i, f in enumerate(fivehand.FINGERS)]))
    return out


def syngrasp(G, J, Ks, Kq):
    """SynGrasp 2.2's analysis, transcribed (S = I, Kz = I as SynGrasp's defaults are not ours:
    Kz is made rigid by dropping its term; geometric terms zero)."""
    inv = np.linalg.inv
    nl, nq = J.shape
    Kc = inv(inv(Ks) + J @ inv(Kq) @ J.T)  # SGgraspStiffness
    K = G @ Kc @ G.T
    pinvGk = Ks @ G.T @ inv(G @ Ks @ G.T)  # SGquasistaticMaps
    Pq = (np.eye(nl) - pinvGk @ G) @ Ks @ J
    Vq = inv(G @ Ks @ G.T) @ G @ Ks @ J
    Uq = J.T @ Pq
    X = inv(Uq + Kq) @ Kq
    V, P, Q, T = Vq @ X, Pq @ X, X, Uq @ X
    Zrb = sla.null_space(P)  # SGrbMotions
    Urb = V @ Zrb
    A = sla.null_space(G)  # SGgraspAnalysis
    B = sla.null_space(np.hstack([A, -Kc @ J, Kc @ G.T]))
    E = sla.orth(A @ B[: A.shape[1]])
    Vj, Nj = sla.null_space(J), sla.null_space(J.T)
    kin = np.linalg.eigh(Urb.T @ Urb)  # SGkinManipulability (Wu = Wz = I)
    Pw = -Kc @ G.T @ inv(K)
    F = J.T @ Pw
    force = np.linalg.eigh(F.T @ F)  # SGforceManipulability
    s = np.sqrt(np.linalg.eigvalsh(G @ G.T))  # SGminSVG, SGgraspIsotropyIndex
    HO = inv(G @ G.T) @ G @ J
    vol = np.sqrt(np.linalg.det(HO @ HO.T))  # SGmanipEllipsoidVolume
    fingers = [np.linalg.svd(J[3 * i : 3 * i + 3]) for i in range(nl // 3)]
    return K, np.linalg.eigh(K), E, Vj, Nj, kin, force, s[0], s[0] / s[-1], vol, fingers, T, Q


def interleaved(fns, problems, repeat=3):
    out = [[] for _ in fns]
    for k, prob in enumerate(problems):
        order = list(range(len(fns)))
        order = order[k % len(order) :] + order[: k % len(order)]
        for i in order:
            best = np.inf
            for _ in range(repeat):
                t = time.perf_counter()
                fns[i](prob)
                best = min(best, time.perf_counter() - t)
            out[i].append(best)
    return [statistics.median(x) * 1e6 for x in out]


def main() -> None:
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--only", default="a,b,c,d", help="comma-separated parts: a,b,c,d")
    only = set(ap.parse_args().only.split(","))
    hand = fivehand.load_hand()
    problems = grasps(hand, N_PROBLEMS)
    print(
        f"fivehand {fivehand.__version__}, numpy {np.__version__}; {N_PROBLEMS} grasps of 5 fingertips; "
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )
    A = np.random.default_rng(0).normal(size=(15, 25))
    (t_svd,) = interleaved([lambda _: np.linalg.svd(A)], problems[:50])
    print(f"calibration: numpy's full SVD of a 15 x 25 matrix {t_svd:.1f} us (the load inflates every figure alike)")
    for model in ("pcwf", "sfc") if "a" in only else ():
        built = {}
        for q, contacts in problems:
            p = build_compliance_problem(hand, q, contacts, contact_model=model)
            built[id(contacts)] = (p.G, p.J, p.Ks, np.diag(p.kq))
        t_full, t_build, t_peer = interleaved(
            [
                lambda pr, model=model: analyze_compliance(hand, pr[0], pr[1], contact_model=model).compute(),
                lambda pr, model=model: build_compliance_problem(hand, pr[0], pr[1], contact_model=model),
                lambda pr, built=built: syngrasp(*built[id(pr[1])]),
            ],
            problems,
        )
        print(
            f"(a) full analysis, {model}: fivehand {t_full:.0f} us (of which building G, J, springs "
            f"{t_build:.0f} us); SynGrasp transcribed {t_peer:.0f} us (G, J, springs given); "
            f"ratio {t_peer / t_full:.2f}x, {t_peer / (t_full - t_build):.2f}x on the analysis alone"
        )
    if "b" in only:
        part_b(hand, problems)
    if "c" in only:
        part_c(hand)
    if "d" in only:
        synthesis_share(hand)
    if "e" in only:
        stages(hand, problems[:60])
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


def stages(hand, problems) -> None:
    """(e): the stages of one analysis in sequence and alone (median over grasps, best of 3)."""
    from fivehand.compliance.analysis import ComplianceAnalysis
    from fivehand.compliance.grasp_stiffness import grasp_stiffness
    from fivehand.compliance.indices import grasp_indices
    from fivehand.compliance.manipulability import grasp_manipulability
    from fivehand.compliance.quasistatic import quasistatic_maps
    from fivehand.compliance.subspaces import grasp_subspaces

    names = ["build", "stiffness", "maps", "subspaces", "manipulability", "indices"]
    seq, alone = [], []
    pc = time.perf_counter
    for q, contacts in problems:
        best = None
        for _ in range(3):
            t = [pc()]
            p = build_compliance_problem(hand, q, contacts)
            t.append(pc())
            a = ComplianceAnalysis(p)
            for part in names[1:]:
                getattr(a, part)
                t.append(pc())
            if best is None or t[-1] - t[0] < best[-1] - best[0]:
                best = t
        seq.append(np.diff(best))
        fns = [
            lambda q=q, contacts=contacts: build_compliance_problem(hand, q, contacts),
            lambda p=p: grasp_stiffness(p),
            lambda a=a: quasistatic_maps(a.stiffness),
            lambda a=a: grasp_subspaces(a.maps),
            lambda a=a: grasp_manipulability(a.maps, a.subspaces),
            lambda p=p: grasp_indices(p),
        ]
        row = []
        for f in fns:
            b = np.inf
            for _ in range(5):
                t0 = pc()
                f()
                b = min(b, pc() - t0)
            row.append(b)
        alone.append(row)
    s_med, a_med = np.median(seq, axis=0) * 1e6, np.median(alone, axis=0) * 1e6
    print("(e) stages of (a), hard fingers, median over grasps [us]: in sequence / alone in a loop")
    for n, x, y in zip(names, s_med, a_med, strict=False):
        print(f"      {n:15s} {x:6.1f} / {y:6.1f}")
    print(f"      {'total':15s} {s_med.sum():6.1f} / {a_med.sum():6.1f}")


def part_b(hand, problems) -> None:
    t_cols, t_stiff = interleaved(
        [
            lambda pr: analyze_compliance(hand, pr[0], pr[1]).columns(),
            lambda pr: analyze_compliance(hand, pr[0], pr[1]).stiffness_min,
        ],
        problems,
    )
    print(
        f"(b) per grasp, stiffness_min + sigma_min_G: {t_cols:.0f} us ({1e6 / t_cols:.0f} grasps/s); "
        f"stiffness_min alone {t_stiff:.0f} us"
    )


def part_c(hand) -> None:
    many = grasps(hand, BATCH, seed=1)
    links = [c[0] for c in many[0][1]]
    Q = np.array([q for q, _ in many])
    P = np.array([[c[1] for c in cs] for _, cs in many])
    Nn = np.array([[c[2] for c in cs] for _, cs in many])
    t_batch, t_loop = [], []
    for _ in range(3):
        t = time.perf_counter()
        b = stiffness_batch(hand, Q, links, P, Nn)
        t_batch.append(time.perf_counter() - t)
        t = time.perf_counter()
        loop = [analyze_compliance(hand, q, cs).columns() for q, cs in many[:500]]
        t_loop.append((time.perf_counter() - t) * BATCH / 500)
    agree = max(abs(b.stiffness_min[i] - loop[i]["stiffness_min"]) / loop[i]["stiffness_min"] for i in range(500))
    tb, tl = statistics.median(t_batch), statistics.median(t_loop)
    print(
        f"(c) batch of {BATCH}: stiffness_batch {BATCH / tb:.0f} grasps/s ({tb / BATCH * 1e6:.1f} us each); "
        f"one at a time {BATCH / tl:.0f} grasps/s; ratio {tl / tb:.1f}x; max relative difference {agree:.1e}"
    )


def synthesis_share(hand) -> None:
    """(d): the compliance metrics of synthesised grasps against the synthesis that found them."""
    from fivehand import HandParameters
    from fivehand.compliance.document import compliance_columns
    from fivehand.synthesis import SynthesisJob, synthesize

    box = {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.15}
    found, seconds = [], 0.0
    for kind in ("precision", "power"):
        for seed in range(3):
            t = time.perf_counter()
            res = synthesize(
                SynthesisJob(HandParameters(), box, mu=0.8, kind=kind, count=3, seed=seed, max_attempts=40)
            )
            seconds += time.perf_counter() - t
            found += list(res.grasps)
    for g in found[:1]:  # warm the hand's tables
        compliance_columns(hand, g.q, g.contacts, g.analysis_center(), g.analysis_torque_length())
    per = {}
    for g in found:
        best = np.inf
        for _ in range(5):
            t = time.perf_counter()
            compliance_columns(hand, g.q, g.contacts, g.analysis_center(), g.analysis_torque_length())
            best = min(best, time.perf_counter() - t)
        per.setdefault(len(g.contacts), []).append(best * 1e6)
    cols = statistics.median([x for v in per.values() for x in v])
    synth = seconds / len(found) * 1e3
    sizes = ", ".join(f"{m} contacts {statistics.median(v):.0f} us" for m, v in sorted(per.items()))
    print(
        f"(d) synthesis: {len(found)} grasps in {seconds:.2f} s ({synth:.0f} ms per grasp found); their "
        f"stiffness_min + sigma_min_G {cols:.0f} us median ({sizes}): {100 * cols / (synth * 1e3):.2f} % of it"
    )


if __name__ == "__main__":
    sys.exit(main())

"""Grasp benchmarks, fivehand vs the peers named in issue 4, same instances, one process.

(a) force-closure test (NNLS) vs scipy linprog (HiGHS);
(b) grasp-force QP (5 contacts, 8 edges) on ProxSuite vs quadprog called directly;
(b') warm starts along a load sequence;
(c) solve_in_parallel (VectorQP) for batches, 1 vs 2 threads.

Run: .venv/bin/python bench/bench_grasp.py
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np
import proxsuite
import quadprog

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from fivehand.grasp import Contact, build_grasp_force_qp, force_closure_test, primitive_wrenches, solve_grasp_force_qp
from fivehand.grasp import solve_batch
from fivehand.grasp.force_solve import _NULL_SPACES, GraspForceSolver, batch_solvers, configure, reduce_equalities

from grasp_problems import linprog_force_closure  # noqa: E402  (the same LP the tests use)

N = 200
D = proxsuite.proxqp.dense


def grasp5(rng):
    P = rng.normal(size=(5, 3))
    P /= np.linalg.norm(P, axis=1)[:, None]
    P *= 0.05
    return [Contact(p, -p / 0.05 + 0.4 * rng.normal(size=3), rng.uniform(0.1, 1.0)) for p in P]


def timeit(f, repeat=3):
    best = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        best.append(time.perf_counter() - t)
    return min(best), out


def med(xs):
    return statistics.median(xs) * 1e6


def bench_fc(rng):
    Ws = [primitive_wrenches(grasp5(rng), 8) for _ in range(N)]
    Ws += [primitive_wrenches([Contact(c.position, c.normal, 0.1 * c.mu) for c in grasp5(rng)], 8) for _ in range(N // 2)]
    t_ours, t_lp, agree, nfc = [], [], 0, 0
    for W in Ws:
        t, a = timeit(lambda: force_closure_test(W))
        t_ours.append(t)
        t, b = timeit(lambda: linprog_force_closure(W)[0])
        t_lp.append(t)
        agree += a.is_force_closure == b
        nfc += b
    print(f"(a) force closure, {len(Ws)} grasps ({nfc} FC): fivehand NNLS median {med(t_ours):.1f} us, "
          f"linprog/HiGHS {med(t_lp):.1f} us, ratio {med(t_lp) / med(t_ours):.1f}x, agreement {agree}/{len(Ws)}")


def quadprog_inputs(qp):
    fu, fl = np.isfinite(qp.u), np.isfinite(qp.l)
    Cq = np.ascontiguousarray(np.vstack([qp.A, -qp.C[fu], qp.C[fl]]).T)
    bq = np.r_[qp.b, -qp.u[fu], qp.l[fl]]
    return qp.H.copy(), -qp.g, Cq, bq, qp.A.shape[0]


def _interleaved(fns, repeat=3):
    """Per problem, the best of ``repeat`` back-to-back runs of each fn, the fns taken
    in turn (order rotated per problem) so that load from other processes on this
    shared machine falls on all of them alike."""
    out = [[] for _ in fns]
    for i in range(len(fns[0][1])):
        for j in [(j + i) % len(fns) for j in range(len(fns))]:
            f, a = fns[j][0], fns[j][1][i]
            best = float("inf")
            for _ in range(repeat):
                t = time.perf_counter()
                f(a)
                best = min(best, time.perf_counter() - t)
            out[j].append(best)
    return out


def _proxqp_raw(red, backend, precondition):
    s = D.QP(red.H.shape[0], 0, red.C.shape[0], False, D.Dense, backend)
    configure(s.settings)
    s.init(red.H, red.g, None, None, red.C, red.l, red.u, compute_preconditioner=precondition)
    s.solve()
    return s


def bench_qp(rng):
    qps = []
    while len(qps) < N:
        cs = grasp5(rng)
        qp = build_grasp_force_qp(cs, np.r_[0.0, 0.0, -2.0, rng.normal(scale=0.02, size=3)])
        try:
            quadprog.solve_qp(*quadprog_inputs(qp))
        except ValueError:
            continue  # keep feasible instances: the comparison is about solving
        qps.append(qp)
    args = [quadprog_inputs(qp) for qp in qps]
    reds = [reduce_equalities(qp) for qp in qps]
    f_qpg = [quadprog.solve_qp(*a)[1] for a in args]
    res = [solve_grasp_force_qp(qp) for qp in qps]
    gap = [abs(r.objective - f) / max(1e-12, abs(f)) for r, f in zip(res, f_qpg)]
    viol = [max(qp.equality_residual(r.x), qp.inequality_violation(r.x)) for qp, r in zip(qps, res)]
    PD, AUTO = D.DenseBackend.PrimalDualLDLT, D.DenseBackend.Automatic
    t_qpg, t_full, t_raw, t_old, t_def, t_red = _interleaved([
        (lambda a: quadprog.solve_qp(*a), args),
        (lambda q: (_NULL_SPACES.clear(), solve_grasp_force_qp(q)), qps),  # cold: no reused null space
        (lambda r: _proxqp_raw(r, PD, False), reds),
        (lambda r: _proxqp_raw(r, AUTO, True), reds),
        (lambda q: D.solve(q.H, q.g, q.A, q.b, q.C, q.l, q.u), qps),
        (lambda q: (_NULL_SPACES.clear(), reduce_equalities(q)), qps),
    ])
    it_raw = [_proxqp_raw(r, PD, False).results.info.iter for r in reds]
    q = med(t_qpg)
    print(f"(b) grasp-force QP, {N} problems (5 contacts, 8 faces, 15 vars, 6 eq, 45 ineq), interleaved:")
    print(f"    quadprog direct                                median {q:7.1f} us")
    print(f"    ProxQP defaults, full problem (dense.solve)     median {med(t_def):7.1f} us  ({med(t_def) / q:.1f}x quadprog)")
    print(f"    ProxQP reduced, Automatic(=PrimalLDLT)+Ruiz     median {med(t_old):7.1f} us  ({med(t_old) / q:.1f}x quadprog)")
    print(f"    ProxQP reduced, PrimalDualLDLT, no Ruiz (used)  median {med(t_raw):7.1f} us  ({med(t_raw) / q:.1f}x quadprog), "
          f"median {statistics.median(it_raw):.0f} iterations")
    print(f"    eliminating the equalities (QR of A^T, cold)    median {med(t_red):7.1f} us")
    print(f"    solve_grasp_force_qp (whole pipeline, cold)     median {med(t_full):7.1f} us  ({med(t_full) / q:.1f}x quadprog), "
          f"median {statistics.median(r.iterations for r in res):.0f} iterations")
    print(f"    vs quadprog: max rel. objective gap {max(gap):.1e}, max constraint violation {max(viol):.1e}, "
          f"{sum(r.solved for r in res)}/{N} solved")
    bench_warm()
    return qps


def bench_warm():
    """Warm starts along a slowly varying sequence (a grasp held while the load changes)."""
    cs = grasp5(np.random.default_rng(5))
    seq = [build_grasp_force_qp(cs, np.r_[0.3 * np.sin(0.05 * i), 0.0, -2.0, 0.0, 0.01 * np.cos(0.05 * i), 0.0])
           for i in range(N)]
    reds = [reduce_equalities(q) for q in seq]
    prev = solve_grasp_force_qp(seq[0])
    s = D.QP(reds[0].H.shape[0], 0, reds[0].C.shape[0], False, D.Dense, D.DenseBackend.PrimalDualLDLT)
    configure(s.settings)
    s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
    s.init(reds[0].H, reds[0].g, None, None, reds[0].C, reds[0].l, reds[0].u, compute_preconditioner=False)
    s.solve()
    kept = GraspForceSolver()
    kept.solve(seq[0])
    t_w, t_u, t_q, it_w, it_u, gw = [], [], [], [], [], []
    t_k, it_k = [], []
    for q, r in zip(seq[1:], reds[1:]):
        args = quadprog_inputs(q)
        t = time.perf_counter()
        sol = quadprog.solve_qp(*args)
        t_q.append(time.perf_counter() - t)
        t = time.perf_counter()
        prev = solve_grasp_force_qp(q, warm_start=prev)
        t_w.append(time.perf_counter() - t)
        t = time.perf_counter()
        rk = kept.solve(q)
        t_k.append(time.perf_counter() - t)
        it_k.append(rk.iterations)
        gw.append(abs(rk.objective - sol[1]) / abs(sol[1]))
        t = time.perf_counter()
        s.update(g=r.g, C=r.C, l=r.l, u=r.u, update_preconditioner=False)
        s.solve()
        t_u.append(time.perf_counter() - t)
        it_w.append(prev.iterations)
        it_u.append(s.results.info.iter)
        gw.append(max(abs(prev.objective - sol[1]), abs(q.objective_value(r.x0 + r.Z @ s.results.x) - sol[1])) / abs(sol[1]))
    print(f"    warm starts along a varying-load sequence ({N - 1} steps), quadprog cold {med(t_q):.1f} us:")
    print(f"      solve_grasp_force_qp(warm_start=prev)  median {med(t_w):6.1f} us ({statistics.median(it_w):.0f} it.) "
          f"{med(t_w) / med(t_q):.2f}x quadprog")
    print(f"      GraspForceSolver().solve (kept object)  median {med(t_k):6.1f} us ({statistics.median(it_k):.0f} it.) "
          f"{med(t_k) / med(t_q):.2f}x quadprog")
    print(f"      raw QP.update + solve (previous result) median {med(t_u):6.1f} us ({statistics.median(it_u):.0f} it.) "
          f"{med(t_u) / med(t_q):.2f}x quadprog; max rel. gap {max(gw):.1e}")


def bench_batch(qps, copies=20, repeats=7):
    """solve_in_parallel on 1 and 2 threads, alternated, same batch contents."""
    import os

    reds = [reduce_equalities(q) for q in qps] * copies
    env = {k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "OPENBLAS_CORETYPE")}
    ts = {1: [], 2: []}
    for _ in range(repeats):
        for threads in (1, 2):
            vec = batch_solvers(reds)
            t = time.perf_counter()
            D.solve_in_parallel(num_threads=threads, qps=vec)
            ts[threads].append(time.perf_counter() - t)
    assert all(vec[i].results.info.status == proxsuite.proxqp.PROXQP_SOLVED for i in range(len(reds)))
    pair = [a / b for a, b in zip(ts[1], ts[2])]
    r1, r2 = len(reds) / statistics.median(ts[1]), len(reds) / statistics.median(ts[2])
    print(f"(c) solve_in_parallel on a VectorQP of {len(reds)} reduced QPs, {repeats} alternated repeats "
          f"(env {env}, load avg {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores):")
    print(f"    1 thread {r1:.0f} QP/s ({1e6 / r1:.1f} us/QP), 2 threads {r2:.0f} QP/s ({1e6 / r2:.1f} us/QP): "
          f"speed-up {r2 / r1:.2f}x (median of pairs {statistics.median(pair):.2f}x, best pair {max(pair):.2f}x, "
          f"best-of-{repeats} {min(ts[1]) / min(ts[2]):.2f}x)")
    t1, t2 = [], []
    for _ in range(3):
        t = time.perf_counter(); solve_batch(qps * 5, 1); t1.append(time.perf_counter() - t)
        t = time.perf_counter(); solve_batch(qps * 5, 2); t2.append(time.perf_counter() - t)
    n = 5 * len(qps)
    print(f"    solve_batch end to end ({n} QPs, reduction + results in Python): 1 thread {1e6 * statistics.median(t1) / n:.1f} us/QP, "
          f"2 threads {1e6 * statistics.median(t2) / n:.1f} us/QP ({statistics.median(t1) / statistics.median(t2):.2f}x)")


def main():
    rng = np.random.default_rng(2024)
    bench_fc(rng)
    qps = bench_qp(rng)
    bench_batch(qps)


if __name__ == "__main__":
    main()

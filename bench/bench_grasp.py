"""Grasp benchmarks, fivehand vs the peers named in issue 4, same instances, one process.

(a) force-closure test (NNLS) vs scipy linprog (HiGHS);
(b) grasp-force QP (5 contacts, 8 edges) on ProxSuite vs quadprog called directly;
(c) BatchQP + solve_in_parallel, 1 vs 2 threads.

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
from scipy.optimize import linprog

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from fivehand.grasp import Contact, build_grasp_force_qp, force_closure_test, primitive_wrenches, solve_grasp_force_qp
from fivehand.grasp.force_solve import configure, reduce_equalities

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
    t_qpg, f_qpg = [], []
    for qp in qps:
        args = quadprog_inputs(qp)
        t, sol = timeit(lambda: quadprog.solve_qp(*args))
        t_qpg.append(t)
        f_qpg.append(sol[1])
    t_full, t_raw, t_def, gap, iters = [], [], [], [], []
    for qp, fq in zip(qps, f_qpg):
        t, res = timeit(lambda: solve_grasp_force_qp(qp))
        t_full.append(t)
        iters.append(res.iterations)
        gap.append(abs(res.objective - fq) / max(1e-12, abs(fq)))
        red = reduce_equalities(qp)
        t, _ = timeit(lambda: D.solve(red.H, red.g, None, None, red.C, red.l, red.u, eps_abs=1e-10, eps_rel=0.0))
        t_raw.append(t)
        t, _ = timeit(lambda: D.solve(qp.H, qp.g, qp.A, qp.b, qp.C, qp.l, qp.u))
        t_def.append(t)
    print(f"(b) grasp-force QP, {N} problems (5 contacts, 8 faces, 15 vars, 6 eq, 45 ineq):")
    print(f"    quadprog direct                       median {med(t_qpg):7.1f} us")
    print(f"    ProxQP defaults, full problem         median {med(t_def):7.1f} us  ({med(t_def) / med(t_qpg):.1f}x quadprog)")
    print(f"    ProxQP, equalities eliminated (raw)   median {med(t_raw):7.1f} us  ({med(t_raw) / med(t_qpg):.1f}x quadprog)")
    print(f"    solve_grasp_force_qp (whole pipeline) median {med(t_full):7.1f} us  ({med(t_full) / med(t_qpg):.1f}x quadprog), "
          f"median {statistics.median(iters):.0f} iterations, max rel. gap to quadprog {max(gap):.1e}")
    # warm start along a slowly varying sequence (a grasp held while the load changes)
    cs = grasp5(np.random.default_rng(5))
    seq = [build_grasp_force_qp(cs, np.r_[0.3 * np.sin(0.05 * i), 0.0, -2.0, 0.0, 0.01 * np.cos(0.05 * i), 0.0]) for i in range(N)]
    reds = [reduce_equalities(q) for q in seq]
    if all(r.eq_gap < 1e-9 for r in reds):
        s = D.QP(reds[0].H.shape[0], 0, reds[0].C.shape[0])
        configure(s.settings)
        s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        s.init(reds[0].H, reds[0].g, None, None, reds[0].C, reds[0].l, reds[0].u)
        s.solve()
        t_w, t_q, it_w, gw = [], [], [], []
        for q, r in zip(seq[1:], reds[1:]):
            t = time.perf_counter()
            s.update(g=r.g, C=r.C, l=r.l, u=r.u, update_preconditioner=False)
            s.solve()
            t_w.append(time.perf_counter() - t)
            it_w.append(s.results.info.iter)
            args = quadprog_inputs(q)
            t = time.perf_counter()
            sol = quadprog.solve_qp(*args)
            t_q.append(time.perf_counter() - t)
            x = r.x0 + r.Z @ s.results.x
            gw.append(abs(q.objective_value(x) - sol[1]) / abs(sol[1]))
        print(f"    warm-started ProxQP on a varying-load sequence: median {med(t_w):.1f} us "
              f"({statistics.median(it_w):.0f} iterations) vs quadprog {med(t_q):.1f} us "
              f"({med(t_w) / med(t_q):.2f}x), max rel. gap {max(gw):.1e}")
    return qps


def bench_batch(qps):
    reds = [reduce_equalities(q) for q in qps] * 5

    def make():
        batch = D.BatchQP()
        for r in reds:
            s = batch.init_qp_in_place(r.H.shape[0], 0, r.C.shape[0])
            configure(s.settings)
            s.init(r.H, r.g, None, None, r.C, r.l, r.u)
        return batch

    rates = {}
    for threads in (1, 2):
        ts = []
        for _ in range(3):
            batch = make()
            t = time.perf_counter()
            D.solve_in_parallel(batch, num_threads=threads)
            ts.append(time.perf_counter() - t)
        rates[threads] = len(reds) / statistics.median(ts)
    print(f"(c) BatchQP solve_in_parallel, {len(reds)} QPs: 1 thread {rates[1]:.0f} QP/s, 2 threads {rates[2]:.0f} QP/s, "
          f"speed-up {rates[2] / rates[1]:.2f}x")


def main():
    rng = np.random.default_rng(2024)
    bench_fc(rng)
    qps = bench_qp(rng)
    bench_batch(qps)


if __name__ == "__main__":
    main()

"""Grasp benchmarks: the paths a user calls, against the peers named in issues 4 and 14,
on the same instances, in one process, interleaved, medians.

(a)  force_closure(contacts) end to end, and the kernel on wrenches, vs scipy linprog (HiGHS);
(a') batch_force_closure on arrays: grasps/s on one core, vs the per-grasp call and linprog;
(a'') ε L1 for a batch vs scipy ConvexHull one grasp at a time;
(b)  grasp-force QP (5 contacts, 8 faces): build_grasp_force_qp alone, and
     solve_grasp_force_qp(build_grasp_force_qp(...)) cold, vs quadprog on the same matrices,
     with the parts of the path timed apart;
(b') warm starts along a load sequence;
(c)  a batch of QPs of one shape with ProxSuite's solve_in_parallel, 1 and 2 threads;
(d)  every metric against the contact count, 5 to 200.

Run: .venv/bin/python bench/bench_grasp.py [--quick]
With PYTHONPATH pointing at an older checkout, the parts it has are run ("before" figures).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import proxsuite
import quadprog
from scipy.spatial import ConvexHull

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from grasp_problems import linprog_force_closure  # noqa: E402  (the same LP the tests use)

import fivehand.grasp as fg  # noqa: E402
from fivehand.grasp import (  # noqa: E402
    Contact,
    GraspForceSolver,  # noqa: E402
    build_grasp_force_qp,
    epsilon_linf,
    force_closure,
    force_closure_test,
    grasp_quality,
    primitive_wrenches,
    solve_batch,
    solve_grasp_force_qp,
)
from fivehand.grasp.force import proxqp  # noqa: E402
from fivehand.grasp.force import starts as FS  # noqa: E402
from fivehand.grasp.force.proxqp import batch_solvers, configure  # noqa: E402
from fivehand.grasp.force.reduce import _NULL_SPACES, reduce_equalities  # noqa: E402
from fivehand.grasp.force.result import make_result  # noqa: E402
from fivehand.grasp.force.starts import LDP_MU  # noqa: E402

D = proxsuite.proxqp.dense
HAS_BATCH = hasattr(fg, "batch_force_closure")


def grasp_arrays(rng, N, m=5, low_mu=False):
    """N random m-contact grasps on a 5 cm sphere, normals tilted off inward."""
    P = rng.normal(size=(N, m, 3))
    P /= np.linalg.norm(P, axis=2)[..., None]
    P *= 0.05
    Nn = -P / 0.05 + 0.4 * rng.normal(size=(N, m, 3))
    Nn /= np.linalg.norm(Nn, axis=2)[..., None]
    mu = rng.uniform(0.1, 1.0, size=(N, m)) * (0.1 if low_mu else 1.0)
    return P, Nn, mu


def contacts_of(P, Nn, mu):
    return [[Contact(p, n, u) for p, n, u in zip(P[i], Nn[i], mu[i], strict=False)] for i in range(len(P))]


def med(xs):
    return statistics.median(xs) * 1e6


def interleaved(fns, repeat=3):
    """Per instance, the best of ``repeat`` back-to-back runs of each fn, the fns taken in
    turn with the order rotated per instance, so that load from other processes on this
    shared machine falls on all of them alike. ``fns``: [(f, instances)]."""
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


def bench_fc(rng, n):
    P, Nn, mu = grasp_arrays(rng, n)
    P2, N2, mu2 = grasp_arrays(rng, n // 2, low_mu=True)
    grasps = contacts_of(P, Nn, mu) + contacts_of(P2, N2, mu2)
    Ws = [primitive_wrenches(g, 8) for g in grasps]
    t_e2e, t_kernel, t_lp = interleaved(
        [(force_closure, grasps), (force_closure_test, Ws), (lambda W: linprog_force_closure(W)[0], Ws)]
    )
    agree = sum(
        force_closure(g).is_force_closure == linprog_force_closure(W)[0] for g, W in zip(grasps, Ws, strict=False)
    )
    nfc = sum(force_closure(g).is_force_closure for g in grasps)
    lp = med(t_lp)
    print(f"(a) force closure, {len(grasps)} random 5-contact 8-edge grasps ({nfc} FC), interleaved, medians:")
    print(
        f"    force_closure(contacts) end to end  {med(t_e2e):7.1f} us   linprog/HiGHS on the wrenches {lp:7.1f} us   "
        f"ratio {lp / med(t_e2e):5.1f}x   agreement {agree}/{len(grasps)}"
    )
    print(f"    force_closure_test(W) kernel        {med(t_kernel):7.1f} us   ratio {lp / med(t_kernel):5.1f}x")
    return lp


def bench_batch(rng, n_batch, lp_us):
    P, Nn, mu = grasp_arrays(rng, n_batch)
    sample = contacts_of(P[:1000], Nn[:1000], mu[:1000])
    t_loop = []
    for _ in range(3):
        t = time.perf_counter()
        one = [force_closure(g).is_force_closure for g in sample]
        t_loop.append((time.perf_counter() - t) / len(sample))
    loop_rate = 1.0 / statistics.median(t_loop)
    if not HAS_BATCH:
        print(f"(a') no batch API here; force_closure in a Python loop: {loop_rate:,.0f} grasps/s")
        return
    ts, cpu = [], []
    for _ in range(5):
        t, c = time.perf_counter(), time.process_time()
        res = fg.batch_force_closure(P, Nn, mu)
        ts.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    rate = n_batch / statistics.median(ts)
    cpu_rate = n_batch / statistics.median(cpu)
    same = int(np.sum(res.force_closure[:1000] == np.array(one)))
    Ws = fg.batch_wrenches(P[:300], Nn[:300], mu[:300])
    lp_agree = sum(bool(res.force_closure[i]) == linprog_force_closure(Ws[i])[0] for i in range(300))
    print(
        f"(a') batch_force_closure, {n_batch} 5-contact grasps on one core ({res.force_closure.mean():.0%} FC), "
        "median of 5: "
        f"{rate:,.0f} grasps/s wall ({1e6 / rate:.1f} us/grasp), {cpu_rate:,.0f} grasps/s of CPU time"
    )
    print(
        f"    vs force_closure in a Python loop {loop_rate:,.0f} grasps/s ({rate / loop_rate:.1f}x), "
        f"vs linprog {1e6 / lp_us:,.0f}/s "
        f"({rate * lp_us / 1e6:.0f}x); agreement: {same}/1000 with the per-grasp path, {lp_agree}/300 with linprog"
    )


def bench_eps(rng, n):
    P, Nn, mu = grasp_arrays(rng, n)
    grasps = contacts_of(P, Nn, mu)
    Ws = [primitive_wrenches(g, 8) for g in grasps]
    fc = [linprog_force_closure(W)[0] for W in Ws]

    def qhull_one_by_one():
        return [
            max(0.0, float(np.min(-ConvexHull(W).equations[:, -1]))) if f else 0.0 for W, f in zip(Ws, fc, strict=False)
        ]

    def ours():
        if HAS_BATCH:
            return list(fg.batch_force_closure(P, Nn, mu, epsilon=True).epsilon_l1)
        return [grasp_quality(g).epsilon_l1 for g in grasps]

    t_q, t_o = [], []
    for _ in range(3):
        for f, acc in ((qhull_one_by_one, t_q), (ours, t_o)):
            t = time.perf_counter()
            out = f()
            acc.append(time.perf_counter() - t)
            if f is ours:
                e_ours = out
            else:
                e_ref = out
    gap = max(abs(a - b) / max(b, 1e-12) for a, b in zip(e_ours, e_ref, strict=False) if b > 0)
    name = "batch_force_closure(epsilon=True)" if HAS_BATCH else "grasp_quality per grasp"
    print(
        f"(a'') eps L1 of {n} grasps ({sum(fc)} FC): {name} {n / statistics.median(t_o):,.0f} grasps/s, "
        f"ConvexHull one by one {n / statistics.median(t_q):,.0f} grasps/s "
        f"({statistics.median(t_q) / statistics.median(t_o):.2f}x); max rel. gap {gap:.1e}"
    )


def quadprog_inputs(qp):
    fu, fl = np.isfinite(qp.u), np.isfinite(qp.l)
    Cq = np.ascontiguousarray(np.vstack([qp.A, -qp.C[fu], qp.C[fl]]).T)
    bq = np.r_[qp.b, -qp.u[fu], qp.l[fl]]
    return qp.H.copy(), -qp.g, Cq, bq, qp.A.shape[0]


def _proxqp_raw(red):
    s = D.QP(red.H.shape[0], 0, red.C.shape[0], False, D.Dense, D.DenseBackend.PrimalDualLDLT)
    configure(s.settings)
    s.init(red.H, red.g, None, None, red.C, red.l, red.u, compute_preconditioner=False)
    s.solve()
    return s


def _proxqp_from(red, start):
    """ProxQP set up as solve_grasp_force_qp does, started at ``start`` = (y, z)."""
    s = D.QP(red.H.shape[0], 0, red.C.shape[0], False, D.Dense, D.DenseBackend.PrimalDualLDLT)
    configure(s.settings)
    s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START
    s.init(red.H, red.g, None, None, red.C, red.l, red.u, compute_preconditioner=False, mu_in=LDP_MU)
    s.solve(start[0], None, start[1])
    return s


def bench_qp(rng, n):
    cases = []
    while len(cases) < n:
        P, Nn, mu = grasp_arrays(rng, 1)
        cs = contacts_of(P, Nn, mu)[0]
        w = np.r_[0.0, 0.0, -2.0, rng.normal(scale=0.02, size=3)]
        qp = build_grasp_force_qp(cs, w)
        try:
            quadprog.solve_qp(*quadprog_inputs(qp))
        except ValueError:
            continue  # keep feasible instances: the comparison is about solving
        cases.append((cs, w, qp))
    qps = [q for _, _, q in cases]
    args = [quadprog_inputs(q) for q in qps]
    reds = [reduce_equalities(q) for q in qps]
    f_qpg = [quadprog.solve_qp(*a)[1] for a in args]
    res = [solve_grasp_force_qp(q) for q in qps]
    gap = [abs(r.objective - f) / max(1e-12, abs(f)) for r, f in zip(res, f_qpg, strict=False)]
    viol = [max(q.equality_residual(r.x), q.inequality_violation(r.x)) for q, r in zip(qps, res, strict=False)]

    def e2e(case):
        _NULL_SPACES.clear()  # cold: no null space reused from an earlier call
        return solve_grasp_force_qp(build_grasp_force_qp(case[0], case[1]))

    def solve_cold(q):
        _NULL_SPACES.clear()
        return solve_grasp_force_qp(q)

    def reduce_cold(q):
        _NULL_SPACES.clear()
        return reduce_equalities(q)

    fns = [
        (lambda a: quadprog.solve_qp(*a), args),
        (e2e, cases),
        (lambda c: build_grasp_force_qp(c[0], c[1]), cases),
        (solve_cold, qps),
        (reduce_cold, qps),
        (_proxqp_raw, reds),
    ]
    ldp = getattr(FS, "ldp_start", None)
    if ldp is not None:
        starts = [ldp(r) for r in reds]
        fns += [(ldp, reds), (lambda rs: _proxqp_from(*rs), list(zip(reds, starts, strict=False)))]
    proj = getattr(FS, "projected_ldp_start", None)
    if proj is not None:  # the cold path since fast2: the full problem from its projected start
        pstarts = [proj(q) for q in qps]
        pairs = [(q, st) for q, st in zip(qps, pstarts, strict=False) if st is not None]
        n_proj = len(pairs)

        def full_from(pair):
            q, st = pair
            s = proxqp.setup_full(q, st, proxqp.EPS_ABS, 1000)
            s.solve(st.x, st.y, st.z)
            return s

        def result_of(pair):  # what the result and its self-check cost, given ProxQP's answer
            q, st = pair
            return make_result(q, st.x, "solved", "", 0, 0.0)

        i_proj = len(fns)
        fns += [
            (proj, qps),
            (full_from, pairs + pairs[: len(qps) - n_proj]),
            (result_of, pairs + pairs[: len(qps) - n_proj]),
        ]
    times = interleaved(fns)
    t_qpg, t_e2e, t_build, t_solve, t_red, t_raw = times[:6]
    cpu = {}
    for name, f, xs in (
        ("quadprog", lambda a: quadprog.solve_qp(*a), args),
        ("e2e", e2e, cases),
        ("build", lambda c: build_grasp_force_qp(c[0], c[1]), cases),
    ):
        c = time.process_time()
        for _ in range(3):
            for x in xs:
                f(x)
        cpu[name] = (time.process_time() - c) / (3 * len(xs)) * 1e6
    it_raw = [_proxqp_raw(r).results.info.iter for r in reds]
    q = med(t_qpg)
    print(
        f"(b) grasp-force QP, {n} feasible problems (5 contacts, 8 faces, 15 vars, 6 eq, 45 ineq), "
        "interleaved, medians:"
    )
    print(f"    quadprog on the same matrices                    {q:7.1f} us")
    print(
        f"    solve_grasp_force_qp(build_grasp_force_qp(...))  {med(t_e2e):7.1f} us  "
        f"({med(t_e2e) / q:.1f}x quadprog), cold"
    )
    print(f"      build_grasp_force_qp alone                     {med(t_build):7.1f} us")
    print(f"      solve_grasp_force_qp alone, cold               {med(t_solve):7.1f} us  ({med(t_solve) / q:.1f}x)")
    print(f"        eliminating the equalities, cold              {med(t_red):7.1f} us")
    print(
        f"        ProxQP alone on the reduced QP               {med(t_raw):7.1f} us  ({med(t_raw) / q:.1f}x), "
        f"median {statistics.median(it_raw):.0f} iterations"
    )
    if ldp is not None:
        it_from = [_proxqp_from(r, st).results.info.iter for r, st in zip(reds, starts, strict=False)]
        print(f"        least-distance start (one NNLS)               {med(times[6]):7.1f} us")
        print(
            f"        ProxQP from that start                        {med(times[7]):7.1f} us, "
            f"median {statistics.median(it_from):.0f} iterations"
        )
    if proj is not None:
        it_full = [full_from(p).results.info.iter for p in pairs]
        print(
            f"        projected start (Cholesky of A Aᵀ, one NNLS)  {med(times[i_proj]):7.1f} us, "
            f"taken by {n_proj}/{len(qps)} problems"
        )
        print(
            f"        ProxQP on the full problem from it            {med(times[i_proj + 1]):7.1f} us, "
            f"median {statistics.median(it_full):.0f} iterations"
        )
        print(f"        the result and its self-check                 {med(times[i_proj + 2]):7.1f} us")
    print(f"      median iterations of solve_grasp_force_qp {statistics.median(r.iterations for r in res):.0f}")
    print(
        f"    mean CPU time per call: quadprog {cpu['quadprog']:.1f} us, solve(build(...)) {cpu['e2e']:.1f} us "
        f"({cpu['e2e'] / cpu['quadprog']:.1f}x), build {cpu['build']:.1f} us"
    )
    print(
        f"    vs quadprog: max rel. objective gap {max(gap):.1e}, max constraint violation {max(viol):.1e}, "
        f"{sum(r.solved for r in res)}/{n} solved"
    )
    bench_warm(rng)
    return qps


def bench_warm(rng):
    """Warm starts along a slowly varying sequence (a grasp held while the load changes)."""
    loads = [np.r_[0.3 * np.sin(0.05 * i), 0.0, -2.0, 0.0, 0.01 * np.cos(0.05 * i), 0.0] for i in range(200)]
    gen = np.random.default_rng(5)
    while True:  # a grasp that holds every load of the sequence
        P, Nn, mu = grasp_arrays(gen, 1)
        cs = contacts_of(P, Nn, mu)[0]
        seq = [build_grasp_force_qp(cs, w) for w in loads]
        try:
            for q in seq:
                quadprog.solve_qp(*quadprog_inputs(q))
            break
        except ValueError:
            continue
    prev = solve_grasp_force_qp(seq[0])
    kept = GraspForceSolver()
    kept.solve(seq[0])
    t_w, t_k, t_q, it_w, it_k, gw = [], [], [], [], [], []
    for q in seq[1:]:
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
        it_w.append(prev.iterations)
        it_k.append(rk.iterations)
        gw.append(max(abs(prev.objective - sol[1]), abs(rk.objective - sol[1])) / abs(sol[1]))
    print(f"    warm starts along a varying-load sequence (199 steps), quadprog cold {med(t_q):.1f} us:")
    print(
        f"      solve_grasp_force_qp(warm_start=prev)  {med(t_w):6.1f} us ({statistics.median(it_w):.0f} it.) "
        f"{med(t_w) / med(t_q):.2f}x quadprog"
    )
    print(
        f"      GraspForceSolver().solve (kept object)  {med(t_k):6.1f} us ({statistics.median(it_k):.0f} it.) "
        f"{med(t_k) / med(t_q):.2f}x quadprog; max rel. gap {max(gw):.1e}"
    )


def bench_parallel(qps, copies=10, repeats=5):
    """solve_in_parallel on 1 and 2 threads, alternated, same batch contents."""
    reds = [reduce_equalities(q) for q in qps] * copies
    ldp = getattr(FS, "ldp_start", None)
    starts = [ldp(r) for r in reds] if ldp is not None else None

    def filled(with_starts):
        vec = batch_solvers(reds)
        if with_starts:
            out = []
            for r, st in zip(reds, starts, strict=False):
                q = proxqp.setup_reduced(r, proxqp.EPS_ABS, 1000, mu=LDP_MU)
                q.results.x[:] = st[0]
                q.results.z[:] = st[1]
                q.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START
                out.append(q)
            vec = D.VectorQP(out)
        return vec

    print(
        f"(c) QPs of one shape, solve_in_parallel on a VectorQP of {len(reds)}, {repeats} alternated repeats "
        f"(load avg {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores):"
    )
    for with_starts in (False, True) if starts is not None else (False,):
        ts = {1: [], 2: []}
        for _ in range(repeats):
            for threads in (1, 2):
                vec = filled(with_starts)
                t = time.perf_counter()
                D.solve_in_parallel(num_threads=threads, qps=vec)
                ts[threads].append(time.perf_counter() - t)
        r1, r2 = len(reds) / statistics.median(ts[1]), len(reds) / statistics.median(ts[2])
        pair = [a / b for a, b in zip(ts[1], ts[2], strict=False)]
        label = "solver alone, least-distance starts" if with_starts else "solver alone, cold starts"
        print(
            f"    {label}: 1 thread {r1:,.0f} QP/s, 2 threads {r2:,.0f} QP/s ({r2 / r1:.2f}x; median of pairs "
            f"{statistics.median(pair):.2f}x)"
        )
    batch = qps * 3
    t1, t2 = [], []
    for _ in range(3):
        t = time.perf_counter()
        solve_batch(batch, 1)
        t1.append(time.perf_counter() - t)
        t = time.perf_counter()
        solve_batch(batch, 2)
        t2.append(time.perf_counter() - t)
    n = len(batch)
    print(
        f"    solve_batch end to end ({n} QPs: reduction, solvers, results): "
        f"1 thread {n / statistics.median(t1):,.0f} QP/s, "
        f"2 threads {n / statistics.median(t2):,.0f} QP/s ({statistics.median(t1) / statistics.median(t2):.2f}x)"
    )


def sphere_grasp(rng, m):
    P = rng.normal(size=(m, 3))
    P *= 0.05 / np.linalg.norm(P, axis=1)[:, None]
    return [Contact(p, -p / 0.05 + 0.4 * rng.normal(size=3), rng.uniform(0.3, 1.0)) for p in P]


def _time(f, repeat=3):
    best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        try:
            out = f()
        except ValueError as exc:  # a documented refusal (InvalidParameter)
            return time.perf_counter() - t, f"refused: {exc}"
        best = min(best, time.perf_counter() - t)
    return best, out


def bench_contact_count(rng, sizes):
    print("(d) time against the contact count (8 edges, one grasp on a 5 cm sphere per size, best of 3):")
    print("      m   force_closure   eps L1 + volume   eps Linf          QP build+solve (status)")
    w = np.r_[0.0, 0.0, -2.0, 0.0, 0.0, 0.0]
    for m in sizes:
        cs = sphere_grasp(rng, m)
        t_fc, _ = _time(lambda cs=cs: force_closure(cs))
        t_q, _ = _time(lambda cs=cs: grasp_quality(cs), 1 if m > 50 else 3)
        t_inf, out = _time(lambda cs=cs: epsilon_linf(cs), 1)
        inf = (
            f"{t_inf * 1e3:8.1f} ms"
            if not isinstance(out, str)
            else "refused (> " + (out.split("at most ")[1].split()[0] if "at most " in out else "?") + " pts)"
        )
        t_qp, r = _time(lambda cs=cs: solve_grasp_force_qp(build_grasp_force_qp(cs, w)), 1 if m > 50 else 3)
        print(
            f"    {m:3d}   {t_fc * 1e3:8.2f} ms   {t_q * 1e3:10.1f} ms     {inf:22s}  "
            f"{t_qp * 1e3:8.1f} ms ({r.status})",
            flush=True,
        )


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer instances, for a smoke run")
    ap.add_argument("--only", default="a,b,c,d", help="comma-separated parts: a,b,c,d")
    ap.add_argument("--sizes", default="3,4,5,10,20,50,100,200", help="contact counts of part d")
    args = ap.parse_args()
    n = 60 if args.quick else 300
    only = set(args.only.split(","))
    rng = np.random.default_rng(2024)
    print(
        f"numpy {np.__version__}, proxsuite {proxsuite.__version__}, load avg {os.getloadavg()[0]:.2f}, "
        f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"
    )
    if "a" in only:
        lp = bench_fc(rng, n)
        bench_batch(rng, 2000 if args.quick else 20000, lp)
        bench_eps(rng, n // 3)
    qps = None
    if "b" in only or "c" in only:
        qps = bench_qp(rng, n // 3 if args.quick else 200)
    if "c" in only:
        bench_parallel(qps, copies=2 if args.quick else 10)
    if "d" in only:
        bench_contact_count(rng, [int(v) for v in args.sizes.split(",")])
    print(f"load avg at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()

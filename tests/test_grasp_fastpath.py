"""The fast paths of the grasp-force solver equal the reference paths: QR null space vs
SVD, residuals assembled in one pass vs the QP's own methods, warm starts vs cold
solves, the parallel batch vs one-at-a-time, the preconditioned retry vs the default."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_problems import quadprog_solve, random_grasp

from fivehand._util.errors import InvalidParameter
from fivehand.grasp import GraspForceSolver, build_grasp_force_qp, solve_batch, solve_grasp_force_qp
from fivehand.grasp.force import starts as FS
from fivehand.grasp.force.reduce import _null_space_qr, _null_space_svd, reduce_equalities


def _problems(seed, count):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        cs = random_grasp(rng)
        w = np.r_[rng.normal(scale=2.0, size=3), rng.normal(scale=0.05, size=3)]
        out.append(build_grasp_force_qp(cs, w, objective=("l2", "normal")[i % 2], min_normal_force=0.1 * (i % 3)))
    return out


def test_qr_null_space_equals_svd_and_defers_on_rank_deficiency():
    rng = np.random.default_rng(11)
    for _ in range(50):
        A = rng.normal(size=(6, int(rng.integers(7, 20))))
        (P, Z), (P2, Z2) = _null_space_qr(A), _null_space_svd(A)
        np.testing.assert_allclose(P, np.linalg.pinv(A), atol=1e-12)
        np.testing.assert_allclose(P2, np.linalg.pinv(A), atol=1e-12)
        np.testing.assert_allclose(Z @ Z.T, Z2 @ Z2.T, atol=1e-12)  # same null space
        np.testing.assert_allclose(Z.T @ Z, np.eye(Z.shape[1]), atol=1e-12)
        assert np.max(np.abs(A @ Z)) <= 1e-12
    A[5] = A[4] + A[3]  # rank 5: the QR refuses, the SVD finds the larger null space
    assert _null_space_qr(A) is None
    assert _null_space_svd(A)[1].shape[1] == A.shape[1] - 5


def test_reduced_arrays_are_shared_read_only():
    qp = _problems(1, 1)[0]
    a, b = reduce_equalities(qp), reduce_equalities(qp)
    assert a.Z is b.Z and not a.Z.flags.writeable
    with pytest.raises(ValueError):
        a.Z[0, 0] = 1.0


def test_result_fields_equal_the_qp_methods():
    for qp in _problems(2, 60):
        res = solve_grasp_force_qp(qp)
        if not res.solved:
            continue
        x = res.x
        assert res.equilibrium_residual == pytest.approx(qp.equilibrium_residual(x), abs=1e-15)
        assert res.cone_margin == pytest.approx(qp.cone_margin(x), abs=1e-15)
        assert res.objective == pytest.approx(qp.objective_value(x), rel=1e-14, abs=1e-15)
        np.testing.assert_array_equal(res.forces, np.array([x[sl][:3] for sl in qp.slices]))
        np.testing.assert_array_equal(res.normal_forces, qp.normals @ x)
        assert res.check() and res.duals.shape == (qp.C.shape[0],)


def test_warm_start_gives_the_cold_answer_in_fewer_iterations(monkeypatch):
    cs = random_grasp(np.random.default_rng(3))
    loads = [np.r_[0.3 * np.sin(0.05 * i), 0.0, -1.0, 0.0, 0.005 * np.cos(0.05 * i), 0.0] for i in range(40)]
    qps = [build_grasp_force_qp(cs, w) for w in loads]
    with monkeypatch.context() as mp:  # plain cold starts, without the LDP starting point
        mp.setattr(FS, "ldp_start", lambda red: None)
        cold = [solve_grasp_force_qp(q) for q in qps]
    assert all(r.solved for r in cold)
    warm, prev = [], cold[0]
    for q in qps[1:]:
        prev = solve_grasp_force_qp(q, warm_start=prev)
        warm.append(prev)
    for q, c, w in zip(qps[1:], cold[1:], warm, strict=False):
        ref = quadprog_solve(q)
        assert w.solved and w.check()
        assert w.objective == pytest.approx(ref[1], rel=1e-6, abs=1e-9)
        np.testing.assert_allclose(w.x, c.x, atol=1e-6)
    assert sum(r.iterations for r in warm) < sum(r.iterations for r in cold[1:])


def test_warm_start_from_another_shape_or_type_is_refused():
    qps = _problems(4, 8)
    small = next(q for q in qps if q.n == 9)
    big = next(q for q in qps if q.n == 15)
    prev = solve_grasp_force_qp(build_grasp_force_qp(small.contacts, np.r_[0, 0, 0, 0, 0, 0.0]))
    assert prev.solved
    with pytest.raises(InvalidParameter, match="warm_start"):
        solve_grasp_force_qp(big, warm_start=prev)
    with pytest.raises(InvalidParameter, match="warm_start"):
        solve_grasp_force_qp(big, warm_start=prev.x)


@pytest.mark.parametrize("threads", [1, 2])
def test_batch_equals_one_at_a_time(threads):
    qps = _problems(5, 40)
    one = [solve_grasp_force_qp(q) for q in qps]
    many = solve_batch(qps, threads)
    assert [r.status for r in many] == [r.status for r in one]
    assert {"solved", "infeasible"} <= {r.status for r in one}
    for a, b in zip(one, many, strict=False):
        if a.solved:
            assert b.objective == pytest.approx(a.objective, rel=1e-9, abs=1e-12)
            assert b.check()


def test_batch_threads_are_validated():
    with pytest.raises(InvalidParameter, match="num_threads"):
        solve_batch(_problems(6, 1), 0)


def test_ldp_start_is_the_optimum_and_saves_iterations(monkeypatch):
    """The least-distance starting point equals quadprog's optimum (it is the exact
    minimiser of the reduced problem), ProxQP then needs fewer iterations, and an
    inconsistent set of rows is recognised before any ProxQP iteration."""
    qps = _problems(12, 60)
    plain, gaps = [], []
    for qp in qps:
        ref = quadprog_solve(qp)
        red = reduce_equalities(qp)
        start = FS.ldp_start(red)
        if ref is None:
            continue
        assert start is not None and start is not FS.INCONSISTENT
        x = red.x0 + red.Z @ start[0]
        gaps.append(abs(qp.objective_value(x) - ref[1]) / max(1e-9, abs(ref[1])))
        res = solve_grasp_force_qp(qp)
        assert res.solved and res.objective == pytest.approx(ref[1], rel=1e-6, abs=1e-9)
        with monkeypatch.context() as mp:
            mp.setattr(FS, "ldp_start", lambda red: None)
            plain.append((solve_grasp_force_qp(qp).iterations, res.iterations))
    assert max(gaps) < 1e-8 and len(gaps) >= 20
    assert sum(b for _, b in plain) < sum(a for a, _ in plain)
    infeasible = [q for q in qps if quadprog_solve(q) is None and reduce_equalities(q).eq_gap <= 1e-8]
    assert infeasible and all(FS.ldp_start(reduce_equalities(q)) is FS.INCONSISTENT for q in infeasible)
    assert all(solve_grasp_force_qp(q).status == "infeasible" for q in infeasible)


def test_preconditioned_retry_reaches_the_same_optimum():
    for qp in _problems(7, 30):
        ref = solve_grasp_force_qp(qp)
        if not ref.solved or ref.iterations <= 5:
            continue
        res = solve_grasp_force_qp(qp, max_iter=3)  # the first attempt stops; the retry finishes
        assert res.solved and res.iterations > 3
        assert res.objective == pytest.approx(ref.objective, rel=1e-7, abs=1e-10)


def test_kept_solver_gives_the_cold_answers_across_shapes_and_failures():
    rng = np.random.default_rng(9)
    grasps = [random_grasp(rng) for _ in range(4)]  # different contact counts: reduced shapes change
    solver = GraspForceSolver()
    iters_kept, iters_cold, statuses = 0, 0, set()
    for cs in grasps:
        for i in range(15):
            w = np.r_[0.3 * np.sin(0.2 * i), 0.0, -1.0, 0.0, 0.005 * np.cos(0.2 * i), 0.0]
            if i == 7:
                w = w * 400.0  # an infeasible load in the middle of the sequence
            qp = build_grasp_force_qp(cs, w)
            kept, cold = solver.solve(qp), solve_grasp_force_qp(qp)
            statuses.add(cold.status)
            assert kept.status == cold.status, (i, kept.status, cold.status, kept.reason)
            if cold.solved:
                assert kept.check()
                assert kept.objective == pytest.approx(cold.objective, rel=1e-7, abs=1e-10)
                if i not in (7, 8):  # a jump in the load may cost a warm start more than a cold one
                    iters_kept += kept.iterations
                    iters_cold += cold.iterations
    assert "solved" in statuses and "infeasible" in statuses
    assert iters_kept <= iters_cold + 60  # the same starting points: at most one more per solve


def test_kept_solver_settings_are_validated():
    with pytest.raises(InvalidParameter, match="eps_abs"):
        GraspForceSolver(eps_abs=0.0)
    with pytest.raises(InvalidParameter, match="max_iter"):
        GraspForceSolver(max_iter=0)


def test_projected_start_is_the_kkt_point_quadprog_finds(monkeypatch):
    """The start on the full problem (projector onto null(A), one NNLS) is quadprog's optimum with
    multipliers that satisfy the KKT conditions; ProxQP then certifies it on the full problem, and
    the answers equal the elimination path's."""
    qps = _problems(14, 80)
    used = 0
    for qp in qps:
        ref = quadprog_solve(qp)
        st = FS.projected_ldp_start(qp)
        res = solve_grasp_force_qp(qp)
        if ref is None:
            assert res.status == "infeasible"
            continue
        assert res.solved and res.objective == pytest.approx(ref[1], rel=1e-6, abs=1e-9)
        if st is None:
            continue
        used += 1
        # "normal": min Σ f_n + ½ r‖x‖² with r = 1e-6 is a least-distance problem about −g / r, ~1e6
        # away, so the start carries round-off ~1e-16 · 1e6 · |x| (ProxQP removes it); "l2": ~eps
        tol = (1e-7 if qp.objective == "normal" else 1e-10) * max(1.0, np.abs(ref[0]).max())
        np.testing.assert_allclose(st.x, ref[0], atol=tol)
        # KKT: H x + g + Aᵀ y + Cᵀ z = 0, z >= 0 on upper rows (<= 0 on lower), z = 0 off the active rows
        grad = qp.H @ st.x + qp.g + qp.A.T @ st.y + st.C.T @ st.z
        assert np.abs(grad).max() < 1e-9 * max(1.0, np.abs(st.z).max())
        slack_u, slack_l = st.u - st.C @ st.x, st.C @ st.x - st.l
        assert np.all(np.minimum(slack_u, slack_l) > -tol)
        assert np.all(np.where(st.z > 0, np.abs(slack_u), 0.0) < tol)
        assert np.all(np.where(st.z < 0, np.abs(slack_l), 0.0) < tol)
        with monkeypatch.context() as mp:  # the elimination path on the same problem
            mp.setattr(FS, "projected_ldp_start", lambda qp: None)
            other = solve_grasp_force_qp(qp)
        assert other.solved and np.abs(other.x - res.x).max() < 1e-7
    assert used >= 30


def test_projected_start_declines_a_nearly_singular_equality_block():
    """Three nearly collinear contacts: A Aᵀ is close to singular, so the projected start is not
    used (its Cholesky pivots would lose the digits) and the elimination path decides, as quadprog."""
    from fivehand.grasp import Contact

    cs = [
        Contact([0.0, 0.0, 0.0], [0, 1, 0.2], 0.8),
        Contact([0.05, 1e-5, 0.0], [0, -1, 0.2], 0.8),
        Contact([-0.05, 0.0, 1e-5], [0, -1, 0.3], 0.8),
    ]  # the torque about x is barely reachable
    qp = build_grasp_force_qp(cs, np.r_[0.0, 0.0, -1.0, 0.0, 0.0, 0.0])
    piv = np.linalg.cholesky(qp.A @ qp.A.T).diagonal()
    assert piv.min() < FS.PROJECTED_PIVOT_RATIO * piv.max()
    assert FS.projected_ldp_start(qp) is None
    res, ref = solve_grasp_force_qp(qp), quadprog_solve(qp)
    assert (ref is None) == (not res.solved)
    if ref is not None:
        assert res.objective == pytest.approx(ref[1], rel=1e-6, abs=1e-9)

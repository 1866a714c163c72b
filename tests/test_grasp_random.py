"""≥ 200 seeded random spatial grasps against independent references
(linprog force closure, direct ConvexHull ε, quadprog grasp-force QP), and
rigid-motion invariance (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_problems import hull_epsilon, linprog_force_closure, quadprog_solve, random_grasp, reference_wrenches
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from fivehand.grasp import (
    build_grasp_force_qp,
    epsilon_l1,
    force_closure_test,
    primitive_wrenches,
    solve_grasp_force_qp,
)

N_GRASPS = 220


@pytest.fixture(scope="module")
def grasps():
    rng = np.random.default_rng(4242)
    out = []
    for _ in range(N_GRASPS):
        cs = random_grasp(rng)
        w = np.r_[rng.normal(scale=2.0, size=3), rng.normal(scale=0.05, size=3)]
        out.append((cs, w))
    return out


def test_force_closure_and_epsilon_match_references(grasps):
    verdicts = []
    for cs, _ in grasps:
        W = primitive_wrenches(cs, 8)
        np.testing.assert_allclose(W, reference_wrenches(cs, 8), atol=1e-14)
        fc = force_closure_test(W)
        ref, t_star = linprog_force_closure(W)
        assert fc.is_force_closure == ref
        assert (fc.margin > 0) == ref
        assert fc.margin <= max(t_star, 0.0) + 1e-12  # margin is a certificate lower bound on t*
        eps = epsilon_l1(W)
        assert eps == pytest.approx(hull_epsilon(W) if ref else 0.0, rel=1e-9, abs=1e-12)
        verdicts.append(ref)
    # the sample must exercise both answers, or the agreement means little
    assert 30 <= sum(verdicts) <= len(verdicts) - 30


def test_qp_optimum_matches_quadprog_and_constraints_hold(grasps):
    statuses = []
    for i, (cs, w) in enumerate(grasps):
        objective = "l2" if i % 2 == 0 else "normal"
        qp = build_grasp_force_qp(cs, w, objective=objective, min_normal_force=0.1 * (i % 3))
        res = solve_grasp_force_qp(qp)
        ref = quadprog_solve(qp)
        statuses.append(res.status)
        if ref is None:
            assert res.status == "infeasible", (i, res.status)
            assert res.reason and not np.any(np.isfinite(res.x))
            continue
        x_ref, f_ref = ref
        assert res.status == "solved", (i, res.status, res.reason)
        assert res.objective == pytest.approx(f_ref, rel=1e-6, abs=1e-9)
        # the constraints hold to 1e-8 on the answer, checked here from the matrices
        assert np.max(np.abs(qp.A @ res.x - qp.b)) <= 1e-8
        Cx = qp.C @ res.x
        assert np.all(Cx <= qp.u + 1e-8) and np.all(Cx >= qp.l - 1e-8)
        assert res.equilibrium_residual <= 1e-8 and res.cone_margin >= -1e-8
        assert res.check()
        np.testing.assert_allclose(
            res.normal_forces, [f @ c.normal for f, c in zip(res.forces, cs, strict=False)], atol=1e-12
        )
    assert statuses.count("solved") >= 80 and statuses.count("infeasible") >= 10


def test_joint_torque_bounds_are_enforced():
    rng = np.random.default_rng(7)
    for _ in range(20):
        cs = random_grasp(rng)
        m = len(cs)
        J = rng.normal(scale=0.05, size=(3 * m, 4 * m))
        w = np.r_[0, 0, -1.0, 0, 0, 0]
        free = solve_grasp_force_qp(build_grasp_force_qp(cs, w))
        if not free.solved:
            continue
        tau_free = np.max(np.abs(J.T @ free.x))
        qp = build_grasp_force_qp(cs, w, jacobian=J, tau_max=0.9 * tau_free)
        res = solve_grasp_force_qp(qp)
        ref = quadprog_solve(qp)
        assert (ref is None) == (res.status == "infeasible")
        if ref is not None:
            assert np.max(np.abs(J.T @ res.x)) <= 0.9 * tau_free + 1e-8
            assert res.objective == pytest.approx(ref[1], rel=1e-6)


def _moved(cs, R, t):
    return [c.moved(R, t) for c in cs]


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    angle=st.floats(-np.pi, np.pi),
    shift=st.lists(st.floats(-0.5, 0.5), min_size=3, max_size=3),
)
def test_rigid_motion_about_z_with_c_moved_along(seed, angle, shift):
    """A rotation about z keeps the tangent-basis rule equivariant, so everything must match."""
    rng = np.random.default_rng(seed)
    cs = random_grasp(rng)
    assume(all(abs(ct.normal[2]) <= 0.9 for ct in cs))  # the e = e_z branch of the basis rule
    R = Rotation.from_rotvec([0.0, 0.0, angle]).as_matrix()
    t = np.asarray(shift)
    c = np.array([0.003, -0.002, 0.001])
    moved, c_moved = _moved(cs, R, t), R @ c + t
    W = primitive_wrenches(cs, 8, c)
    Wm = primitive_wrenches(moved, 8, c_moved)
    np.testing.assert_allclose(Wm, np.hstack([W[:, :3] @ R.T, W[:, 3:] @ R.T]), atol=1e-12)
    a, b = force_closure_test(W), force_closure_test(Wm)
    assert a.is_force_closure == b.is_force_closure and a.rank == b.rank
    assert epsilon_l1(Wm) == pytest.approx(epsilon_l1(W), rel=1e-7, abs=1e-12)
    w = np.r_[0.0, 0.0, -1.0, 0.0, 0.0, 0.01]
    r0 = solve_grasp_force_qp(build_grasp_force_qp(cs, w, center=c))
    r1 = solve_grasp_force_qp(build_grasp_force_qp(moved, np.r_[R @ w[:3], R @ w[3:]], center=c_moved))
    assert r0.status == r1.status
    if r0.solved:
        np.testing.assert_allclose(r1.forces, r0.forces @ R.T, atol=1e-6)
        assert r1.objective == pytest.approx(r0.objective, rel=1e-6)


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    rotvec=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    shift=st.lists(st.floats(-0.5, 0.5), min_size=3, max_size=3),
)
def test_rigid_motion_general(seed, rotvec, shift):
    """Any rigid motion: the moved grasp's wrenches are the rotated wrenches up to the
    pyramid's spin about each normal, so force closure of the (finely discretised) grasp
    is unchanged and ε moves by no more than the discretisation allows."""
    rng = np.random.default_rng(seed)
    cs = random_grasp(rng)
    R = Rotation.from_rotvec(rotvec).as_matrix()
    t = np.asarray(shift)
    c = np.zeros(3)
    moved = _moved(cs, R, t)
    W = primitive_wrenches(cs, 8, c, 0.05)
    W_rot = np.hstack([W[:, :3] @ R.T, W[:, 3:] @ R.T])
    # the hull test itself is exactly invariant
    assert force_closure_test(W_rot).is_force_closure == force_closure_test(W).is_force_closure
    assert epsilon_l1(W_rot) == pytest.approx(epsilon_l1(W), rel=1e-7, abs=1e-12)
    # the moved grasp: its 8-pyramids are the rotated ones spun about each normal, so both
    # contain the inscribed 24-pyramid of the μ·cos(π/8) cone and lie inside the 24-pyramid
    # circumscribing the μ cone; ε is monotone under inclusion, which sandwiches both values
    e0, e1 = epsilon_l1(W), epsilon_l1(primitive_wrenches(moved, 8, R @ c + t, 0.05))
    inner = [type(ct)(ct.position, ct.normal, ct.mu * np.cos(np.pi / 8)) for ct in cs]
    outer = [type(ct)(ct.position, ct.normal, ct.mu / np.cos(np.pi / 24)) for ct in cs]
    e_in = epsilon_l1(primitive_wrenches(inner, 24, c, 0.05))
    e_out = epsilon_l1(primitive_wrenches(outer, 24, c, 0.05))
    for e in (e0, e1):
        assert e_in - 1e-12 <= e <= e_out + 1e-12

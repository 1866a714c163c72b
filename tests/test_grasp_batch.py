"""The array path (fivehand.grasp.vectorised) against the per-grasp path and independent
references: scipy linprog for the verdict, ConvexHull on the wrenches written from the
definition for ε, on random grasps and on degenerate ones (coplanar, duplicated, two
contacts in 3-D, all at one point); and the vectorised QP builder against a QP written
contact by contact from the definitions."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from grasp_problems import hull_epsilon, linprog_force_closure, reference_qp, reference_wrenches

from fivehand._util.errors import InvalidParameter
from fivehand.grasp import Contact, build_grasp_force_qp, force_closure, grasp_quality, primitive_wrenches
from fivehand.grasp import vectorised as B
from fivehand.grasp.vectorised import BatchClosure, batch_force_closure, batch_wrenches


def _random_arrays(rng, N, m, zero_mu=0.0):
    P = rng.normal(size=(N, m, 3))
    P /= np.linalg.norm(P, axis=2)[..., None]
    P *= 0.05 * rng.uniform(0.6, 1.4, size=(N, m, 1))
    Nn = -P / np.linalg.norm(P, axis=2)[..., None] + 0.4 * rng.normal(size=(N, m, 3))
    mu = rng.uniform(0.1, 1.0, size=(N, m))
    mu[rng.random((N, m)) < zero_mu] = 0.0
    return P, Nn, mu


def _contacts(P, Nn, mu):
    return [Contact(p, n, u) for p, n, u in zip(P, Nn, mu, strict=False)]


def _agree_with_references(P, Nn, mu, res, margin_too=True):
    """Each grasp: the batch verdict and rank equal the per-grasp path's and linprog's,
    ε equals ConvexHull on the definition's wrenches."""
    W = batch_wrenches(P, Nn, mu)
    verdicts = []
    for i in range(len(P)):
        cs = _contacts(P[i], Nn[i], mu[i])
        Wref = reference_wrenches(cs, 8)  # drops nothing: a μ = 0 contact gives k copies of n
        np.testing.assert_allclose(W[i], Wref, atol=1e-14)
        one = force_closure(cs)
        lp, _ = linprog_force_closure(Wref)
        assert res.force_closure[i] == one.is_force_closure == lp, i
        assert res.rank[i] == one.rank == np.linalg.matrix_rank(Wref, tol=1e-9 * np.linalg.norm(Wref, 2))
        if margin_too:
            assert res.margin[i] == pytest.approx(one.margin, rel=1e-9, abs=1e-15)
        if res.epsilon_l1 is not None:
            ref = hull_epsilon(Wref) if lp else 0.0
            assert res.epsilon_l1[i] == pytest.approx(ref, rel=1e-9, abs=1e-12)
        verdicts.append(lp)
    return verdicts


def test_random_grasps_agree_with_per_grasp_path_linprog_and_hull():
    rng = np.random.default_rng(14)
    verdicts = []
    for m in (3, 4, 5, 6):
        P, Nn, mu = _random_arrays(rng, 25, m)
        res = batch_force_closure(P, Nn, mu, epsilon=True)
        assert res.check() and len(res) == 25 and res.dim == 6
        verdicts += _agree_with_references(P, Nn, mu, res)
    assert 20 <= sum(verdicts) <= len(verdicts) - 20  # both answers are exercised


def test_frictionless_contacts_in_a_batch():
    rng = np.random.default_rng(15)
    P, Nn, mu = _random_arrays(rng, 40, 6, zero_mu=0.3)
    res = batch_force_closure(P, Nn, mu, epsilon=True)
    # a frictionless contact gives k copies of n here and one row per grasp: the margin can differ
    _agree_with_references(P, Nn, mu, res, margin_too=False)


def _degenerate_grasps(rng):
    """(name, positions (m, 3), normals (m, 3), μ (m,), force closure possible?)"""
    out = []
    for _ in range(6):
        P = np.c_[rng.normal(size=(4, 2)) * 0.05, np.zeros(4)]  # coplanar, normals in the plane
        Nn = np.c_[-P[:, :2] + 0.01 * rng.normal(size=(4, 2)), np.zeros(4)]
        out.append(("coplanar frictionless", P, Nn, np.zeros(4), False))
        out.append(("coplanar with friction", P, Nn, np.full(4, 0.5), None))
        p = rng.normal(size=3) * 0.05
        out.append(("one contact duplicated", np.tile(p, (5, 1)), np.tile(-p, (5, 1)), np.full(5, 0.8), False))
        q = rng.normal(size=3) * 0.05
        out.append(("two antipodal contacts", np.array([q, -q]), np.array([-q, q]), np.full(2, 0.9), False))
        two = rng.normal(size=(2, 3)) * 0.05
        out.append(("two contacts in 3-D", two, -two + 0.02 * rng.normal(size=(2, 3)), np.full(2, 1.0), False))
        out.append(("all contacts at one point", np.zeros((4, 3)), rng.normal(size=(4, 3)), np.full(4, 0.7), False))
    return out


def test_degenerate_grasps_are_not_force_closure_in_both_paths():
    rng = np.random.default_rng(16)
    for name, P, Nn, mu, possible in _degenerate_grasps(rng):
        res = batch_force_closure(P[None], Nn[None], mu[None], epsilon=True)
        assert res.check()
        _agree_with_references(P[None], Nn[None], mu[None], res)
        if possible is False:
            assert not res.force_closure[0] and res.margin[0] == 0.0 and res.epsilon_l1[0] == 0.0, name
            assert res.rank[0] < 6 or name == "two contacts in 3-D"


def test_planar_batch_equals_per_grasp_path():
    rng = np.random.default_rng(17)
    P = rng.normal(size=(60, 4, 2)) * 0.05
    Nn = -P + 0.02 * rng.normal(size=(60, 4, 2))
    mu = rng.uniform(0.0, 0.6, size=(60, 4))
    res = batch_force_closure(P, Nn, mu, epsilon=True)
    assert res.dim == 3 and res.check()
    W = batch_wrenches(P, Nn, mu)
    for i in range(60):
        cs = _contacts(P[i], Nn[i], mu[i])
        q = grasp_quality(cs)
        lp, _ = linprog_force_closure(W[i])
        assert res.force_closure[i] == q.force_closure == lp
        assert res.rank[i] == q.rank
        assert res.epsilon_l1[i] == pytest.approx(hull_epsilon(W[i]) if lp else 0.0, rel=1e-9, abs=1e-12)
    assert 5 <= res.force_closure.sum() <= 55


def test_epsilon_in_the_callers_convention():
    rng = np.random.default_rng(18)
    P, Nn, mu = _random_arrays(rng, 30, 5)
    c = np.array([0.004, -0.003, 0.01])
    res = batch_force_closure(P, Nn, mu, epsilon=True, center=c, torque_length=0.08)
    W = batch_wrenches(P, Nn, mu, center=c, torque_length=0.08)
    for i in range(30):
        ref = hull_epsilon(W[i]) if linprog_force_closure(W[i])[0] else 0.0
        assert res.epsilon_l1[i] == pytest.approx(ref, rel=1e-9, abs=1e-12)
        np.testing.assert_allclose(W[i], primitive_wrenches(_contacts(P[i], Nn[i], mu[i]), 8, c, 0.08), atol=1e-14)


def test_chunks_give_the_same_answers(monkeypatch):
    rng = np.random.default_rng(19)
    P, Nn, mu = _random_arrays(rng, 50, 5)
    whole = batch_force_closure(P, Nn, mu, epsilon=True)
    monkeypatch.setattr(B, "CHUNK_ENTRIES", 5 * 8 * 6 * 7)  # 7 grasps at a time
    parts = batch_force_closure(P, Nn, mu, epsilon=True)
    for f in ("force_closure", "margin", "rank", "epsilon_l1"):
        np.testing.assert_array_equal(getattr(whole, f), getattr(parts, f))


def test_empty_batch_and_read_only_result():
    res = batch_force_closure(np.zeros((0, 4, 3)), np.ones((0, 4, 3)), 0.5, epsilon=True)
    assert len(res) == 0 and res.check()
    res = batch_force_closure(*_random_arrays(np.random.default_rng(1), 3, 4))
    with pytest.raises(ValueError):
        res.force_closure[0] = True


@pytest.mark.parametrize("k", [2, 65, 2**63, 3.0, True, "8"])
def test_friction_edges_outside_the_range_is_refused_everywhere(k):
    P, Nn, mu = _random_arrays(np.random.default_rng(2), 2, 4)
    cs = _contacts(P[0], Nn[0], mu[0])
    for call in (
        lambda: batch_force_closure(P, Nn, mu, k),
        lambda: force_closure(cs, k),
        lambda: primitive_wrenches(cs, k),
        lambda: build_grasp_force_qp(cs, friction_edges=k),
    ):
        with pytest.raises(InvalidParameter, match=r"friction_edges.*\[3, 64\]"):
            call()


def test_bad_arrays_are_named_by_entry():
    P, Nn, mu = _random_arrays(np.random.default_rng(3), 4, 3)
    cases = []
    N0 = Nn.copy()
    N0[1, 2] = 0.0
    cases.append(((P, N0, mu), "normals[1, 2]"))
    Pf = P.copy()
    Pf[2, 0, 1] = 11.0
    cases.append(((Pf, Nn, mu), "positions[2, 0]"))
    Pn = P.copy()
    Pn[0, 1, 2] = np.nan
    cases.append(((Pn, Nn, mu), "positions[0, 1, 2]"))
    m2 = mu.copy()
    m2[3, 1] = -0.1
    cases.append(((P, Nn, m2), "mu[3, 1]"))
    cases.append(((P, Nn, 10.5), "mu[0, 0]"))
    cases.append(((P[:, :, :1], Nn[:, :, :1], mu), "positions"))
    cases.append(((P, Nn[:, :2], mu), "normals"))
    cases.append(((P, Nn, mu[:, :2]), "mu"))
    big = np.zeros((1, 201, 3))
    cases.append(((big, big + 1.0, 0.5), "positions"))
    for args, name in cases:
        with pytest.raises(InvalidParameter) as info:
            batch_force_closure(*args)
        assert info.value.name == name, (info.value.name, name)


def test_huge_normals_are_directions_without_numpy_warnings():
    P, Nn, mu = _random_arrays(np.random.default_rng(4), 5, 4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = batch_force_closure(P, Nn * 1e300, mu, epsilon=True)
        b = batch_force_closure(P, Nn * 1e-300, mu, epsilon=True)
        c = Contact([0.01, 0.0, 0.0], [1e200, 1e200, 0.0])
    np.testing.assert_array_equal(a.force_closure, b.force_closure)
    np.testing.assert_allclose(a.epsilon_l1, b.epsilon_l1, rtol=1e-12)
    np.testing.assert_allclose(c.normal, [2**-0.5, 2**-0.5, 0.0], rtol=1e-15)


def test_batch_closure_validates_itself():
    with pytest.raises(InvalidParameter):
        BatchClosure(np.zeros(3, bool), np.zeros(2), np.zeros(3, int), None, 6)
    bad = BatchClosure(np.array([True]), np.array([0.0]), np.array([6]), None, 6)
    assert not bad.check()


# --- the vectorised QP builder against the QP written contact by contact -------------------


@pytest.mark.parametrize("planar", [False, True])
def test_qp_builder_equals_the_definition_for_mixed_models(planar):
    rng = np.random.default_rng(21 + planar)
    d = 2 if planar else 3
    models = ["fpc", "pcwf"] if planar else ["fpc", "pcwf", "sfc"]
    for _ in range(40):
        m = int(rng.integers(1, 6))
        cs = [
            Contact(
                rng.normal(size=d) * 0.05,
                rng.normal(size=d),
                float(rng.uniform(0.0, 1.0)),
                str(rng.choice(models)),
                float(rng.uniform(0.0, 0.01)),
            )
            for _ in range(m)
        ]
        k = int(rng.integers(3, 10))
        c = rng.normal(size=d) * 0.02
        w = rng.normal(size=3 if planar else 6)
        qp = build_grasp_force_qp(cs, w, friction_edges=k, center=c, min_normal_force=0.1, max_normal_force=4.0)
        G, T, C, lo, u = reference_qp(cs, w, c, k, 0.1, 4.0)
        np.testing.assert_allclose(qp.G, G, atol=1e-15)
        np.testing.assert_allclose(qp.C[: len(C)], C, atol=1e-15)
        np.testing.assert_array_equal(qp.l, lo)
        np.testing.assert_array_equal(qp.u, u)
        np.testing.assert_array_equal(qp.H, np.eye(qp.n))
        # A x = b has exactly the solutions of G x = −w with the frictionless tangents at 0
        ref_A, ref_b = np.vstack([G, T]), np.r_[-w, np.zeros(len(T))]
        assert np.linalg.matrix_rank(qp.A) == np.linalg.matrix_rank(ref_A)
        x = np.linalg.lstsq(ref_A, ref_b, rcond=None)[0]
        if np.abs(ref_A @ x - ref_b).max() < 1e-12:
            assert np.abs(qp.A @ x - qp.b).max() < 1e-9
            N = np.linalg.svd(ref_A)[2][np.linalg.matrix_rank(ref_A) :]  # null space of the reference
            assert np.abs(qp.A @ N.T).max() < 1e-9 if N.size else True


def test_plain_spatial_builder_equals_the_definition_and_the_general_path(monkeypatch):
    """Hard fingers in 3-D without joint torques take the one-product builder: the same QP as the
    definition written contact by contact, and as the general construction, for either tangent
    rule (|n_z| > 0.9 or not), any torque reference, objective, normal-force bounds and k."""
    import fivehand.grasp.force.problem as FQ

    rng = np.random.default_rng(33)
    taken = 0
    for it in range(60):
        m = int(rng.integers(1, 9))
        N = rng.normal(size=(m, 3))
        if it % 3 == 0:  # some normals within 25° of ±z: the e_x tangent rule for those
            N[: m // 2 + 1] = [0.1, -0.2, 1.0] * np.sign(rng.normal(size=(m // 2 + 1, 1)))
        cs = [Contact(rng.normal(size=3) * 0.05, nn, float(rng.uniform(0.05, 1.5))) for nn in N]
        k = int(rng.integers(3, 13))
        c = None if it % 2 else rng.normal(size=3) * 0.02
        w = rng.normal(size=6)
        bounds = ({}, {"min_normal_force": 0.2}, {"max_normal_force": 5.0})[it % 3]
        objective = ("l2", "normal")[(it // 2) % 2]
        kw = dict(friction_edges=k, center=c, objective=objective, **bounds)
        qp = build_grasp_force_qp(cs, w, **kw)
        taken += (
            FQ._build_plain(
                cs, w, k, c, objective, 1e-6, bounds.get("min_normal_force", 0.0), bounds.get("max_normal_force")
            )
            is not None
        )
        G, T, C, lo, u = reference_qp(
            cs,
            w,
            np.zeros(3) if c is None else c,
            k,
            bounds.get("min_normal_force", 0.0),
            bounds.get("max_normal_force", np.inf),
        )
        np.testing.assert_allclose(qp.G, G, atol=1e-15)
        np.testing.assert_allclose(qp.C, C, atol=1e-15)
        np.testing.assert_array_equal(qp.l, lo)
        np.testing.assert_array_equal(qp.u, u)
        x = np.linalg.lstsq(G, -w, rcond=None)[0]  # A x = b: the same solutions as G x = −w
        assert np.linalg.matrix_rank(qp.A) == np.linalg.matrix_rank(G)
        if np.abs(G @ x + w).max() < 1e-12:
            assert np.abs(qp.A @ x - qp.b).max() < 1e-9
            Zr = np.linalg.svd(G)[2][np.linalg.matrix_rank(G) :]
            assert np.abs(qp.A @ Zr.T).max() < 1e-9 if Zr.size else True
        with monkeypatch.context() as mp:  # the general construction, on the same input
            mp.setattr(FQ, "_build_plain", lambda *a: None)
            ref = build_grasp_force_qp(cs, w, **kw)
        for name in ("H", "g", "A", "b", "C", "normals", "G", "reference", "kept_rows"):
            np.testing.assert_allclose(getattr(qp, name), getattr(ref, name), rtol=0, atol=1e-15, err_msg=name)
        np.testing.assert_array_equal(qp.l, ref.l)
        np.testing.assert_array_equal(qp.u, ref.u)
        assert (qp.length, qp.blocks, qp.slices, qp.force_scale) == (
            ref.length,
            ref.blocks,
            ref.slices,
            ref.force_scale,
        )
    assert taken == 60

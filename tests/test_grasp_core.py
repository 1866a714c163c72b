"""Grasp core against independent values: the tetrahedron ε of docs/conventions.md,
textbook special cases, and input validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from grasp_problems import reference_wrenches, tetrahedron

from fivehand._util.errors import FivehandError, InvalidParameter
from fivehand.grasp import (
    Contact,
    build_grasp_force_qp,
    cone_edges,
    cone_faces,
    epsilon_l1,
    epsilon_linf,
    force_closure,
    force_closure_test,
    grasp_matrix,
    grasp_quality,
    gws_volume,
    primitive_wrenches,
    solve_grasp_force_qp,
    tangent_basis,
)

# --- the worked numbers of docs/conventions.md -------------------------------------------


@pytest.mark.parametrize("rho, expected", [(1.0, 0.018258), (0.05, 0.343027)])
def test_tetrahedron_epsilon(rho, expected):
    W = primitive_wrenches(tetrahedron(0.5), 8, center=np.zeros(3), torque_length_m=rho)
    assert epsilon_l1(W) == pytest.approx(expected, abs=5e-7)


def test_tetrahedron_default_rho_is_sphere_radius():
    W = primitive_wrenches(tetrahedron(0.5), 8)
    assert epsilon_l1(W) == pytest.approx(0.343027, abs=5e-7)


@pytest.mark.parametrize("rho", [1.0, 0.05])
def test_unit_normalised_edges_shrink_epsilon_by_sqrt_1_plus_mu2(rho):
    W = primitive_wrenches(tetrahedron(0.5), 8, torque_length_m=rho)
    Wn = W / np.linalg.norm(W[:, :3], axis=1)[:, None]
    assert epsilon_l1(W) / epsilon_l1(Wn) == pytest.approx(math.sqrt(1.25), rel=1e-9)


def test_wrenches_match_definition():
    cs = tetrahedron(0.4)
    c = np.array([0.01, -0.02, 0.005])
    np.testing.assert_allclose(primitive_wrenches(cs, 6, c, 0.07), reference_wrenches(cs, 6, c, 0.07), atol=1e-15)


# --- friction pyramid ----------------------------------------------------------------------


@pytest.mark.parametrize("n", [[0, 0, 1], [0.3, -0.2, 0.93], [1, 0, 0], [0.6, 0.8, 0]])
def test_tangent_basis_is_right_handed_orthonormal(n):
    n = np.asarray(n, float) / np.linalg.norm(n)
    t1, t2 = tangent_basis(n)
    np.testing.assert_allclose(np.array([t1, t2, n]) @ np.array([t1, t2, n]).T, np.eye(3), atol=1e-15)
    assert np.dot(np.cross(t1, t2), n) == pytest.approx(1.0)


@pytest.mark.parametrize("k", [3, 4, 8, 13])
def test_edges_lie_on_cone_and_on_faces(k):
    n = np.array([0.2, 0.3, -0.9])
    n /= np.linalg.norm(n)
    mu = 0.7
    E = cone_edges(n, mu, k)
    np.testing.assert_allclose(E @ n, 1.0)
    np.testing.assert_allclose(np.linalg.norm(E - np.outer(E @ n, n), axis=1), mu)
    A = cone_faces(n, mu, k)
    # every edge is inside every face inequality and on exactly two faces
    AE = A @ E.T
    assert np.all(AE <= 1e-12)
    assert np.all(np.sum(np.abs(AE) < 1e-12, axis=0) == 2)


def test_planar_cone_is_exact():
    n = np.array([1.0, 0.0])
    E = cone_edges(n, 0.25)
    np.testing.assert_allclose(E, [[1, 0.25], [1, -0.25]])
    np.testing.assert_allclose(cone_faces(n, 0.25) @ np.array([1.0, 0.25]), [0.0, -0.5])


# --- textbook cases ------------------------------------------------------------------------


def test_three_frictionless_contacts_in_3d_never_force_closure(rng):
    for _ in range(50):
        P = rng.normal(size=(3, 3))
        cs = [Contact(p, -p + 0.3 * rng.normal(size=3), 0.8, "fpc") for p in P]
        res = force_closure(cs)
        assert not res.is_force_closure
        assert res.rank <= 3 and res.margin == 0.0
        assert epsilon_l1(primitive_wrenches(cs)) == 0.0


def test_two_antipodal_hard_contacts_not_force_closure_soft_can_be():
    P = [[0.04, 0, 0], [-0.04, 0, 0]]
    hard = [Contact(p, -np.asarray(p), 0.5, "pcwf") for p in P]
    res = force_closure(hard)
    assert not res.is_force_closure
    assert res.rank == 5  # no torque about the contact axis
    soft = [Contact(p, -np.asarray(p), 0.5, "sfc", gamma=0.01) for p in P]
    res = force_closure(soft)
    assert res.is_force_closure and res.rank == 6 and res.margin > 0
    assert epsilon_l1(primitive_wrenches(soft)) > 0
    assert epsilon_l1(primitive_wrenches(hard)) == 0.0


def test_planar_two_face_hold_needs_w_over_2mu_per_face():
    W_obj, mu = 0.98, 0.25
    cs = [Contact([-0.05, 0.0], [1, 0], mu), Contact([0.05, 0.0], [-1, 0], mu)]
    res = solve_grasp_force_qp(build_grasp_force_qp(cs, [0.0, -W_obj, 0.0], objective="normal"))
    assert res.solved and res.check()
    np.testing.assert_allclose(res.normal_forces, W_obj / (2 * mu), rtol=1e-6)
    assert res.total_normal_force == pytest.approx(3.92, rel=1e-6)
    # a hair less normal force cannot hold it
    tight = build_grasp_force_qp(cs, [0.0, -W_obj, 0.0], max_normal_force=W_obj / (2 * mu) * (1 - 1e-4))
    bad = solve_grasp_force_qp(tight)
    assert bad.status == "infeasible" and "friction" in bad.reason


def test_degenerate_sets_are_not_force_closure():
    assert not force_closure_test(np.zeros((0, 6)))
    assert not force_closure_test(np.zeros((10, 6)))
    flat = np.random.default_rng(1).normal(size=(30, 6))
    flat[:, 5] = 0.0
    r = force_closure_test(flat)
    assert not r and r.rank == 5
    assert epsilon_l1(flat) == 0.0 and gws_volume(flat) == 0.0


def test_simplex_margin_is_known():
    # the d+1 vertices of a regular simplex centred at the origin: λ = 1/(d+1) exactly
    d = 3
    V = np.vstack([np.eye(d), -np.ones(d) / d])
    V -= V.mean(axis=0)
    r = force_closure_test(V)
    assert r.is_force_closure and r.margin == pytest.approx(1 / (d + 1))
    assert not force_closure_test(V[:-1])


def test_epsilon_linf_equals_direct_minkowski_hull():
    from itertools import product

    from grasp_problems import hull_epsilon

    cs = tetrahedron(0.6)
    W = primitive_wrenches(cs, 4)
    groups = [W[4 * i : 4 * i + 4] for i in range(4)]
    S = np.array([sum(g) for g in product(*groups)])
    e = epsilon_linf(cs, 4)
    assert e > 0
    assert e == pytest.approx(hull_epsilon(S), rel=1e-9)
    assert epsilon_linf(tetrahedron(0.6, "fpc"), 4) == 0.0  # 4 frictionless: not force closure -> 0


def test_grasp_quality_bundle():
    q = grasp_quality(tetrahedron(0.5), 8)
    assert q.force_closure and q.rank == 6
    assert q.epsilon_l1 == pytest.approx(0.343027, abs=5e-7)
    assert q.volume == pytest.approx(gws_volume(primitive_wrenches(tetrahedron(0.5))))


def test_grasp_matrix_maps_forces_to_wrench():
    cs = tetrahedron(0.5)
    f = np.random.default_rng(3).normal(size=12)
    G = grasp_matrix(cs, center=[0.01, 0, 0])
    F = f.reshape(4, 3)
    expected = np.r_[F.sum(0), sum(np.cross(ct.position - [0.01, 0, 0], fi) for ct, fi in zip(cs, F, strict=False))]
    np.testing.assert_allclose(G @ f, expected, atol=1e-15)


# --- validation at the boundary -----------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(position=[0, 0, 0], normal=[0, 0, 0]), "normal"),
        (dict(position=[0, 0, 0], normal=[0, 0, 1], mu=-0.1), "mu"),
        (dict(position=[0, float("nan"), 0], normal=[0, 0, 1]), "position[1]"),
        (dict(position=[0, 0], normal=[0, 0, 1]), "normal"),
        (dict(position=[0, 0, 0, 0], normal=[0, 0, 1]), "position"),
        (dict(position=[0, 0, 0], normal=[0, 0, 1], model="soft"), "model"),
        (dict(position=[0, 0], normal=[0, 1], model="sfc"), "model"),
        (dict(position=[0, "x", 0], normal=[0, 0, 1]), "position[1]"),
    ],
)
def test_contact_rejects_bad_input(kwargs, field):
    with pytest.raises(InvalidParameter) as info:
        Contact(**kwargs)
    assert info.value.name == field
    assert isinstance(info.value, FivehandError)


def test_qp_builder_rejects_bad_input():
    cs = tetrahedron()
    with pytest.raises(InvalidParameter, match="external_wrench"):
        build_grasp_force_qp(cs, [0, 0, 1])
    with pytest.raises(InvalidParameter, match="max_normal_force"):
        build_grasp_force_qp(cs, min_normal_force=2.0, max_normal_force=1.0)
    with pytest.raises(InvalidParameter, match="friction_edges"):
        build_grasp_force_qp(cs, friction_edges=2)
    with pytest.raises(InvalidParameter, match="jacobian"):
        build_grasp_force_qp(cs, jacobian=np.zeros((11, 4)), tau_max=1.0)
    with pytest.raises(InvalidParameter, match="tau_max"):
        build_grasp_force_qp(cs, jacobian=np.zeros((12, 4)), tau_max=[1, 2])
    with pytest.raises(InvalidParameter, match="contacts"):
        build_grasp_force_qp([Contact([0, 0], [1, 0]), Contact([0, 0, 0], [1, 0, 0])])

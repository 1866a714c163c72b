"""Verdicts independent of units, scale and placement (hypothesis), the documented
limits refused by name, and the budgets of the grasp-force QP (the hostile case of
tests/data/hostile/ included)."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from grasp_problems import (
    hull_epsilon,
    linprog_force_closure,
    quadprog_solve,
    random_grasp,
    reference_qp,
    reference_wrenches,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from fivehand._util.errors import InvalidParameter
from fivehand.document.analyze import analysis_spec
from fivehand.document.grasp import Grasp
from fivehand.grasp import (
    Contact,
    build_grasp_force_qp,
    epsilon_l1,
    epsilon_linf,
    force_closure,
    force_closure_test,
    grasp_quality,
    make_contacts,
    primitive_wrenches,
    solve_grasp_force_qp,
)
from fivehand.grasp.analysis import analyze_grasp
from fivehand.grasp.force import proxqp as PQ
from fivehand.grasp.force import solve as SV
from fivehand.grasp.force import starts as ST


def parse_grasp(data):
    """The analysis problem of a (bare-contact) grasp document, as `fivehand analyze` reads it."""
    return analysis_spec(Grasp.from_dict(data))


HOSTILE = Path(__file__).resolve().parent / "data" / "hostile"


def _copy(cs, s, t):
    return [Contact(s * c.position + t, c.normal, c.mu, c.model, c.gamma) for c in cs]


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1), log_s=st.floats(-9.0, 1.5), t=st.lists(st.floats(-5.0, 5.0), min_size=3, max_size=3)
)
def test_scaled_and_translated_copies_keep_the_lp_verdict(seed, log_s, t):
    """A copy scaled by s (1e-9 to 30 times a 5 cm grasp) and moved by t (within ±10 m) has
    the verdict and rank that linprog gives the original at its nominal scale."""
    rng = np.random.default_rng(seed)
    cs = random_grasp(rng)
    s, t = 10.0**log_s, np.asarray(t)
    moved = _copy(cs, s, t)
    lp, t_star = linprog_force_closure(reference_wrenches(cs, 8))
    a, b = force_closure(cs), force_closure(moved)
    assert a.is_force_closure == b.is_force_closure == lp
    assert a.rank == b.rank
    # values (not verdicts) carry the round-off of the moved coordinates, ~1e-16 |t| / size
    # (qhull amplifies it: up to a few hundred ulps of the moved coordinates)
    rel = 1e-7 + 1e-12 * (1.0 + np.abs(t).max()) / s
    # the margin is a certificate's, not unique: only its bounds are invariant
    assert (b.margin > 0.0) == lp and b.margin <= max(t_star, 0.0) * (1 + rel) + 1e-12
    # the torque reference and ρ move with the grasp: ε is the same number
    qa = grasp_quality(cs, 8, np.zeros(3), 0.05)
    qb = grasp_quality(moved, 8, t, 0.05 * s)
    assert qb.force_closure == lp and qb.epsilon_l1 == pytest.approx(qa.epsilon_l1, rel=rel, abs=1e-12)


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    log_rho=st.floats(-12.0, 9.0),
    c=st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3),
)
def test_torque_length_and_reference_do_not_change_the_verdict(seed, log_rho, c):
    """ρ anywhere in [1e-12, 1e9] m and a torque reference anywhere within ±10 m: the
    verdict stays the LP's of the nominal wrenches; the wrench-array test agrees too."""
    rng = np.random.default_rng(seed)
    cs = random_grasp(rng)
    lp, _ = linprog_force_closure(reference_wrenches(cs, 8))
    rho, c = 10.0**log_rho, np.asarray(c)
    assert force_closure(cs, 8, c, rho).is_force_closure == lp
    q = grasp_quality(cs, 8, c, rho)
    assert q.force_closure == lp and q.rank == force_closure(cs).rank
    assert (q.epsilon_l1 > 0.0) == lp
    W = primitive_wrenches(cs, 8, np.zeros(3), rho)  # ρ alone is a column scaling
    assert force_closure_test(W).is_force_closure == lp


def test_epsilon_under_the_mapping_equals_a_direct_hull():
    """ε for an unusual ρ and a far reference, computed on the normalised wrenches and
    mapped back, equals ConvexHull on the caller's wrenches where qhull can take them."""
    rng = np.random.default_rng(31)
    done = 0
    while done < 8:
        cs = random_grasp(rng)
        if not force_closure(cs):
            continue
        for c, rho in ((np.array([0.3, -0.2, 0.1]), 1e-3), (np.array([2.0, 1.0, -3.0]), 40.0), (None, 1.0)):
            W = reference_wrenches(cs, 8, c, rho)
            assert grasp_quality(cs, 8, c, rho).epsilon_l1 == pytest.approx(hull_epsilon(W), rel=1e-7)
            assert epsilon_l1(W) == pytest.approx(hull_epsilon(W), rel=1e-7)
        done += 1


@settings(max_examples=20, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1), log_s=st.floats(-4.0, 1.5), t=st.lists(st.floats(-7.0, 7.0), min_size=3, max_size=3)
)
def test_qp_forces_do_not_depend_on_scale_or_placement(seed, log_s, t):
    """The same grasp scaled by s and moved by t, holding the same load expressed about the
    moved reference point (torques scale with s), needs the same forces: same status,
    forces within 1e-6 of each other and of quadprog on the nominal problem."""
    rng = np.random.default_rng(seed)
    cs = random_grasp(rng)
    s, t = 10.0**log_s, np.asarray(t)
    w = np.r_[0.0, 0.0, -2.0, 0.01, -0.02, 0.0]
    nominal = build_grasp_force_qp(cs, w)
    moved = build_grasp_force_qp(_copy(cs, s, t), np.r_[w[:3], s * w[3:]], center=t)
    a, b = solve_grasp_force_qp(nominal), solve_grasp_force_qp(moved)
    ref = quadprog_solve(nominal)
    assert a.status == b.status == ("infeasible" if ref is None else "solved")
    if ref is not None:
        np.testing.assert_allclose(b.forces, a.forces, atol=1e-6)
        assert b.objective == pytest.approx(ref[1], rel=1e-6, abs=1e-9)
        assert b.equilibrium_residual <= 1e-7 * max(1.0, s)


def test_far_reference_within_limits_is_solved_and_beyond_is_refused():
    cs = random_grasp(np.random.default_rng(5))
    while not solve_grasp_force_qp(build_grasp_force_qp(cs, [0, 0, -1.0, 0, 0, 0])).solved:
        cs = random_grasp(np.random.default_rng(len(cs)))
    c = np.array([9.9, -9.9, 9.9])
    # the same load (a force through the origin) about a reference 17 m away
    f = np.array([0.0, 0.0, -1.0])
    w = np.r_[f, np.cross(-c, f)]
    res = solve_grasp_force_qp(build_grasp_force_qp(cs, w, center=c))
    near = solve_grasp_force_qp(build_grasp_force_qp(cs, [0, 0, -1.0, 0, 0, 0]))
    assert res.solved and res.check()
    np.testing.assert_allclose(res.forces, near.forces, atol=1e-6)
    for center in ([1e5, 0, 0], [0, 0, -10.01]):
        with pytest.raises(InvalidParameter, match=r"center.*±10 m"):
            build_grasp_force_qp(cs, center=center)
        with pytest.raises(InvalidParameter, match="center"):
            force_closure(cs, center=center)


@pytest.mark.parametrize(
    "kwargs, field, allowed",
    [
        (dict(position=[10.5, 0, 0], normal=[1, 0, 0]), "position", "±10 m"),
        (dict(position=[0, 0, 0], normal=[1, 0, 0], mu=10.5), "mu", "[0, 10]"),
        (dict(position=[0, 0, 0], normal=[1, 0, 0], model="sfc", gamma=11.0), "gamma", "[0, 10]"),
        (dict(position=[0, 0, 0], normal=[0, 0, 0]), "normal", "non-zero"),
    ],
)
def test_contact_limits_name_the_field_and_range(kwargs, field, allowed):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no numpy warning on the way to the refusal
        with pytest.raises(InvalidParameter) as info:
            Contact(**kwargs)
    assert info.value.name == field and allowed in str(info.value)


def test_limits_of_grasp_functions():
    cs = random_grasp(np.random.default_rng(6))
    for rho in (1e-13, 2e9, 0.0, math.inf):
        with pytest.raises(InvalidParameter, match="torque_length"):
            force_closure(cs, torque_length=rho)
        with pytest.raises(InvalidParameter, match="torque_length"):
            grasp_quality(cs, torque_length=rho)
    many = [Contact([0.01 * math.cos(a), 0.01 * math.sin(a), 0.0], [1, 0, 0]) for a in np.linspace(0, 6, 201)]
    for call in (force_closure, grasp_quality, primitive_wrenches, build_grasp_force_qp):
        with pytest.raises(InvalidParameter, match=r"contacts.*at most 200"):
            call(many)
    force_closure(many[:200])  # 200 is accepted
    with pytest.raises(InvalidParameter, match="Minkowski"):  # 8^4 points: refused before any hull
        epsilon_linf([Contact(p, -p, 0.5) for p in np.eye(3)[[0, 1, 2, 0]] * [[1], [1], [1], [-1]]])
    with pytest.raises(InvalidParameter, match="external_wrench"):
        build_grasp_force_qp(cs, [0, 0, -2e6, 0, 0, 0])
    with pytest.raises(InvalidParameter, match="min_normal_force"):
        build_grasp_force_qp(cs, min_normal_force=2e6)
    with pytest.raises(InvalidParameter) as info:
        make_contacts([[0, 0, 0], [0, 0, 0.01]], [[1, 0, 0], [0, 0, 0]])
    assert info.value.name == "normals[1]"
    with pytest.raises(InvalidParameter) as info:
        make_contacts([[0, 0, 0], [0, 0, 1e200]], [[1, 0, 0], [1, 0, 0]])
    assert info.value.name == "positions[1]"


def test_grasp_file_with_huge_normal_names_the_field_without_warnings():
    data = json.loads((Path(__file__).resolve().parents[1] / "examples" / "grasps" / "box_tripod.json").read_text())
    data["contacts"][0]["normal"] = [1e200, 1e200, 0.0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        spec = parse_grasp(data)  # a direction: normalised without overflow
    np.testing.assert_allclose(spec.contacts[0].normal, [2**-0.5, 2**-0.5, 0.0])
    data["contacts"][0]["normal"] = [0.0, 0.0, 0.0]
    with pytest.raises(InvalidParameter) as info:
        parse_grasp(data)
    assert info.value.name == "contacts[0].normal"


# --- budgets of the QP ----------------------------------------------------------------------


def _lp_feasible_within(spec, cap):
    """From the definitions (grasp_problems.reference_qp): some x, |x_i| <= cap, with
    G x = −w, frictionless tangents 0, inside the cones and the normal-force bounds."""
    w = np.zeros(3) if spec.external_wrench is None else spec.external_wrench
    G, T, C, lo, u = reference_qp(list(spec.contacts), w, spec.center, spec.friction_edges, spec.min_normal_force)
    fu, fl = np.isfinite(u), np.isfinite(lo)
    r = linprog(
        np.zeros(G.shape[1]),
        A_ub=np.vstack([C[fu], -C[fl]]),
        b_ub=np.r_[u[fu], -lo[fl]],
        A_eq=np.vstack([G, T]),
        b_eq=np.r_[-w, np.zeros(len(T))],
        bounds=[(-cap, cap)] * G.shape[1],
        method="highs",
    )
    return r.status == 0


def test_hostile_planar_case_stops_quickly_with_a_clear_status():
    """The planar 6-contact frictionless grasp whose ProxQP retry once ran 66 million inner
    steps: its only force vectors need about 1e8 N, so it is infeasible within the
    documented 1e6 N, and says so after the LP probe."""
    spec = parse_grasp(json.loads((HOSTILE / "planar_fpc_qp_max_iter.json").read_text()))
    res = analyze_grasp(spec).forces
    assert res.status == "infeasible" and "1e+06 N" in res.reason
    assert res.iterations <= 100 * (PQ.PROBE_ITER + 1)
    assert not _lp_feasible_within(spec, 1e6)  # independently: nothing within the limit
    assert _lp_feasible_within(spec, 1e9)  # ... while 1e9 N would do


def test_time_budget_stops_with_max_iter_and_a_reason(monkeypatch):
    cs = random_grasp(np.random.default_rng(8))
    qp = build_grasp_force_qp(cs, [0.3, 0.1, -2.0, 0.0, 0.01, 0.0])
    assert solve_grasp_force_qp(qp).solved
    monkeypatch.setattr(PQ, "CHUNK", 1)
    monkeypatch.setattr(PQ, "PROBE_ITER", 1)
    monkeypatch.setattr(ST, "ldp_start", lambda red: None)  # a cold start: more than one iteration
    res = solve_grasp_force_qp(qp, time_limit=1e-9)
    assert res.status == "max_iter" and "time budget" in res.reason and res.iterations >= 1
    with pytest.raises(InvalidParameter, match="time_limit"):
        solve_grasp_force_qp(qp, time_limit=0.0)
    with pytest.raises(InvalidParameter, match="max_iter"):
        solve_grasp_force_qp(qp, max_iter=0)


def test_large_grasp_goes_to_the_sparse_path_and_matches_quadprog():
    rng = np.random.default_rng(9)
    P = rng.normal(size=(40, 3))
    P *= 0.05 / np.linalg.norm(P, axis=1)[:, None]
    cs = [Contact(p, -p + 0.01 * rng.normal(size=3), 0.6) for p in P]
    qp = build_grasp_force_qp(cs, [0, 0, -3.0, 0.01, 0, 0], min_normal_force=0.05)
    assert qp.n > SV.DENSE_MAX_VARS
    res = solve_grasp_force_qp(qp)
    ref = quadprog_solve(qp)
    assert res.solved and res.check()
    assert res.objective == pytest.approx(ref[1], rel=1e-6)
    assert res.duals.shape == (qp.C.shape[0],)


@pytest.mark.parametrize(
    "key, value, field",
    [
        ("position", [1e200, 0.0, 0.0], "contacts[1].position[0]"),
        ("mu", 11.0, "contacts[1].mu"),
    ],
)
def test_grasp_file_values_beyond_the_limits_name_the_contact_field(key, value, field):
    data = json.loads((Path(__file__).resolve().parents[1] / "examples" / "grasps" / "box_tripod.json").read_text())
    data["contacts"][1][key] = value
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidParameter) as info:
            parse_grasp(data)
    assert info.value.name == field

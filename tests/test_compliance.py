"""Compliant grasp analysis against closed forms, finite differences and identities.

Independent sources: springs in series and parallel (closed forms typed
here), Hertz/Mindlin contact mechanics, the seed paper's segment lengths
(tests/reference.py), yourdfpy's reading of the URDF, Pinocchio's frame
Jacobians and forward kinematics with scipy's root finder (the nonlinear model
of tests/compliance_problems.py), SynGrasp's published formulas, and
scipy.linalg's null spaces.
"""

from __future__ import annotations

import functools
import math
from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg as sla
from compliance_problems import (
    HAND_LINKS,
    PINCH,
    NonlinearGrasp,
    hand_grasp,
    pinch_closed_form,
    planar_pinch,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import TABLES

import fivehand
from fivehand._util.errors import InvalidParameter, UnknownName
from fivehand.compliance import (
    ContactStiffness,
    PadModel,
    SingularGrasp,
    Synergies,
    analyze_compliance,
    as_hand_contacts,
    build_compliance_problem,
    contact_jacobians,
    problem_from_jacobians,
    stiffness_batch,
    synergies_from,
)
from fivehand.compliance.analysis import ComplianceAnalysis
from fivehand.kinematics import hand_jacobian, point_positions


@pytest.fixture(scope="module")
def hand():
    return fivehand.load_hand()


def pinch_analysis(soft=False, **kw):
    P, N, J_lin, J_ang = planar_pinch()
    ks = ContactStiffness(PINCH["kn"], PINCH["kt"], PINCH["ktors"])
    problem = problem_from_jacobians(
        P, N, J_lin, J_ang, contact_model="sfc" if soft else "pcwf", ks=ks, kq=PINCH["kq"], center=[0, 0, 0], **kw
    )
    return ComplianceAnalysis(problem)


def adjoint(d):
    """T of a change of reference point by d: twist about c+d = T @ twist about c."""
    T = np.eye(6)
    T[:3, 3:] = -np.array([[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]])
    return T


# -- closed forms ------------------------------------------------------------------
def test_one_finger_with_a_linear_spring_is_pad_and_finger_in_series():
    # one prismatic finger along n with spring kj [N/m], pad kn, kt: along n 1/(1/kn + 1/kj)
    n = np.array([1.0, 2.0, 2.0]) / 3.0
    kn, kt, kj = 4000.0, 2500.0, 1500.0
    problem = problem_from_jacobians([[0.01, 0.02, 0.0]], [n], n[:, None], ks=ContactStiffness(kn, kt, 1.0), kq=kj)
    a = ComplianceAnalysis(problem)
    series = 1.0 / (1.0 / kn + 1.0 / kj)
    expected = series * np.outer(n, n) + kt * (np.eye(3) - np.outer(n, n))
    np.testing.assert_allclose(a.stiffness.matrix[:3, :3], expected, rtol=1e-12)
    np.testing.assert_allclose(a.stiffness.matrix[3:], 0.0, atol=1e-9)  # centre at the contact
    assert a.stiffness.rank == 3
    assert a.stiffness_min == pytest.approx(min(series, kt), rel=1e-12)
    # a 2 N push along n moves the object 2 / series; the finger's joint takes 2 N
    r = a.respond(wrench=np.r_[2.0 * n, 0, 0, 0])
    np.testing.assert_allclose(r.object_motion[:3], 2.0 * n / series, rtol=1e-12)
    assert r.joint_torques[0] == pytest.approx(-2.0, rel=1e-12)  # λ = −2 n, τ = Jᵀλ
    assert r.joint_motion[0] == pytest.approx(2.0 / kj, rel=1e-12)  # the finger follows the object
    assert r.check()


@pytest.mark.parametrize("soft", [False, True])
def test_planar_pinch_stiffness_is_springs_in_series_and_parallel(soft):
    a = pinch_analysis(soft)
    K = pinch_closed_form(soft)
    np.testing.assert_allclose(a.stiffness.matrix, K, rtol=1e-12, atol=1e-9)
    assert a.stiffness.rank == (6 if soft else 5)
    assert a.check()
    # the closed-form compliance along x: the two fingers' series springs in parallel
    Ct = a.stiffness.translational_compliance()
    assert Ct[0, 0] == pytest.approx(1.0 / K[0, 0], rel=1e-12)
    if not soft:  # the hard pinch spins freely about its contact line
        free = a.stiffness.free_motions
        assert free.shape == (6, 1)
        np.testing.assert_allclose(np.abs(free[:, 0]), [0, 0, 0, a.problem.length**-1, 0, 0], atol=1e-12)
        with pytest.raises(SingularGrasp, match="free along 1 twist"):
            a.respond(wrench=[0, 0, 0, 0.01, 0, 0])
        with pytest.raises(SingularGrasp):
            a.stiffness.compliance()


def test_pinch_squeeze_moves_the_object_by_the_series_springs_ratio():
    a = pinch_analysis()
    r_, kq, kn = PINCH["r"], PINCH["kq"], PINCH["kn"]
    k = [1.0 / (1.0 / kn[i] + r_[i] ** 2 / kq[i]) for i in range(2)]
    dq1 = 0.01  # finger 1's reference: its free tip would move s1 = −r1 dq1 along x
    s1 = -r_[0] * dq1
    resp = a.respond(reference=[dq1, 0.0])
    assert resp.object_motion[0] == pytest.approx(k[0] * s1 / (k[0] + k[1]), rel=1e-12)
    squeeze = k[0] * k[1] * s1 / (k[0] + k[1])
    np.testing.assert_allclose(resp.contact_force(0), [squeeze, 0, 0], atol=1e-12)
    np.testing.assert_allclose(resp.contact_force(1), [-squeeze, 0, 0], atol=1e-12)
    assert resp.check()
    E = a.subspaces.controllable_internal_forces  # the squeeze is the one internal force
    assert E.shape[1] == 1
    np.testing.assert_allclose(np.abs(E[:, 0]), np.r_[1, 0, 0, 1, 0, 0] / math.sqrt(2), atol=1e-12)


def test_single_joint_with_a_contact_spring_on_the_project_hand(hand):
    # index DIP compliant, every other joint rigid, contact at the index tip pushing along
    # the tip's direction of motion: k = 1 / (1/kn + r^2/kq), r the distal length (Table 2)
    q = hand.q_from_angles({"index_mcp_flex": 0.5, "index_pip_flex": 0.6, "index_dip_flex": 0.3})
    kq_dip = 0.9
    kq = {j: math.inf for j in fivehand.JOINTS}
    kq["index_dip_flex"] = kq_dip
    tip = hand.tip_positions(q)["index"]
    h = 1e-4  # direction of motion by 4th-order central differences of Pinocchio's FK

    def tip_at(dq):
        qq = q.copy()
        qq[hand.q_index["index_dip_flex"]] += dq
        return hand.tip_positions(qq)["index"]

    t = (-tip_at(2 * h) + 8 * tip_at(h) - 8 * tip_at(-h) + tip_at(-2 * h)) / (12 * h)
    r = TABLES["index"](hand.params.hl, hand.params.hb)[3]
    assert np.linalg.norm(t) == pytest.approx(r, rel=1e-8)
    n = t / np.linalg.norm(t)
    kn, kt = 3000.0, 2000.0
    a = analyze_compliance(hand, q, [("index_tip", tip, n)], ks=ContactStiffness(kn, kt, 1.0), kq=kq)
    expected = np.outer(n, n) / (1.0 / kn + r**2 / kq_dip) + kt * (np.eye(3) - np.outer(n, n))
    np.testing.assert_allclose(a.stiffness.matrix[:3, :3], expected, rtol=1e-9)
    assert a.check()


def test_pad_model_is_hertz_linearised_at_the_preload():
    pad = PadModel(modulus=2.0e6, poisson=0.4, preload=1.5)
    R = 0.0072
    kn, kt, kth = pad.stiffness(R)
    e_star = 2.0e6 / (1 - 0.4**2)

    def hertz(delta):  # Hertz: P = 4/3 E* sqrt(R) delta^(3/2)
        return 4.0 / 3.0 * e_star * math.sqrt(R) * delta**1.5

    d0 = (1.5 * 3.0 / (4.0 * e_star * math.sqrt(R))) ** (2.0 / 3.0)
    assert hertz(d0) == pytest.approx(1.5, rel=1e-12)
    dd = 1e-6 * d0
    assert kn == pytest.approx((hertz(d0 + dd) - hertz(d0 - dd)) / (2 * dd), rel=1e-9)
    a = math.sqrt(R * d0)  # Hertz contact radius
    assert pad.contact_radius(R) == pytest.approx(a, rel=1e-12)
    assert kt / kn == pytest.approx(2 * (1 - 0.4) / (2 - 0.4), rel=1e-12)  # Mindlin, rigid counterface
    G = 2.0e6 / (2 * 1.4)
    assert kth == pytest.approx(16.0 / 3.0 * G * a**3, rel=1e-12)  # Lubkin / Reissner-Sagoci


def test_default_pads_are_the_urdf_collision_radii(hand):
    import io

    import yourdfpy

    robot = yourdfpy.URDF.load(io.StringIO(hand.urdf), load_meshes=False, build_scene_graph=False)
    for link in ("index_tip", "thumb_distal", "little_proximal"):
        radius = max(
            c.geometry.sphere.radius if c.geometry.sphere is not None else c.geometry.cylinder.radius
            for c in robot.link_map[link].collisions
        )
        expected = PadModel().stiffness(radius)
        p = build_compliance_problem(hand, hand.q_neutral(), [(link, [0.1, 0, 0], [0, 0, 1])])
        assert (p.stiffness.normal[0], p.stiffness.tangential[0], p.stiffness.torsional[0]) == pytest.approx(
            expected, rel=1e-12
        )
    p = build_compliance_problem(hand, hand.q_neutral(), [("wrist", [0.05, 0, -0.02], [0, 0, -1])])
    assert p.stiffness.normal[0] == pytest.approx(PadModel().stiffness(PadModel().flat_radius)[0])


def test_default_joint_stiffness_is_the_mjcf_servo_gain(hand):
    from fivehand.hand.actuators import joint_gains

    p = build_compliance_problem(hand, hand.q_neutral(), [("index_tip", [0.1, 0, 0], [0, 0, 1])])
    gains = joint_gains(hand.params)
    for joint in fivehand.JOINTS:
        assert p.kq[hand.q_index[joint]] == gains.kp[joint]


# -- Jacobian conventions ----------------------------------------------------------------
def test_contact_jacobians_are_finite_differences_of_forward_kinematics(hand):
    rng = np.random.default_rng(3)
    q = rng.uniform(hand.lower, hand.upper)
    links = ["index_tip", "thumb_distal", "ring_middle", "wrist", "little_proximal"]
    offsets = rng.normal(0, 0.01, (5, 3))
    P = point_positions(hand, q, list(zip(links, offsets, strict=False)))
    contacts = as_hand_contacts([(link, p, [0, 0, 1]) for link, p in zip(links, P, strict=False)])
    J_lin, J_ang = contact_jacobians(hand, q, contacts)
    h = 1e-6
    fd = np.zeros_like(J_lin)
    for j in range(hand.nq):
        dq = np.zeros(hand.nq)
        dq[j] = h
        fd[:, j] = (
            (
                point_positions(hand, q + dq, list(zip(links, offsets, strict=False)))
                - point_positions(hand, q - dq, list(zip(links, offsets, strict=False)))
            )
            / (2 * h)
        ).ravel()
    np.testing.assert_allclose(J_lin, fd, atol=1e-9)
    ref = hand_jacobian(hand, q, list(zip(links, P, strict=False)), "spatial", point_frame="wrist").reshape(5, 6, -1)
    np.testing.assert_allclose(J_ang.reshape(5, 3, -1), ref[:, 3:], atol=1e-15)


# -- finite differences of the nonlinear equilibrium ----------------------------------------
def nonlinear_model(hand, soft):
    q, links, P, N = hand_grasp(hand)
    problem = build_compliance_problem(
        hand, q, list(zip(links, P, N, strict=False)), contact_model="sfc" if soft else "pcwf"
    )
    ks, kq = problem.stiffness, problem.kq
    model = NonlinearGrasp(hand, q, links, P, N, ks.normal, ks.tangential, ks.torsional, kq, soft, problem.center)
    return ComplianceAnalysis(problem), model


def scaled_error(fd, lin, L):
    """‖D (fd − lin)‖ / ‖D lin‖ with torque rows / L (one unit, N)."""
    d = np.r_[1, 1, 1, 1 / L, 1 / L, 1 / L]
    return np.linalg.norm(d * (fd - lin)) / np.linalg.norm(d * lin)


@pytest.mark.parametrize("soft", [False, True], ids=["hard", "soft"])
def test_grasp_stiffness_is_the_derivative_of_the_nonlinear_restoring_wrench(hand, soft):
    """K δu against −dW/du of the nonlinear springs, the hand re-solved for equilibrium.

    For each of the 6 unit twists δu (1e-5 m, or 1e-5 m / L of rotation) the object is
    held displaced by ±δu, scipy's root finder solves the joints' equilibrium with
    Pinocchio's forward kinematics, and the contacts' wrench on the object W(±δu) is
    measured; (W(−δu) − W(+δu)) / 2 is compared with K δu.
    """
    a, model = nonlinear_model(hand, soft)
    L = a.problem.length
    worst = 0.0
    for k in range(6):
        du = np.zeros(6)
        du[k] = 1e-5 if k < 3 else 1e-5 / L
        W = [model.wrench(model.hand_equilibrium(s * du), s * du) for s in (1.0, -1.0)]
        fd = (W[1] - W[0]) / 2.0
        worst = max(worst, scaled_error(fd, a.stiffness.matrix @ du, L))
    assert worst < 1e-6, worst
    print(f"K vs finite differences ({'soft' if soft else 'hard'}): max relative error {worst:.2e}")


def test_quasistatic_maps_are_the_derivative_of_the_nonlinear_equilibrium(hand):
    """V, P, Q maps against finite differences of the full equilibrium (joints and object)."""
    a, model = nonlinear_model(hand, soft=True)
    rng = np.random.default_rng(7)
    dr = rng.normal(0, 1e-5, hand.nq)  # a reference change [rad]
    dw = np.r_[rng.normal(0, 0.05, 3), rng.normal(0, 1e-3, 3)]  # an external wrench [N; N m]
    for ref, w in ((dr, np.zeros(6)), (np.zeros(hand.nq), dw)):
        sols = [model.full_equilibrium(model.q0 + s * ref, s * w) for s in (1.0, -1.0)]
        du = (sols[0][1] - sols[1][1]) / 2
        dq = (sols[0][0] - sols[1][0]) / 2
        lam = [model.contact_forces(qq, uu) for qq, uu in sols]
        dlam = np.hstack([(lam[0][0] - lam[1][0]) / 2, ((lam[0][1] - lam[1][1]) / 2)[:, None]]).ravel()
        resp = a.respond(reference=ref, wrench=w)
        errors = (
            scaled_error(du, resp.object_motion, a.problem.length),
            np.linalg.norm(dq - resp.joint_motion) / np.linalg.norm(resp.joint_motion),
            np.linalg.norm(dlam - resp.contact_forces) / np.linalg.norm(resp.contact_forces),
        )
        assert max(errors) < 1e-6, errors
        assert resp.check()
        print(
            f"maps vs finite differences ({'reference' if ref.any() else 'wrench'}): "
            f"relative errors Δu {errors[0]:.1e}, Δq {errors[1]:.1e}, Δλ {errors[2]:.1e}"
        )


# -- SynGrasp's formulas ----------------------------------------------------------------------
def syngrasp_maps(G, J, Ks, Kq, S, Kz):
    """SGquasistaticMaps, transcribed (geometric terms zero)."""
    inv = np.linalg.inv
    nl = G.shape[1]
    pinvGk = Ks @ G.T @ inv(G @ Ks @ G.T)
    Pq = (np.eye(nl) - pinvGk @ G) @ Ks @ J
    Vq = inv(G @ Ks @ G.T) @ G @ Ks @ J
    Uq = J.T @ Pq
    X = inv(Uq + Kq) @ Kq
    Z = S.T @ Uq @ X @ S
    Y = inv(Z + Kz) @ Kz
    return {"V": Vq @ X @ S @ Y, "P": Pq @ X @ S @ Y, "Q": X @ S @ Y, "T": Uq @ X @ S @ Y, "Y": Y}


@pytest.mark.parametrize("use_synergies", [False, True])
def test_quasistatic_maps_agree_with_syngrasp(hand, use_synergies):
    q, links, P, N = hand_grasp(hand)
    rng = np.random.default_rng(5)
    syn = None
    if use_synergies:
        Sm = np.linalg.qr(rng.normal(size=(hand.nq, 3)))[0]
        syn = Synergies(Sm, kz=[5.0, 2.0, 1.0])
    a = analyze_compliance(hand, q, list(zip(links, P, N, strict=False)), contact_model="sfc", synergies=syn)
    p = a.problem
    S = p.S if use_synergies else np.eye(hand.nq)
    Kz = np.diag(syn.kz) if use_synergies else np.eye(hand.nq) * 1e18  # SynGrasp needs a finite Kz
    ref = syngrasp_maps(p.G, p.J, p.Ks, np.diag(p.kq), S, Kz)
    for name, ours in (
        ("V", a.maps.object_motion[0]),
        ("P", a.maps.contact_forces[0]),
        ("Q", a.maps.joint_motion[0]),
        ("T", a.maps.joint_torques[0]),
    ):
        np.testing.assert_allclose(ours, ref[name], rtol=1e-6, atol=1e-9 * np.abs(ref[name]).max(), err_msg=name)
    # SGgraspStiffness
    Kq_inv = np.diag(1 / p.kq) + (S @ np.linalg.inv(Kz) @ S.T if use_synergies else 0)
    K = p.G @ np.linalg.inv(np.linalg.inv(p.Ks) + p.J @ Kq_inv @ p.J.T) @ p.G.T
    np.testing.assert_allclose(a.stiffness.matrix, K, rtol=1e-9, atol=1e-12 * np.abs(K).max())


# -- identities -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    "links",
    [HAND_LINKS, tuple(f"{f}_tip" for f in fivehand.FINGERS)],
    ids=["with palm (J rank deficient)", "five tips (J full row rank)"],
)
def test_subspaces_against_scipy_null_spaces_and_syngrasp_construction(hand, links):
    q, links, P, N = hand_grasp(hand, links)
    a = analyze_compliance(hand, q, list(zip(links, P, N, strict=False)))
    p, sub = a.problem, a.subspaces
    full_row_rank = np.linalg.matrix_rank(p.J) == p.nc
    assert full_row_rank == ("wrist" not in links)  # both ways of computing E and ker(P_r)
    assert sub.check()
    E = sub.controllable_internal_forces
    np.testing.assert_allclose(p.G @ E, 0.0, atol=1e-12)
    # SGgraspAnalysis: E = orth(A B1), A = null(G), B = null([A, −Kc J, Kc Gᵀ])
    Kc = a.stiffness.contact_stiffness
    A = sla.null_space(p.G)
    B = sla.null_space(np.hstack([A, -Kc @ p.J, Kc @ p.G.T]))
    E_ref = sla.orth(A @ B[: A.shape[1]])
    assert E.shape == E_ref.shape
    assert np.max(sla.subspace_angles(E, E_ref)) < 1e-8
    rb = sub.rigid_body_motions.reference  # ker(P_r) against scipy's null space of P_r
    ker_ref = sla.null_space(a.maps.contact_forces[0], rcond=1e-10)
    assert rb.shape == ker_ref.shape and np.max(sla.subspace_angles(rb, ker_ref)) < 1e-6
    for ours, ref in ((sub.internal_motions, sla.null_space(p.J)), (sub.internal_forces, A)):
        assert ours.shape == ref.shape and np.max(sla.subspace_angles(ours, ref)) < 1e-8


def test_qr_of_a_full_row_rank_jacobian_gives_the_svd_subspaces(hand, monkeypatch):
    """Fingertip grasps take one QR of Jᵀ instead of J's SVD: the same internal motions, rigid-body
    motions and (empty) structural forces as the SVD path, and both as scipy's null spaces; a J
    with a dependent row is left to the SVD."""
    import fivehand.compliance.subspaces as SUB
    from fivehand._util.linalg import full_row_rank_qr
    from fivehand.hand.poses import pose_q

    rng = np.random.default_rng(4)
    base = pose_q(hand, "power")
    for _ in range(4):
        q = np.clip(base + rng.normal(0, 0.08, hand.nq), hand.lower, hand.upper)
        tips = hand.tip_positions(q)
        P = np.array([tips[f] for f in fivehand.FINGERS])
        contacts = [(f"{f}_tip", P[i], P.mean(axis=0) - P[i]) for i, f in enumerate(fivehand.FINGERS)]
        a = analyze_compliance(hand, q, contacts)
        assert full_row_rank_qr(a.problem.J) is not None
        with monkeypatch.context() as mp:
            mp.setattr(SUB, "full_row_rank_qr", lambda J: None)
            ref = analyze_compliance(hand, q, contacts).subspaces
        sub = a.subspaces
        assert sub.check() and ref.check()
        for ours, theirs in (
            (sub.internal_motions, ref.internal_motions),
            (sub.rigid_body_motions.reference, ref.rigid_body_motions.reference),
            (sub.internal_motions, sla.null_space(a.problem.J)),
        ):
            assert ours.shape == theirs.shape and np.max(sla.subspace_angles(ours, theirs)) < 1e-9
        assert sub.structural_forces.shape == ref.structural_forces.shape == (a.problem.nc, 0)
    J = a.problem.J.copy()
    J[4] = J[1] + 1e-9 * J[4]  # nearly a copy of another row: the QR declines, the SVD decides
    assert full_row_rank_qr(J) is None


def test_rigid_body_motions_change_no_contact_force(hand):
    q, links, P, N = hand_grasp(hand, links=("thumb_tip", "index_tip", "middle_tip"))
    a = analyze_compliance(hand, q, list(zip(links, P, N, strict=False)), contact_model="sfc")
    rb = a.subspaces.rigid_body_motions
    scale = np.linalg.norm(a.maps.contact_forces[0], 2)
    moving = [k for k in range(rb.count) if np.linalg.norm(rb.object_motion[:, k]) > 1e-6]
    assert moving, "three fingers can move the object rigidly"
    for k in range(rb.count):
        r = a.respond(reference=rb.reference[:, k])
        assert np.linalg.norm(r.contact_forces) < 1e-10 * scale
        assert np.linalg.norm(r.joint_torques) < 1e-10 * scale
        np.testing.assert_allclose(r.joint_motion, rb.reference[:, k], atol=1e-12)  # joints follow
        # the fingers' contact points move with the object's
        np.testing.assert_allclose(a.problem.J @ r.joint_motion, a.problem.G.T @ r.object_motion, atol=1e-12)
    assert rb.object_motions().shape[1] == 6  # three soft fingers with 15 joints move all 6 ways


def test_structural_force_of_a_straight_finger_is_along_its_axis(hand):
    q = hand.q_neutral()
    tip = fivehand.kinematics.tip_placements(hand, q)["index"]
    a = analyze_compliance(hand, q, [("index_tip", tip.translation, [0, 0, 1])])
    Ns = a.subspaces.structural_forces
    assert Ns.shape == (3, 1)
    axis = tip.rotation[:, 0]  # the tip frame's x runs along the distal segment
    assert abs(abs(Ns[:, 0] @ axis) - 1.0) < 1e-12


@functools.lru_cache(maxsize=1)
def default_hand():
    return fivehand.load_hand()


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), m=st.integers(2, 5), soft=st.booleans())
def test_stiffness_is_symmetric_psd_and_moves_by_the_adjoint(seed, m, soft):
    """Random configurations, contact sets (several on one finger, the palm), springs, centres."""
    hand = default_hand()
    rng = np.random.default_rng(seed)
    q = rng.uniform(hand.lower, hand.upper)
    links = list(
        rng.choice(
            ["thumb_tip", "index_tip", "middle_distal", "ring_tip", "little_middle", "thumb_proximal", "wrist"],
            m,
            replace=False,
        )
    )
    P = point_positions(hand, q, [(link, rng.normal(0, 0.005, 3)) for link in links])
    N = rng.normal(size=(m, 3))
    ks = ContactStiffness(rng.uniform(500, 8000, m), rng.uniform(500, 8000, m), rng.uniform(1e-3, 0.1, m))
    kq = rng.uniform(0.2, 20.0, hand.nq)
    model = "sfc" if soft else "pcwf"
    c = P.mean(axis=0) + rng.normal(0, 0.01, 3)
    a = analyze_compliance(hand, q, list(zip(links, P, N, strict=False)), contact_model=model, ks=ks, kq=kq, center=c)
    K = a.stiffness.matrix
    np.testing.assert_array_equal(K, K.T)
    assert np.linalg.eigvalsh(K).min() >= -1e-9 * np.abs(K).max()
    assert a.stiffness.check()
    d = rng.normal(0, 0.02, 3)
    b = analyze_compliance(
        hand, q, list(zip(links, P, N, strict=False)), contact_model=model, ks=ks, kq=kq, center=c + d
    )
    T = adjoint(d)
    Tinv = np.linalg.inv(T)
    np.testing.assert_allclose(b.stiffness.matrix, Tinv.T @ K @ Tinv, rtol=1e-9, atol=1e-9 * np.abs(K).max())
    if a.stiffness.rank == 6:
        w = rng.normal(size=6)
        np.testing.assert_allclose(K @ a.stiffness.displacement(w), w, rtol=1e-7, atol=1e-9)
    # near-singular random grasps have singular values ~1e-9 of their scale: looser than 1e-9
    assert a.check(1e-6), {k: v for k, v in a.residuals().items() if v > 1e-6}


def test_a_synthesised_grasp_is_read_as_it_is(hand):
    """Grasp documents (duck-typed .q and contacts with link, position, normal) and
    JSON-like dicts give the same analysis as tuples."""
    from fivehand import Grasp, GraspContact, HandParameters

    q, links, P, N = hand_grasp(hand)
    grasp = Grasp(
        tuple(GraspContact(link, p, n, np.zeros(3)) for link, p, n in zip(links, P, N, strict=False)),
        hand=HandParameters(),
        q=q,
        mu=0.5,
        kind="power",
    )
    a = analyze_compliance(hand, grasp.q, grasp.contacts)
    b = analyze_compliance(
        hand,
        q,
        [{"link": link, "position": list(p), "normal": list(n)} for link, p, n in zip(links, P, N, strict=False)],
    )
    c = analyze_compliance(hand, q, list(zip(links, P, N, strict=False)))
    np.testing.assert_array_equal(a.stiffness.matrix, c.stiffness.matrix)
    np.testing.assert_array_equal(b.stiffness.matrix, c.stiffness.matrix)
    assert a.columns() == {"stiffness_min": c.stiffness_min, "sigma_min_G": c.sigma_min_G}


def test_whole_analysis_checks_itself_and_summarises_as_json(hand):
    import json

    q, links, P, N = hand_grasp(hand)
    a = analyze_compliance(hand, q, list(zip(links, P, N, strict=False)), contact_model="sfc").compute()
    assert a.check()
    s = json.loads(json.dumps(a.summary()))
    assert s["stiffness_min"] == pytest.approx(np.linalg.eigvalsh(a.stiffness.matrix[:3, :3]).min())
    assert s["sigma_min_G"] == pytest.approx(np.linalg.svd(a.problem.G, compute_uv=False)[5])
    assert s["rank_K"] == 6 and s["n_contacts"] == 5
    assert s["internal_forces"] == a.problem.nc - 6


# -- manipulability and indices ------------------------------------------------------------------
def test_contact_ellipsoids_of_a_planar_two_link_finger_follow_yoshikawa(hand):
    # index MCP and PIP flexion with the others rigid is a planar 2R arm: the velocity
    # ellipsoid's area is l1 l2 |sin(theta_pip)| in the flexion plane (Yoshikawa 1985)
    q = hand.q_from_angles({"index_mcp_flex": 0.4, "index_pip_flex": 0.7})
    tip = hand.tip_positions(q)["index"]
    kq = {j: math.inf for j in fivehand.JOINTS}
    a = analyze_compliance(hand, q, [("index_tip", tip, [0, 0, 1])], kq=kq)
    Ji = a.problem.J[:, [hand.q_index["index_mcp_flex"], hand.q_index["index_pip_flex"]]]
    l1, l2m, l3 = TABLES["index"](hand.params.hl, hand.params.hb)[1:]
    # the DIP at 0: the second link runs from the PIP to the tip, l2 + l3
    area = l1 * (l2m + l3) * abs(math.sin(0.7))
    s = np.linalg.svd(Ji, compute_uv=False)
    assert s[0] * s[1] == pytest.approx(area, rel=1e-9)
    c = a.manipulability.contacts[0]
    assert c.finger == "index" and c.link == "index_tip"
    M = c.velocity.matrix()
    Jfull = a.problem.J
    np.testing.assert_allclose(M @ M.T, Jfull @ Jfull.T, atol=1e-14)
    finite = np.isfinite(c.force.semi_axes)
    np.testing.assert_allclose(np.sort(c.force.semi_axes[finite]), np.sort(1 / c.velocity.semi_axes), rtol=1e-9)
    assert a.manipulability.check()


def test_grasp_indices_of_a_symmetric_grasp_have_closed_forms():
    # four hard contacts at ±r on x and y about the centre: G Gᵀ = diag(4, 4, 4, 2r², 2r², 4r²)
    r = 0.04
    P = np.array([[r, 0, 0], [-r, 0, 0], [0, r, 0], [0, -r, 0]])
    N = -P / r
    problem = problem_from_jacobians(P, N, np.eye(12), ks=1000.0, kq=1.0, center=[0, 0, 0])
    ix = ComplianceAnalysis(problem).indices
    assert ix.sigma_min_G == pytest.approx(math.sqrt(2) * r, rel=1e-12)
    assert ix.sigma_max_G == pytest.approx(2.0, rel=1e-12)
    assert ix.isotropy == pytest.approx(r / math.sqrt(2), rel=1e-12)
    # H = (G Gᵀ)⁻¹ G J with J = I: √det(H Hᵀ) = 1 / √det(G Gᵀ)
    assert ix.manipulability_volume == pytest.approx(1 / math.sqrt(4**3 * 2 * r**2 * 2 * r**2 * 4 * r**2), rel=1e-9)
    scaled = ComplianceAnalysis(problem, torque_length=r).indices
    assert scaled.sigma_min_G == pytest.approx(math.sqrt(2), rel=1e-12)


def test_projected_ellipsoid_is_the_image_of_the_projected_map():
    from fivehand.compliance import image_ellipsoid

    M = np.random.default_rng(9).normal(size=(6, 4))
    shadow = image_ellipsoid(M).project()
    np.testing.assert_allclose(shadow.semi_axes, np.linalg.svd(M[:3], compute_uv=False), rtol=1e-9)
    D = shadow.matrix()
    np.testing.assert_allclose(D @ D.T, M[:3] @ M[:3].T, atol=1e-12)


def test_a_palm_contact_is_the_flat_pad_alone_and_the_structure_carries_it(hand):
    n = np.array([0.0, 0.0, -1.0])
    a = analyze_compliance(hand, hand.q_neutral(), [("wrist", [0.04, 0.0, -0.014], n)]).compute()
    kn, kt, _ = PadModel().stiffness(PadModel().flat_radius)
    np.testing.assert_allclose(
        a.stiffness.matrix[:3, :3], kn * np.outer(n, n) + kt * (np.eye(3) - np.outer(n, n)), rtol=1e-12
    )
    assert a.subspaces.structural_forces.shape == (3, 3)  # no joint feels it
    assert a.subspaces.controllable_internal_forces.shape == (3, 0)
    assert np.isinf(a.manipulability.force.semi_axes).sum() == 3  # the structure resists the forces
    assert np.isinf(a.manipulability.force.project().semi_axes).all()
    assert a.check()


# -- synergies ---------------------------------------------------------------------------
def test_eigengrasps_recover_the_subspace_the_configurations_vary_in(hand):
    rng = np.random.default_rng(11)
    basis = np.linalg.qr(rng.normal(size=(hand.nq, 2)))[0]
    amplitudes = rng.normal(size=(200, 2)) * [0.3, 0.1]
    mean = hand.q_neutral() + 0.2
    Q = mean + amplitudes @ basis.T
    syn = synergies_from([SimpleNamespace(q=q) for q in Q])  # duck-typed grasps
    assert syn.n_synergies == 2
    assert np.max(sla.subspace_angles(syn.matrix, basis)) < 1e-10
    np.testing.assert_allclose(syn.mean, Q.mean(axis=0), atol=1e-15)
    proj = (Q - Q.mean(axis=0)) @ syn.matrix
    np.testing.assert_allclose(syn.variance, proj.var(axis=0, ddof=1), rtol=1e-10)
    assert syn.explained.sum() == pytest.approx(1.0)
    assert synergies_from(Q, n=1).n_synergies == 1
    assert synergies_from(Q, variance=0.5).n_synergies == 1  # 0.09 / 0.1 of the variance on the first


def test_synergy_compliance_adds_to_the_joints_and_rigid_synergies_only_restrict(hand):
    q, links, P, N = hand_grasp(hand)
    contacts = list(zip(links, P, N, strict=False))
    S = synergies_from(np.random.default_rng(2).normal(hand.q_neutral() + 0.3, 0.1, (30, hand.nq)), n=3)
    base = analyze_compliance(hand, q, contacts)
    rigid = analyze_compliance(hand, q, contacts, synergies=S)
    np.testing.assert_allclose(rigid.stiffness.matrix, base.stiffness.matrix, rtol=1e-12)
    soft = analyze_compliance(hand, q, contacts, synergies=S.with_stiffness(2.0))
    assert soft.stiffness_min < base.stiffness_min  # compliance in series
    r = soft.respond(reference=[0.01, -0.02, 0.005])
    assert r.check() and r.synergy_motion.shape == (3,)


# -- batch ------------------------------------------------------------------------------------
def test_batch_equals_one_grasp_at_a_time(hand):
    rng = np.random.default_rng(4)
    q0, links, _, _ = hand_grasp(hand)
    Q = np.clip(q0 + rng.normal(0, 0.05, (6, hand.nq)), hand.lower, hand.upper)
    Ps, Ns = [], []
    for q in Q:
        _, _, P, N = hand_grasp(hand)
        P = point_positions(hand, q, [(link, o) for link, o in zip(links, rng.normal(0, 0.003, (5, 3)), strict=False)])
        Ps.append(P)
        Ns.append(P.mean(axis=0) - P)
    for model in ("pcwf", "sfc"):
        b = stiffness_batch(hand, Q, links, Ps, Ns, contact_model=model, torque_length=0.05)
        for i in range(len(Q)):
            a = analyze_compliance(
                hand, Q[i], list(zip(links, Ps[i], Ns[i], strict=False)), contact_model=model, torque_length=0.05
            )
            np.testing.assert_allclose(b.K[i], a.stiffness.matrix, rtol=1e-9, atol=1e-12 * np.abs(b.K[i]).max())
            assert b.stiffness_min[i] == pytest.approx(a.stiffness_min, rel=1e-9)
            assert b.sigma_min_G[i] == pytest.approx(a.sigma_min_G, rel=1e-9)
            assert b.isotropy[i] == pytest.approx(a.indices.isotropy, rel=1e-9)


# -- bad input -----------------------------------------------------------------------------------
def test_bad_input_gets_clear_errors(hand):
    q = hand.q_neutral()
    ok = ("index_tip", [0.1, 0, 0], [0, 0, 1])
    with pytest.raises(UnknownName, match="unknown link 'index_nail'"):
        analyze_compliance(hand, q, [("index_nail", [0, 0, 0], [0, 0, 1])])
    with pytest.raises(InvalidParameter, match="frictionless"):
        analyze_compliance(hand, q, [ok], contact_model="fpc")
    with pytest.raises(InvalidParameter, match=r"contacts\[0\].normal"):
        analyze_compliance(hand, q, [("index_tip", [0, 0, 0], [0, 0, 0])])
    with pytest.raises(InvalidParameter, match="at least one"):
        analyze_compliance(hand, q, [])
    with pytest.raises(InvalidParameter, match="kq"):
        analyze_compliance(hand, q, [ok], kq=-1.0)
    with pytest.raises(UnknownName, match="joint"):
        analyze_compliance(hand, q, [ok], kq={"index_knuckle": 1.0})
    with pytest.raises(InvalidParameter, match="normal"):
        ContactStiffness([1000.0, -1.0], 1000.0, 1.0)
    with pytest.raises(InvalidParameter, match="poisson"):
        PadModel(poisson=0.7)
    with pytest.raises(InvalidParameter, match=r"synergies.shape"):
        analyze_compliance(hand, q, [ok], synergies=np.eye(24)[:, :2])
    with pytest.raises(InvalidParameter, match="N >= 2"):
        synergies_from([q])
    with pytest.raises(InvalidParameter, match="wrench"):
        analyze_compliance(hand, q, [ok]).respond(wrench=[1, 2, 3])
    with pytest.raises(InvalidParameter, match="reference"):
        analyze_compliance(hand, q, [ok]).respond(reference=np.zeros(3))
    with pytest.raises(InvalidParameter, match="torsional"):
        problem_from_jacobians([[0, 0, 0]], [[0, 0, 1]], np.eye(3), np.eye(3), contact_model="sfc", ks=1e3, kq=1.0)
    with pytest.raises(InvalidParameter, match="center.shape"):
        stiffness_batch(hand, [q], ["index_tip"], [[[0.1, 0, 0]]], [[[0, 0, 1]]], center=[0, 0])
    with pytest.raises(SingularGrasp, match="free along"):  # one contact: the object turns freely
        analyze_compliance(hand, q, [ok]).respond(wrench=[0, 0, 0, 0.1, 0, 0])

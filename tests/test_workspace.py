"""Workspace: vectorised fingertip FK vs Pinocchio, closed-form arcs, HL^3 scaling, hulls."""

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import TABLES

import fivehand
from fivehand import FINGERS, InvalidParameter, finger_dh
from fivehand.kinematics import WorkspaceSampling, compute_workspace, finger_chain, hand_chains


def _pinocchio_tips(hand, finger, Q):
    """Plain loop over pinocchio.framesForwardKinematics, (N, 3)."""
    data = hand.model.createData()
    idx = list(hand.finger_q_indices(finger))
    q = hand.q_neutral()
    out = np.empty((len(Q), 3))
    for k, qf in enumerate(Q):
        q[idx] = qf
        pin.framesForwardKinematics(hand.model, data, q)
        out[k] = data.oMf[hand.tip_frame_ids[finger]].translation
    return out


@pytest.mark.parametrize("hand_name", ["right_hand", "left_hand"])
def test_vectorised_tips_equal_pinocchio(hand_name, request, rng):
    hand = request.getfixturevalue(hand_name)
    for f, chain in hand_chains(hand).items():
        Q = rng.uniform(chain.lower, chain.upper, (300, chain.dof))
        np.testing.assert_allclose(chain.tip_positions(Q), _pinocchio_tips(hand, f, Q), rtol=0, atol=1e-12)


def test_grid_and_uniform_clouds_equal_pinocchio(right_hand):
    chain = finger_chain(right_hand, "little")
    for sampling in (WorkspaceSampling("grid", 2), WorkspaceSampling("uniform", 500, seed=3)):
        Q = sampling.configurations(chain)
        assert len(Q) == sampling.count(chain.dof)
        from fivehand.kinematics import fingertip_cloud

        cloud = fingertip_cloud(chain, sampling)
        np.testing.assert_allclose(cloud, _pinocchio_tips(right_hand, "little", Q), rtol=0, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(FINGERS))
def test_vectorised_tips_equal_dh_product(seed, finger):
    """Against Eq. 1 (fivehand.hand.dh), which is built without the URDF."""
    hand = _default_hand()
    chain = finger_chain(hand, finger)
    Q = np.random.default_rng(seed).uniform(chain.lower, chain.upper, (20, chain.dof))
    expected = finger_dh(hand.params, finger).tip_positions(Q)
    np.testing.assert_allclose(chain.tip_positions(Q), expected, rtol=0, atol=1e-12)


_HAND = {}


def _default_hand():
    if "h" not in _HAND:
        _HAND["h"] = fivehand.load_hand()
    return _HAND["h"]


ARC_CASES = [
    # finger, swept joint, bent joints {name: deg}, radius from Tables 1-2 (HL, HB) -> m
    ("index", "index_mcp_flex", {}, lambda L: L[1] + L[2] + L[3]),
    ("middle", "middle_pip_flex", {"middle_mcp_flex": 40}, lambda L: L[2] + L[3]),
    ("ring", "ring_dip_flex", {"ring_mcp_flex": 30, "ring_pip_flex": 50}, lambda L: L[3]),
    ("little", "little_cmc_flex", {}, lambda L: L[0] + L[1] + L[2] + L[3]),
    ("thumb", "thumb_ip_flex", {"thumb_mcp_flex": 20}, lambda L: L[2]),
    # PIP bent by 60 deg: law of cosines between the proximal and the rest.
    (
        "index",
        "index_mcp_flex",
        {"index_pip_flex": 60},
        lambda L: math.sqrt(L[1] ** 2 + (L[2] + L[3]) ** 2 + 2 * L[1] * (L[2] + L[3]) * math.cos(math.radians(60))),
    ),
]


@pytest.mark.parametrize("finger, joint, bent, radius", ARC_CASES)
def test_sweeping_one_flexion_traces_a_circle_of_the_chain_length(right_hand, finger, joint, bent, radius):
    hand = right_hand
    chain = finger_chain(hand, finger)
    names = [j.name for j in chain.joints]
    k = names.index(joint)
    base = np.array([math.radians(bent.get(n, 0.0)) for n in names])
    Q = np.repeat(base[None], 50, axis=0)
    Q[:, k] = np.linspace(chain.lower[k], chain.upper[k], 50)
    P = chain.tip_positions(Q)

    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, hand.q_from_angles(dict(zip(names, base, strict=False))))
    M = data.oMi[hand.model.getJointId(joint)]
    centre, axis = M.translation, M.rotation[:, 1]  # flexion is about the joint's y axis
    expected = radius(TABLES[finger](hand.params.hl, hand.params.hb))
    np.testing.assert_allclose(np.linalg.norm(P - centre, axis=1), expected, rtol=1e-12)
    np.testing.assert_allclose((P - centre) @ axis, 0.0, atol=1e-14)
    swept = math.acos(np.clip((P[0] - centre) @ (P[-1] - centre) / expected**2, -1, 1))
    assert swept == pytest.approx(chain.upper[k] - chain.lower[k], abs=1e-9)  # ranges < 180 deg


def test_hull_volumes_scale_as_hl_cubed():
    ratio = 0.09 / 0.19
    sampling = WorkspaceSampling("grid", 3)
    small = compute_workspace(fivehand.load_hand(hl=0.12, hb=0.12 * ratio), sampling)
    large = compute_workspace(fivehand.load_hand(hl=0.30, hb=0.30 * ratio), sampling)
    scale = (0.30 / 0.12) ** 3
    for f in FINGERS:
        assert large.finger_volumes_cm3[f] == pytest.approx(scale * small.finger_volumes_cm3[f], rel=1e-9)
    assert large.hand_volume_cm3 == pytest.approx(scale * small.hand_volume_cm3, rel=1e-9)
    assert large.envelope.diameter == pytest.approx(2.5 * small.envelope.diameter, rel=1e-6)
    for f, a in small.tip_distances.items():
        assert large.tip_distances[f].largest == pytest.approx(2.5 * a.largest, rel=1e-9)


@pytest.fixture(scope="module")
def workspace():
    return compute_workspace(fivehand.load_hand(), WorkspaceSampling("uniform", 20000, seed=7))


def test_workspace_checks_itself(workspace):
    assert workspace.hull_residual() <= 1e-12
    A, b = workspace.hand_hull.equations[:, :3], workspace.hand_hull.equations[:, 3]
    for f, cloud in workspace.clouds.items():  # every sample, not only the hull vertices
        assert np.max(cloud @ A.T + b) <= 1e-12
        Af, bf = workspace.hulls[f].equations[:, :3], workspace.hulls[f].equations[:, 3]
        assert np.max(cloud @ Af.T + bf) <= 1e-12
    assert workspace.envelope_residual() <= 1e-9
    counts = workspace.sample_counts
    assert counts == {f: 20000 for f in FINGERS}
    vol = workspace.finger_volumes_cm3
    # The union's hull holds each finger's hull.
    assert all(workspace.hand_volume_cm3 >= v for v in vol.values())
    ball = 4 / 3 * math.pi * (workspace.envelope.diameter / 2) ** 3 * 1e6
    assert 0 < ball <= workspace.hand_volume_cm3


def test_tip_distances_and_span_against_brute_force(workspace):
    thumb = workspace.clouds["thumb"][::20]
    for f in ("index", "little"):
        a = workspace.tip_distances[f]
        tips = workspace.clouds[f]
        d = np.linalg.norm(thumb[:, None] - tips[None, ::20], axis=-1)
        assert a.smallest <= d.min() + 1e-15 and a.largest >= d.max() - 1e-15
        for pair, value in ((a.largest_pair, a.largest), (a.smallest_pair, a.smallest)):
            assert np.linalg.norm(pair[0] - pair[1]) == pytest.approx(value, rel=1e-12)
        assert a.smallest < 0.01 < 0.15 < a.largest  # the thumb opposes, and opens wide
    span = workspace.tip_span
    every = [np.linalg.norm(thumb[:, None] - workspace.clouds[f][None, ::20], axis=-1).max() for f in span_fingers()]
    assert span.largest >= max(every) - 1e-15
    assert span.largest == max(d.largest for d in workspace.tip_distances.values())


def span_fingers():
    return ("index", "middle", "ring", "little")


def test_summary_is_json_ready(workspace):
    import json

    s = json.loads(json.dumps(workspace.summary()))
    assert s["hand_hull_volume_cm3"] == pytest.approx(workspace.hand_volume_cm3)
    assert set(s["tip_distances_m"]) == {"index", "middle", "ring", "little"}
    assert s["tip_span_m"] == max(d["largest"] for d in s["tip_distances_m"].values())


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"scheme": "grid", "n": 0}, "grid"),
        ({"scheme": "grid", "n": 2.5}, "grid"),
        ({"scheme": "uniform", "n": 5}, "samples"),
        ({"scheme": "sobol", "n": 5}, "scheme"),
        ({"scheme": "uniform", "n": 100, "seed": -1}, "seed"),
    ],
)
def test_bad_sampling_is_refused(kwargs, match):
    with pytest.raises(InvalidParameter, match=match):
        WorkspaceSampling(**kwargs)


def test_oversized_grid_is_refused_before_work(right_hand):
    with pytest.raises(InvalidParameter, match="at most"):
        compute_workspace(right_hand, WorkspaceSampling("grid", 30))

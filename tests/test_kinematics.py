"""Kinematics API: tip FK, contact Jacobians (vs finite differences), joint limits."""

import numpy as np
import pinocchio as pin
import pytest
from conftest import random_q

from fivehand import FINGERS, UnknownName, finger_dh
from fivehand._util.errors import FivehandError, InvalidParameter, NotWithinJointLimits
from fivehand.kinematics import (
    LinkPoint,
    TipKinematics,
    check_joint_limits,
    clip_to_limits,
    hand_jacobian,
    limit_violations,
    link_names,
    link_point_from_wrist,
    point_jacobian,
    point_positions,
    tip_placements,
    tip_positions,
    within_limits,
)

FD_STEP = 1e-6


def _random_points(hand, rng, k):
    links = [n for n in link_names(hand.model) if n != "wrist"]
    return [LinkPoint(links[i], rng.uniform(-0.02, 0.02, 3)) for i in rng.choice(len(links), k)]


def _fd_linear(hand, q, points):
    """Central finite differences of the stacked point positions, (3k, 25)."""
    J = np.zeros((3 * len(points), hand.nq))
    for i in range(hand.nq):
        dq = np.zeros(hand.nq)
        dq[i] = FD_STEP
        plus = point_positions(hand, q + dq, points).ravel()
        minus = point_positions(hand, q - dq, points).ravel()
        J[:, i] = (plus - minus) / (2 * FD_STEP)
    return J


def _relative_error(A, B):
    return np.linalg.norm(A - B) / np.linalg.norm(B)


def test_tip_positions_match_dh_tables(right_hand, rng):
    """FK against the paper's Eq. 1 DH product, an implementation apart from the URDF."""
    fk = TipKinematics(right_hand)
    for q in random_q(right_hand, rng, 20):
        P = fk(q)
        for k, f in enumerate(FINGERS):
            dh = finger_dh(right_hand.params, f)
            expected = dh.tip_transform(q[list(right_hand.finger_q_indices(f))])[:3, 3]
            np.testing.assert_allclose(P[k], expected, atol=1e-12)
        np.testing.assert_allclose(tip_positions(right_hand, q), P, atol=0)


def test_tip_placements_orientation_matches_dh(left_hand, rng):
    q = random_q(left_hand, rng)
    M = tip_placements(left_hand, q)
    for f in FINGERS:
        T = finger_dh(left_hand.params, f).tip_transform(q[list(left_hand.finger_q_indices(f))])
        np.testing.assert_allclose(M[f].homogeneous, T, atol=1e-12)


def test_tip_kinematics_returns_copies(right_hand):
    fk = TipKinematics(right_hand)
    a = fk(right_hand.q_neutral())
    b = fk(right_hand.upper)
    assert not np.allclose(a, b)


@pytest.mark.parametrize("hand_name", ["right_hand", "left_hand"])
def test_linear_jacobian_matches_finite_differences(hand_name, request, rng):
    hand = request.getfixturevalue(hand_name)
    for _ in range(4):
        q = random_q(hand, rng)
        points = _random_points(hand, rng, 6)
        J = hand_jacobian(hand, q, points)
        assert J.shape == (18, 25)
        assert _relative_error(J, _fd_linear(hand, q, points)) <= 1e-6


def test_spatial_jacobian_angular_part_matches_finite_differences(right_hand, rng):
    hand = right_hand
    for _ in range(3):
        q = random_q(hand, rng)
        (point,) = _random_points(hand, rng, 1)
        J = point_jacobian(hand, q, point, kind="spatial")
        assert J.shape == (6, 25)
        fid = hand.model.getFrameId(point.link, pin.FrameType.BODY)
        data = hand.model.createData()

        def rotation(qq, data=data, fid=fid):
            pin.framesForwardKinematics(hand.model, data, qq)
            return data.oMf[fid].rotation.copy()

        W = np.zeros((3, hand.nq))
        for i in range(hand.nq):
            dq = np.zeros(hand.nq)
            dq[i] = FD_STEP
            W[:, i] = pin.log3(rotation(q + dq) @ rotation(q - dq).T) / (2 * FD_STEP)
        assert _relative_error(J[3:], W) <= 1e-6
        assert _relative_error(J[:3], _fd_linear(hand, q, [point])) <= 1e-6


def test_jacobian_columns_vanish_off_the_chain(right_hand, rng):
    q = random_q(right_hand, rng)
    J = point_jacobian(right_hand, q, ("index_middle", [0.01, 0.0, 0.0]))
    on_chain = {right_hand.q_index[j] for j in ("index_mcp_abd", "index_mcp_flex", "index_pip_flex")}
    off = [i for i in range(25) if i not in on_chain]
    assert np.all(J[:, off] == 0.0)
    assert np.all(np.linalg.norm(J[:, sorted(on_chain)], axis=0) > 1e-3)


def test_tip_frame_and_distal_offset_are_the_same_point(right_hand, rng):
    q = random_q(right_hand, rng)
    tip_len = right_hand.params.segment_lengths()["ring"][-1]
    a = point_jacobian(right_hand, q, "ring_tip")
    b = point_jacobian(right_hand, q, ("ring_distal", [tip_len, 0.0, 0.0]))
    np.testing.assert_allclose(a, b, atol=1e-14)


def test_points_given_in_the_wrist_frame(right_hand, rng):
    q = random_q(right_hand, rng)
    points = _random_points(right_hand, rng, 4)
    X = point_positions(right_hand, q, points)
    in_wrist = [(p.link, x) for p, x in zip(points, X, strict=False)]
    np.testing.assert_allclose(
        hand_jacobian(right_hand, q, in_wrist, point_frame="wrist"), hand_jacobian(right_hand, q, points), atol=1e-14
    )
    with pytest.raises(InvalidParameter, match="point_frame"):
        hand_jacobian(right_hand, q, in_wrist, point_frame="world")


def test_link_point_from_wrist_round_trip(right_hand, rng):
    q = random_q(right_hand, rng)
    p = np.array([0.12, 0.01, -0.02])
    lp = link_point_from_wrist(right_hand, q, "middle_proximal", p)
    np.testing.assert_allclose(point_positions(right_hand, q, [lp])[0], p, atol=1e-14)


def test_bad_inputs_raise_fivehand_errors(right_hand):
    q = right_hand.q_neutral()
    with pytest.raises(UnknownName, match="index_nail"):
        point_jacobian(right_hand, q, "index_nail")
    with pytest.raises(InvalidParameter, match="kind"):
        point_jacobian(right_hand, q, "index_tip", kind="angular")
    with pytest.raises(InvalidParameter, match="q.shape"):
        hand_jacobian(right_hand, q[:24], ["index_tip"])
    with pytest.raises(InvalidParameter, match="offset"):
        LinkPoint("index_tip", [0.0, np.nan, 0.0])
    with pytest.raises(FivehandError):
        point_positions(right_hand, q, [42])


def test_joint_limit_checks_name_the_joint(right_hand):
    q = right_hand.q_neutral()
    i = right_hand.q_index["index_pip_flex"]
    q[i] = -0.2  # PIP limit is [0, 110] deg
    assert not within_limits(right_hand, q)
    (v,) = limit_violations(right_hand, q)
    assert v.joint == "index_pip_flex" and v.excess == pytest.approx(0.2)
    with pytest.raises(NotWithinJointLimits, match="index_pip_flex") as info:
        check_joint_limits(right_hand, q)
    assert info.value.lower == 0.0 and info.value.upper == pytest.approx(np.radians(110))
    assert within_limits(right_hand, q, tol=0.25)
    clipped = clip_to_limits(right_hand, q)
    assert clipped[i] == 0.0 and within_limits(right_hand, clipped)

"""The rendered hand against the paper's Tables 1-2 and docs/hand-model.md."""

import math

import numpy as np
import pinocchio as pin
import pytest
from conftest import random_q
from reference import BASE_POINTS, BUCHHOLZ_PROXIMAL, DOF, HAND_SIZES, JOINTS, LIMITS_DEG, MCP_CENTRES, TABLES

import fivehand
from fivehand.hand.names import FINGER_SEGMENTS


def chain_points(hand, data, finger):
    """World positions of the joint centres along a finger, base to tip: (n, 3)."""
    m = hand.model
    if finger in ("index", "middle"):
        base = [data.oMf[m.getFrameId(f"{finger}_cmc")].translation]
    else:
        base = []
    ids = hand.finger_joint_ids[finger]
    centres = [data.oMi[j].translation for j in ids]
    # 2-DoF joints put two joint frames at one point: keep each centre once.
    unique = [centres[0]]
    for c in centres[1:]:
        if np.linalg.norm(c - unique[-1]) > 1e-12:
            unique.append(c)
    return np.array(base + unique + [data.oMf[hand.tip_frame_ids[finger]].translation])


@pytest.mark.parametrize("hl,hb", HAND_SIZES)
@pytest.mark.parametrize("side", ["right", "left"])
def test_segment_lengths_equal_tables(hl, hb, side, rng):
    hand = fivehand.load_hand(hl=hl, hb=hb, side=side)
    data = hand.model.createData()
    for q in random_q(hand, rng, 5):
        pin.framesForwardKinematics(hand.model, data, q)
        for finger, table in TABLES.items():
            pts = chain_points(hand, data, finger)
            lengths = np.linalg.norm(np.diff(pts, axis=0), axis=1)
            np.testing.assert_allclose(lengths, table(hl, hb), rtol=0, atol=1e-12, err_msg=finger)


def test_buchholz_proportions_change_only_proximal_phalanges():
    hl, hb = 0.19, 0.09
    hand = fivehand.load_hand(hl=hl, hb=hb, proportions="buchholz")
    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, hand.q_neutral())
    for finger, table in TABLES.items():
        expected = list(table(hl, hb))
        if finger in BUCHHOLZ_PROXIMAL:
            expected[1] = BUCHHOLZ_PROXIMAL[finger] * hl
        lengths = np.linalg.norm(np.diff(chain_points(hand, data, finger), axis=0), axis=1)
        np.testing.assert_allclose(lengths, expected, atol=1e-12)


def test_palm_layout_matches_hand_model(right_hand):
    hl, hb = right_hand.params.hl, right_hand.params.hb
    data = right_hand.model.createData()
    pin.framesForwardKinematics(right_hand.model, data, right_hand.q_neutral())
    for finger, (x, y) in MCP_CENTRES.items():
        mcp = data.oMi[right_hand.model.getJointId(f"{finger}_mcp_abd")].translation
        np.testing.assert_allclose(mcp, [x * hl, y * hb, 0.0], atol=1e-12)
    for finger, (x, y) in BASE_POINTS.items():
        base = chain_points(right_hand, data, finger)[0]
        np.testing.assert_allclose(base, [x * hl, y * hb, 0.0], atol=1e-12)
    # docs/hand-model.md's check: along the middle finger the chain spans 1.001 HL.
    tip = data.oMf[right_hand.tip_frame_ids["middle"]].translation
    assert tip[0] == pytest.approx(1.001 * hl, abs=1e-12)


def test_dof_per_finger_and_total(right_hand):
    assert right_hand.model.nq == right_hand.model.nv == 25
    for finger, n in DOF.items():
        assert len(right_hand.finger_joint_ids[finger]) == n
        assert all(right_hand.model.joints[j].nq == 1 for j in right_hand.finger_joint_ids[finger])
    assert sum(DOF.values()) == 25


def test_joint_names_in_chain_order(right_hand):
    m = right_hand.model
    for finger, names in JOINTS.items():
        ids = [m.getJointId(n) for n in names]
        assert all(i < m.njoints for i in ids), finger
        assert m.parents[ids[0]] == 0  # first joint of each chain hangs off the wrist
        for parent, child in zip(ids, ids[1:], strict=False):
            assert m.parents[child] == parent, (finger, m.names[child])
        assert [m.names[i] for i in right_hand.finger_joint_ids[finger]] == names
    assert sorted(m.names[1:]) == sorted(n for names in JOINTS.values() for n in names)


@pytest.mark.parametrize("side", ["right", "left"])
def test_joint_limits_match_hand_model(side):
    hand = fivehand.load_hand(side=side)
    for name, (lo, hi) in LIMITS_DEG.items():
        i = hand.q_index[name]
        assert hand.lower[i] == pytest.approx(math.radians(lo), abs=1e-12), name
        assert hand.upper[i] == pytest.approx(math.radians(hi), abs=1e-12), name
    assert len(LIMITS_DEG) == 25


def test_tip_frames_exist_at_end_of_distal_segment(right_hand, rng):
    m, data = right_hand.model, right_hand.model.createData()
    for q in random_q(right_hand, rng, 3):
        pin.framesForwardKinematics(m, data, q)
        for finger in TABLES:
            frame = m.frames[right_hand.tip_frame_ids[finger]]
            assert frame.name == f"{finger}_tip"
            distal = data.oMf[m.getFrameId(FINGER_SEGMENTS[finger][-1])]
            tip = data.oMf[right_hand.tip_frame_ids[finger]]
            # The tip lies on the distal link's x axis, one distal length out.
            local = distal.actInv(tip.translation)
            length = TABLES[finger](right_hand.params.hl, right_hand.params.hb)[-1]
            np.testing.assert_allclose(local, [length, 0, 0], atol=1e-12)


def test_flexion_curls_toward_the_palm(right_hand):
    """Positive flexion moves every fingertip toward -z (the palm side)."""
    neutral = right_hand.tip_positions(right_hand.q_neutral())
    for finger in ("index", "middle", "ring", "little"):
        q = right_hand.q_from_angles({f"{finger}_mcp_flex": 0.5})
        assert right_hand.tip_positions(q)[finger][2] < neutral[finger][2] - 1e-3
    # Positive abduction moves a finger away from the middle finger's axis.
    for finger, sign in (("index", 1), ("ring", -1), ("little", -1), ("middle", 1)):
        q = right_hand.q_from_angles({f"{finger}_mcp_abd": 0.2})
        assert sign * (right_hand.tip_positions(q)[finger][1] - neutral[finger][1]) > 1e-3

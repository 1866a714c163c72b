"""Thumb opposition: within the joint limits the thumb tip reaches the fingertips."""

import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import minimize

import fivehand


def closest_approach(hand, finger, seed=0, starts=8):
    """Minimise |thumb tip - finger tip| over the two fingers' joints, within limits."""
    m, data = hand.model, hand.model.createData()
    idx = list(hand.finger_q_indices("thumb")) + list(hand.finger_q_indices(finger))
    lo, hi = hand.lower[idx], hand.upper[idx]
    thumb, other = hand.tip_frame_ids["thumb"], hand.tip_frame_ids[finger]

    def gap2(x):
        q = hand.q_neutral()
        q[idx] = x
        pin.framesForwardKinematics(m, data, q)
        e = data.oMf[thumb].translation - data.oMf[other].translation
        return float(e @ e)

    rng = np.random.default_rng(seed)
    best = min(
        (
            minimize(gap2, rng.uniform(lo, hi), method="L-BFGS-B", bounds=list(zip(lo, hi, strict=False)))
            for _ in range(starts)
        ),
        key=lambda r: r.fun,
    )
    q = hand.q_neutral()
    q[idx] = best.x
    return q, np.sqrt(best.fun)


@pytest.mark.parametrize("finger", ["index", "middle"])
@pytest.mark.parametrize(
    "hl,hb,side",
    [(0.19, 0.09, "right"), (0.173, 0.079, "left"), (0.19, 0.19 * 0.38, "right"), (0.19, 0.19 * 0.58, "right")],
)
def test_thumb_reaches_finger_tip(finger, hl, hb, side):
    hand = fivehand.load_hand(hl=hl, hb=hb, side=side)
    q, gap = closest_approach(hand, finger)
    assert np.all(q >= hand.lower) and np.all(q <= hand.upper)
    tips = hand.tip_positions(q)  # re-measured independently of the optimiser
    assert np.linalg.norm(tips["thumb"] - tips[finger]) < 1e-3
    assert gap < 1e-3


def test_thumb_meets_every_fingertip_in_front_of_the_palm_and_never_behind_the_wrist():
    """Sampled workspaces: the thumb tip can touch each fingertip somewhere distal of the
    index MCP, and no thumb configuration within limits puts its tip more than 0.03 HL
    behind the wrist crease (x = 0)."""
    from scipy.spatial import cKDTree

    hand = fivehand.load_hand()
    rng = np.random.default_rng(7)
    dh = fivehand.hand_dh(hand.params)

    def cloud(finger, n):
        idx = list(hand.finger_q_indices(finger))
        return dh[finger].tip_positions(rng.uniform(hand.lower[idx], hand.upper[idx], size=(n, len(idx))))

    thumb = cloud("thumb", 200_000)
    assert thumb[:, 0].min() > -0.03 * hand.params.hl
    tree = cKDTree(thumb)
    mcp_x = 0.447 * hand.params.hl  # index MCP centre, docs/hand-model.md
    for finger in ("index", "middle", "ring", "little"):
        tips = cloud(finger, 20_000)
        gap, _ = tree.query(tips)
        meet = tips[gap < 3e-3]
        assert len(meet) > 0.05 * len(tips), finger
        assert meet[:, 0].max() > mcp_x, finger

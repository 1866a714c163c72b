"""Opposition workspaces and the Kapandji score (fivehand.design.opposition), against independent sources:
closed-form polytope volumes, a Monte-Carlo estimate with Delaunay membership, coal distances at the returned
configurations, the triangle inequality on hands built not to reach, a second solver (SLSQP) on hands built to
reach, and exact similarity between hands of one shape."""

from __future__ import annotations

import dataclasses
import itertools

import coal
import numpy as np
import pinocchio as pin
import pytest
from scipy.optimize import minimize
from scipy.spatial import ConvexHull, Delaunay

import fivehand
from fivehand.design.opposition import (
    CONE_TOL,
    PAD_CONE,
    REACH_TOL,
    hull_intersection_volume,
    kapandji_score,
    kapandji_targets,
    opposition_volumes,
)
from fivehand.kinematics.sampling import WorkspaceSampling
from fivehand.kinematics.workspace import compute_workspace


def box_hull(lo, hi) -> ConvexHull:
    return ConvexHull(np.array(list(itertools.product(*zip(lo, hi, strict=False))), dtype=float))


# -- hull intersections ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "lo_b, hi_b, expected",
    [
        ((0.5, 0.25, 0.0), (1.5, 1.25, 1.0), 0.5 * 0.75 * 1.0),  # overlapping boxes
        ((0.2, 0.2, 0.2), (0.6, 0.7, 0.9), 0.4 * 0.5 * 0.7),  # nested: the smaller box
        ((2.0, 0.0, 0.0), (3.0, 1.0, 1.0), 0.0),  # apart
        ((1.0, 0.0, 0.0), (2.0, 1.0, 1.0), 0.0),  # touching along a face: no volume
    ],
)
def test_box_intersections_have_their_closed_form_volume(lo_b, hi_b, expected):
    a = box_hull((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
    b = box_hull(lo_b, hi_b)
    assert hull_intersection_volume(a, b) == pytest.approx(expected, abs=1e-12)
    assert hull_intersection_volume(b, a) == pytest.approx(expected, abs=1e-12)


def test_tetrahedron_cut_by_a_box_has_its_closed_form_volume():
    """The corner tetrahedron x + y + z <= 1 (volume 1/6) inside the box [0, 0.5]^3: the box minus the
    corner x + y + z > 1 of it, a tetrahedron of leg 0.5 -> 1/8 - (0.5)^3/6."""
    tet = ConvexHull(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float))
    box = box_hull((0.0, 0.0, 0.0), (0.5, 0.5, 0.5))
    assert hull_intersection_volume(tet, box) == pytest.approx(0.125 - 0.5**3 / 6, rel=1e-12)


@pytest.fixture(scope="module")
def workspace():
    return compute_workspace(fivehand.load_hand(), WorkspaceSampling("grid", 4))


@pytest.mark.parametrize("finger", ["index", "little"])
def test_opposition_volume_agrees_with_monte_carlo(workspace, finger):
    """Uniform points in the two hulls' common bounding box, inside both by Delaunay point location
    (another algorithm than the half-space intersection): the volume within 4 standard errors."""
    a, b = workspace.hulls["thumb"], workspace.hulls[finger]
    pa, pb = a.points[a.vertices], b.points[b.vertices]
    lo, hi = np.maximum(pa.min(0), pb.min(0)), np.minimum(pa.max(0), pb.max(0))
    rng = np.random.default_rng(5)
    n = 100_000
    x = rng.uniform(lo, hi, size=(n, 3))
    inside = (Delaunay(pa).find_simplex(x) >= 0) & (Delaunay(pb).find_simplex(x) >= 0)
    box = float(np.prod(hi - lo))
    p = inside.mean()
    estimate, se = box * p, box * np.sqrt(p * (1 - p) / n)
    v = hull_intersection_volume(a, b)
    assert v > 0 and abs(v - estimate) < 4 * se, (v, estimate, se)
    assert opposition_volumes(workspace)[finger] == pytest.approx(v * 1e6, rel=1e-12)
    assert v <= min(a.volume, b.volume)


# -- Kapandji targets -----------------------------------------------------------------------------------------


def _geometry(hand, link):
    return [g for g in hand.collision_model.geometryObjects if g.name.rsplit("_", 1)[0] == link]


def _coal_distance(hand, q, link, centre_w, radius) -> tuple[float, np.ndarray]:
    """coal's signed distance from the ball (centre_w, radius) to the link's collision geometry at q,
    and the unit direction from the ball's centre to the nearest point of the link."""
    data = hand.model.createData()
    gdata = pin.GeometryData(hand.collision_model)
    pin.updateGeometryPlacements(hand.model, data, hand.collision_model, gdata, q)
    ball, tf = coal.Sphere(radius), coal.Transform3s(np.eye(3), np.asarray(centre_w, dtype=float))
    best = (np.inf, None)
    for g in _geometry(hand, link):
        k = hand.collision_model.getGeometryId(g.name)
        M = gdata.oMg[k]
        res = coal.DistanceResult()
        coal.distance(ball, tf, g.geometry, coal.Transform3s(M.rotation, M.translation), coal.DistanceRequest(), res)
        if res.min_distance < best[0]:
            d = res.getNearestPoint2() - np.asarray(centre_w)
            best = (res.min_distance, d / np.linalg.norm(d) if np.linalg.norm(d) > 0 else None)
    return best


def test_surface_targets_lie_on_their_link_and_tips_on_the_pads(right_hand):
    """At q = 0 each surface target is on the surface of its link's collision geometry (coal distance
    from a 1 um ball is 0), with its normal pointing out of it; a fingertip target is its pad's centre."""
    hand = right_hand
    q = hand.q_neutral()
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, q)
    targets = kapandji_targets(hand)
    assert [t.stage for t in targets] == list(range(1, 11))
    for t in targets:
        p = data.oMi[t.joint].act(t.point)
        n = data.oMi[t.joint].rotation @ t.normal
        assert np.linalg.norm(n) == pytest.approx(1.0, abs=1e-12)
        if t.radius == 0.0:
            d_on, _ = _coal_distance(hand, q, t.link, p, 1e-6)
            d_out, _ = _coal_distance(hand, q, t.link, p + 2e-3 * n, 1e-6)
            assert abs(d_on + 1e-6) < 1e-6, t.name
            assert d_out == pytest.approx(2e-3 - 1e-6, abs=1e-6), t.name  # the normal points out
        else:
            tip = hand.tip_positions(q)[t.finger]
            np.testing.assert_allclose(p, tip, atol=1e-12)
    # radial side of the index: toward the thumb (+y, right hand); creases and palm face the palm (-z)
    n1 = data.oMi[targets[0].joint].rotation @ targets[0].normal
    assert n1[1] > 0.95
    for t in targets[6:]:
        assert (data.oMi[t.joint].rotation @ t.normal)[2] < -0.95, t.name


def _pulp(hand, q) -> np.ndarray:
    """The thumb pad's palmar direction by central differences: where IP flexion moves the tip."""
    i = hand.q_index["thumb_ip_flex"]
    dq = np.zeros(hand.nq)
    dq[i] = 1e-6
    d = hand.tip_positions(q + dq)["thumb"] - hand.tip_positions(q - dq)["thumb"]
    return d / np.linalg.norm(d)


def _pad_radius(hand, finger):
    return float(_geometry(hand, f"{finger}_tip")[0].geometry.radius)


def assert_certified(hand, result):
    """Every reached target, re-measured with coal and finite differences at the returned q: the thumb
    pad touches the target's link (|distance| <= REACH_TOL) with its pulp within the pad cone."""
    r_t = _pad_radius(hand, "thumb")
    cone = np.cos(PAD_CONE + CONE_TOL) - 1e-9
    for t, q in zip(result.targets, result.configurations, strict=False):
        if q is None:
            continue
        assert np.all(q >= hand.lower - 1e-12) and np.all(q <= hand.upper + 1e-12), t.name
        c = hand.tip_positions(q)["thumb"]
        dist, towards = _coal_distance(hand, q, t.link, c, r_t)
        assert abs(dist) <= REACH_TOL + 1e-9, (t.name, dist)
        assert towards @ _pulp(hand, q) >= cone, t.name


@pytest.fixture(scope="module")
def default_result():
    hand = fivehand.load_hand()
    return hand, kapandji_score(hand)


def test_default_hand_reaches_the_fingertips_and_every_reach_is_certified(default_result):
    hand, result = default_result
    assert result.reached[2:6] == (True, True, True, True)  # docs/hand-model.md: the thumb meets all four fingertips
    assert result.score == sum(result.reached) and result.pattern.count("+") == result.score
    assert 4 <= result.score <= 10
    assert_certified(hand, result)
    assert result.residual(hand) < 1e-3


# -- hands built to reach or not -------------------------------------------------------------------------------


def built_hand(thumb_scale: float = 1.0, lock=("index", "middle", "ring", "little")):
    """The default hand with every thumb segment scaled by ``thumb_scale`` and the fingers of ``lock``
    held straight (limits [0, 1e-9] rad)."""
    hand = fivehand.load_hand()
    model = pin.Model(hand.model)
    thumb = hand.finger_joint_ids["thumb"]
    for jid in thumb[1:]:
        M = model.jointPlacements[jid]
        model.jointPlacements[jid] = pin.SE3(M.rotation, thumb_scale * M.translation)
    frame = model.frames[hand.tip_frame_ids["thumb"]]
    frame.placement = pin.SE3(frame.placement.rotation, thumb_scale * frame.placement.translation)
    for f in lock:
        for i in hand.finger_q_indices(f):
            model.lowerPositionLimit[i], model.upperPositionLimit[i] = 0.0, 1e-9
    return dataclasses.replace(hand, model=model)


def thumb_reach(hand) -> tuple[np.ndarray, float]:
    """The TM joint centre (fixed on the wrist) and the largest distance the pad centre can have from it:
    the sum of the thumb's link lengths (triangle inequality)."""
    model = hand.model
    thumb = hand.finger_joint_ids["thumb"]
    tm = model.jointPlacements[thumb[0]].translation
    reach = sum(np.linalg.norm(model.jointPlacements[j].translation) for j in thumb[1:])
    reach += np.linalg.norm(model.frames[hand.tip_frame_ids["thumb"]].placement.translation)
    return tm, reach


def proven_unreachable(hand, target) -> bool:
    """With the target's finger straight: where the pad centre must be lies beyond the thumb's reach."""
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, hand.q_neutral())
    tm, reach = thumb_reach(hand)
    o = data.oMi[target.joint].act(target.point)
    r_t = _pad_radius(hand, "thumb")
    if target.radius == 0.0:
        need = o + r_t * (data.oMi[target.joint].rotation @ target.normal)
        return np.linalg.norm(need - tm) > reach + 1e-6
    return np.linalg.norm(o - tm) - reach > target.radius + r_t + 1e-6


def oracle_reaches(hand, target, starts=3) -> bool:
    """A second solver: SLSQP on the thumb joints (fingers straight), the pad centre at the target as
    an equality, the pulp within the cone as an inequality, from seeded starts."""
    idx = list(hand.finger_q_indices("thumb"))
    lo, hi = hand.lower[idx], hand.upper[idx]
    data = hand.model.createData()
    pin.forwardKinematics(hand.model, data, hand.q_neutral())
    o = data.oMi[target.joint].act(target.point)
    n = data.oMi[target.joint].rotation @ target.normal
    r_t = _pad_radius(hand, "thumb")
    if target.radius != 0.0:
        return False  # the oracle handles surface targets only
    need = o + r_t * n

    def q_of(x):
        q = hand.q_neutral()
        q[idx] = x
        return q

    cons = [
        {"type": "eq", "fun": lambda x: hand.tip_positions(q_of(x))["thumb"] - need},
        {"type": "ineq", "fun": lambda x: -n @ _pulp(hand, q_of(x)) - np.cos(PAD_CONE)},
    ]
    rng = np.random.default_rng(11)
    for _ in range(starts):
        sol = minimize(
            lambda x: 0.0,
            rng.uniform(lo, hi),
            method="SLSQP",
            bounds=list(zip(lo, hi, strict=False)),
            constraints=cons,
            options={"maxiter": 100, "ftol": 1e-12},
        )
        q = q_of(np.clip(sol.x, lo, hi))
        if (
            np.linalg.norm(hand.tip_positions(q)["thumb"] - need) < 0.2e-3
            and -n @ _pulp(hand, q) >= np.cos(PAD_CONE) - 1e-6
        ):
            return True
    return False


@pytest.mark.parametrize("scale, fails, passes", [(0.6, True, False), (1.0, True, True), (1.5, False, True)])
def test_hands_built_to_fail_fail_and_those_the_oracle_reaches_pass(scale, fails, passes):
    """Fingers straight, the thumb at 0.6, 1 and 1.5 times its length: every target beyond the thumb's
    reach (triangle inequality) fails; every surface target SLSQP reaches passes; every pass is certified
    by coal. (Straight fingers: the full thumb reaches only the little finger's proximal crease, the long
    one the index side and the four tips, the short one nothing.)"""
    hand = built_hand(scale)
    result = kapandji_score(hand)
    proven = [proven_unreachable(hand, t) for t in result.targets]
    assert any(proven) == fails
    for t, reached, out in zip(result.targets, result.reached, proven, strict=False):
        if out:
            assert not reached, f"{t.name} is beyond the thumb's reach but counted as reached"
    oracle = [oracle_reaches(hand, t) if not out else False for t, out in zip(result.targets, proven, strict=False)]
    assert any(oracle) == passes
    for t, reached, known in zip(result.targets, result.reached, oracle, strict=False):
        if known:
            assert reached, f"SLSQP reaches {t.name}, the score does not"
    assert_certified(hand, result)


def test_a_shorter_thumb_scores_lower(default_result):
    _, full = default_result
    short = kapandji_score(built_hand(0.6, lock=()))
    assert short.score < full.score
    assert all(
        a or not b for a, b in zip(full.reached, short.reached, strict=False)
    )  # what the short one reaches, the full one does


def test_similar_hands_have_the_same_pattern_and_errors_in_the_ratio_of_their_lengths():
    """Same HB/HL: every length scales with HL, angles do not; the searches scale exactly."""
    a = kapandji_score(fivehand.load_hand(hl=0.16, hb=0.16 * 0.45))
    b = kapandji_score(fivehand.load_hand(hl=0.20, hb=0.20 * 0.45))
    assert a.pattern == b.pattern
    miss = ~np.array(a.reached)
    np.testing.assert_allclose(b.errors[miss], a.errors[miss] * 0.20 / 0.16, rtol=1e-6)

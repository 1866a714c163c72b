"""The screened closing checks of the power-grasp generator equal their unscreened references.

On seeded random hand configurations near an object: the bounding-sphere
screened hand clearance of :mod:`fivehand.synthesis.closing` decides "blocked"
exactly as coal on every registered pair does, and its screened object gap
and nearest shape equal coal on every moving shape. The verifier's and the
candidates' bounding-sphere screens skip only shapes that coal puts farther
than their bound. Pre-shapes are free of self-collision.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from fivehand import HandParameters
from fivehand.hand.names import FINGERS
from fivehand.synthesis.candidates import _preshape
from fivehand.synthesis.closing import OBSTACLE_GAP, _Closing, closing_plan, obstacle_clearance
from fivehand.synthesis.distances import all_distances, coal_transform, min_distance, near_distances
from fivehand.synthesis.hand_model import synthesis_hand
from fivehand.synthesis.object_model import object_model

OBJECTS = {
    "sphere": {"type": "sphere", "radius": 0.03, "mass": 0.1},
    "box": {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.1},
    "cylinder": {"type": "cylinder", "radius": 0.025, "height": 0.08, "mass": 0.1},
    "prism": {"type": "prism", "sides": [0.04, 0.04, 0.04], "length": 0.07, "mass": 0.1},
}


@pytest.fixture(scope="module")
def sh():
    return synthesis_hand(HandParameters())


def _near_the_palm(sh, rng):
    """A random q (25,) within the limits and an unturned object pose (4, 4) near the palm, and its coal pose."""
    hand = sh.hand
    q = rng.uniform(hand.lower, hand.upper)
    T = np.eye(4)
    T[:3, 3] = sh.palm.placement.translation + rng.uniform(-0.03, 0.03, 3) - [0.0, 0.0, 0.04]
    return q, T, coal_transform(T)


def _joint_checkers(sh, om, seed, trials):
    """Per seeded random trial near the palm, each closing joint's checker at that q.

    Yields ``(trial, finger, plan, gap, data, q, Tc, rng)``: ``data`` holds the forward kinematics
    of ``q`` and ``gap`` works on a copy of ``q``; ``Tc`` is the object's coal pose, ``rng`` the
    trials' generator (drawing from it moves the next trials).
    """
    hand = sh.hand
    data = hand.model.createData()
    rng = np.random.default_rng(seed)
    for trial in range(trials):
        q, T, Tc = _near_the_palm(sh, rng)
        for f in FINGERS:
            for plan in closing_plan(sh, f):
                pin.forwardKinematics(hand.model, data, q)
                yield trial, f, plan, _Closing(sh, data, q.copy(), plan, om, Tc, T[:3, 3]), data, q, Tc, rng


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_screened_gaps_equal_coal_on_every_pair(sh, name):
    om = object_model(OBJECTS[name])
    blocked = free = 0
    for trial, f, plan, gap, data, q, Tc, _ in _joint_checkers(sh, om, 7, 40):
        d, k = gap(q[plan.q_index])  # same angle: data unchanged
        reference = obstacle_clearance(sh, data, plan.moving) < OBSTACLE_GAP
        assert (k == -1) == reference, (trial, f, plan.q_index)
        if reference:
            blocked += 1
            continue
        free += 1
        d_ref, k_ref = min_distance(sh, data, list(plan.moving), om, Tc)
        assert d == pytest.approx(d_ref, abs=1e-12)
        assert plan.moving[k] is plan.moving[k_ref] or abs(d - d_ref) < 1e-12
    assert blocked > 0 and free > 0  # both branches were exercised


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_a_sweep_that_reuses_its_pair_distances_decides_blocked_as_coal_does(sh, name):
    """Along a sweep one joint's checker skips pairs its earlier coal distances clear: same verdicts."""
    om = object_model(OBJECTS[name])
    hand = sh.hand
    blocked = free = 0
    for trial, f, plan, gap, data, _, _, rng in _joint_checkers(sh, om, 5, 12):
        i = plan.q_index
        # forward in sweep steps, then back and forth in smaller ones, as a refinement does
        angles = list(np.linspace(hand.lower[i], hand.upper[i], 9)) + list(rng.uniform(hand.lower[i], hand.upper[i], 6))
        for theta in angles:
            d, k = gap(float(theta))
            reference = obstacle_clearance(sh, data, plan.moving) < OBSTACLE_GAP
            assert (k == -1) == reference, (trial, f, i, theta)
            blocked += reference
            free += not reference
    assert blocked > 0 and free > 0


@pytest.fixture(scope="module")
def torus_file(tmp_path_factory):
    """A non-convex mesh whose file frame is neither at its centre of mass nor along its axes."""
    import trimesh

    m = trimesh.creation.torus(0.035, 0.012)
    m.apply_transform(trimesh.transformations.rotation_matrix(0.7, [1.0, 2.0, 0.5]))
    m.apply_translation([0.2, -0.1, 0.05])
    path = tmp_path_factory.mktemp("mesh") / "torus.stl"
    m.export(path)
    return str(path)


@pytest.mark.parametrize("name", [*sorted(OBJECTS), "torus"])
def test_screened_object_distances_skip_only_shapes_beyond_their_bound(sh, name, torus_file):
    spec = {"type": "mesh", "path": torus_file, "mass": 0.08} if name == "torus" else OBJECTS[name]
    om = object_model(spec)
    hand = sh.hand
    data = hand.model.createData()
    rng = np.random.default_rng(11)
    skipped = kept = 0
    for trial in range(30):
        q = rng.uniform(hand.lower, hand.upper)
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        R[:, 2] *= np.sign(np.linalg.det(R))  # a rotation
        T = om.own_pose(R, sh.palm.placement.translation + rng.uniform(-0.04, 0.04, 3) - [0.0, 0.0, 0.03])
        pin.forwardKinematics(hand.model, data, q)
        full = all_distances(sh, data, om, T)  # coal on every shape
        for within in (0.0, 1e-3):
            near = near_distances(sh, data, om, T, within)
            for d, ref in zip(near, full, strict=True):
                if d is None:
                    skipped += 1
                    assert ref.distance > within, (trial, within)
                else:
                    kept += 1
                    assert d.distance == ref.distance
                    assert np.array_equal(d.point_object, ref.point_object)
            best, _ = min_distance(sh, data, sh.shapes, om, coal_transform(T), within=within)
            true = min(r.distance for r in full)
            assert (best == true) if true <= within else (best > within)
    assert skipped > 0 and kept > 0


def test_preshapes_are_free_of_self_collision(sh):
    hand = sh.hand
    data, gdata = hand.model.createData(), pin.GeometryData(hand.collision_model)
    for k in range(30):
        q = _preshape(sh, np.random.default_rng([3, k]), data, gdata)
        if q is None:
            continue
        assert not pin.computeCollisions(hand.model, data, hand.collision_model, gdata, q, False)
        assert np.all(q >= hand.lower) and np.all(q <= hand.upper)

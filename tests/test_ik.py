"""IK: FK targets recovered to 0.1 mm within limits; unreachable targets reported; step QP."""

import numpy as np
import pytest
from conftest import random_q

from fivehand import FINGERS, InvalidParameter, UnknownName
from fivehand._util.errors import NotWithinJointLimits
from fivehand.kinematics import (
    IKTarget,
    LinkPoint,
    build_ik_step,
    point_positions,
    solve_ik,
    solve_ik_step,
    tip_positions,
    within_limits,
)

TOL = 1e-4  # 0.1 mm


def test_all_five_tips_recovered_from_random_configurations(right_hand, rng):
    for q_true in random_q(right_hand, rng, 12):
        P = tip_positions(right_hand, q_true)
        result = solve_ik(right_hand, [(f"{f}_tip", P[k]) for k, f in enumerate(FINGERS)])
        assert result.status == "converged"
        assert within_limits(right_hand, result.q)
        # Independent check: FK again at the returned q.
        reached = tip_positions(right_hand, result.q)
        assert np.max(np.linalg.norm(reached - P, axis=1)) <= TOL
        assert result.residual(right_hand) <= 1e-15


def test_contact_points_on_any_link_recovered(left_hand, rng):
    links = ["index_middle", "thumb_proximal", "ring_distal", "little_metacarpal", "middle_proximal"]
    for q_true in random_q(left_hand, rng, 6):
        points = [LinkPoint(link, rng.uniform(-0.01, 0.01, 3)) for link in links]
        X = point_positions(left_hand, q_true, points)
        q0 = np.clip(q_true + rng.normal(0.0, 0.4, 25), left_hand.lower, left_hand.upper)
        result = solve_ik(left_hand, [IKTarget(p, x) for p, x in zip(points, X, strict=False)], q0=q0)
        assert result.converged
        assert np.max(np.linalg.norm(point_positions(left_hand, result.q, points) - X, axis=1)) <= TOL


def test_a_subset_of_tips_moves_only_its_fingers(right_hand, rng):
    q_true = random_q(right_hand, rng)
    P = tip_positions(right_hand, q_true)
    q0 = right_hand.q_neutral() + 0.05
    result = solve_ik(right_hand, [("index_tip", P[1]), ("thumb_tip", P[0])], q0=q0)
    assert result.converged
    moved = {right_hand.q_index[j] for f in ("index", "thumb") for j in _joints(right_hand, f)}
    still = [i for i in range(25) if i not in moved]
    np.testing.assert_array_equal(result.q[still], q0[still])


def _joints(hand, finger):
    from fivehand import FINGER_JOINTS

    return FINGER_JOINTS[finger]


def test_out_of_reach_target_is_unreachable_with_the_closest_point(right_hand):
    target = np.array([0.6, 0.0, 0.0])  # far beyond the middle finger (HL = 0.19 m)
    result = solve_ik(right_hand, [("middle_tip", target)])
    assert result.status == "unreachable"
    assert within_limits(right_hand, result.q)
    # The closest reachable point is the straightened finger, along the finger's line.
    reach = np.linalg.norm(result.positions[0] - target)
    assert result.errors[0] == pytest.approx(reach, rel=1e-12)
    straight = tip_positions(right_hand, right_hand.q_neutral())[2]
    assert reach <= np.linalg.norm(straight - target) + 1e-6
    assert result.positions[0][0] == pytest.approx(straight[0], abs=2e-4)


def test_mixed_targets_report_unreachable_but_reach_the_reachable(right_hand, rng):
    P = tip_positions(right_hand, random_q(right_hand, rng))
    result = solve_ik(right_hand, [("index_tip", P[1]), ("ring_tip", [0.0, -0.5, 0.3])])
    assert result.status == "unreachable"
    assert result.errors[0] <= TOL and result.errors[1] > 0.2


def test_step_qp_is_the_damped_least_squares_solution_inside_the_box(rng):
    J = rng.normal(size=(6, 25)) * 0.05
    e = rng.normal(size=6) * 1e-3
    w = np.ones(6)
    q = np.zeros(25)
    qp = build_ik_step(J, e, w, q, -np.ones(25), np.ones(25), damping=1.0, max_step=1.0)
    dq = solve_ik_step(qp)
    lam = qp.damping
    np.testing.assert_allclose(lam, 0.5 * e @ e + 1e-10, rtol=1e-12)  # every joint moves every row
    closed_form = np.linalg.solve(J.T @ J + np.diag(lam), J.T @ e)  # box inactive here
    assert np.all(np.abs(closed_form) < 1.0)
    np.testing.assert_allclose(dq, closed_form, atol=1e-9)
    assert qp.kkt_residual(dq) <= 1e-9


def test_step_qp_respects_the_joint_limits(rng):
    J = rng.normal(size=(3, 25)) * 0.05
    e = np.array([1.0, -1.0, 0.5])  # large: the unconstrained step would leave the box
    q = np.zeros(25)
    lower, upper = -0.01 * np.ones(25), 0.02 * np.ones(25)
    qp = build_ik_step(J, e, np.ones(3), q, lower, upper)
    dq = solve_ik_step(qp)
    assert np.all(dq >= lower - 1e-12) and np.all(dq <= upper + 1e-12)
    assert np.any(np.isclose(dq, upper)) or np.any(np.isclose(dq, lower))
    assert qp.kkt_residual(dq) <= 1e-8


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"targets": []}, InvalidParameter, "targets"),
        ({"targets": [("index_nail", [0.1, 0, 0])]}, UnknownName, "index_nail"),
        ({"targets": [("index_tip", [0.1, 0])]}, InvalidParameter, "target"),
        ({"targets": [("index_tip", [0.1, 0, 0])], "tolerance": 0.0}, InvalidParameter, "tolerance"),
        ({"targets": [("index_tip", [0.1, 0, 0])], "max_iterations": 0}, InvalidParameter, "max_iterations"),
        ({"targets": [("index_tip", [0.1, 0, 0])], "weights": [1.0, 2.0]}, InvalidParameter, "weights"),
        ({"targets": [("index_tip", [0.1, 0, 0])], "weights": [-1.0]}, InvalidParameter, "weight"),
        ({"targets": [("index_tip", [0.1, 0, 0])], "q0": np.full(25, 3.0)}, NotWithinJointLimits, "rad"),
    ],
)
def test_bad_arguments_raise(right_hand, kwargs, error, match):
    with pytest.raises(error, match=match):
        solve_ik(right_hand, **kwargs)

"""Design metrics against independent sources: similarity of hands (volumes as HL^3, lengths as HL), the
grasp documents themselves (normal forces from the contact forces and normals, joint torques by virtual work),
numpy / statistics for the spread, a sort-based skyline for the Pareto front, the ANSUR II table of the docs."""

from __future__ import annotations

import math
import re
import statistics
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fivehand
from fivehand import HandParameters
from fivehand.design.anthropometry import PERCENTILES, SAMPLE_SIZES, percentile_hand, percentile_hands
from fivehand.design.grasp_metrics import RESULT_METRICS, run_values, spread
from fivehand.design.kinematic_metrics import KinematicMetrics, kinematic_metrics
from fivehand.design.table import pareto_front
from fivehand.hand.parameters import RATIO_RANGE
from fivehand.synthesis import SynthesisJob, synthesize

DOCS = Path(__file__).parents[1] / "docs" / "design-study.md"


@pytest.fixture(scope="module")
def similar():
    """Two hands of one shape (HB/HL 0.45), HL 0.16 and 0.20 m, on the paper's grid with 3 intervals."""
    return [kinematic_metrics(HandParameters(hl=hl, hb=round(0.45 * hl, 9)), grid=3) for hl in (0.16, 0.20)]


def test_volumes_grow_as_hl_cubed_and_lengths_as_hl_at_fixed_ratio(similar):
    a, b = similar
    k = 0.20 / 0.16
    for f, v in a.hull_cm3.items():
        assert b.hull_cm3[f] == pytest.approx(k**3 * v, rel=1e-9), f
    assert b.hull_hand_cm3 == pytest.approx(k**3 * a.hull_hand_cm3, rel=1e-9)
    for f, v in a.opposition_cm3.items():
        assert v > 0 and b.opposition_cm3[f] == pytest.approx(k**3 * v, rel=1e-6), f
    assert b.envelope_m == pytest.approx(k * a.envelope_m, rel=1e-6)
    assert b.tip_span_m == pytest.approx(k * a.tip_span_m, rel=1e-9)
    assert b.pad_gap_m == pytest.approx(k * a.pad_gap_m, rel=1e-9)
    # the links scale in every direction (the tips carry a fixed nominal 1e-6 kg)
    assert b.mass_kg == pytest.approx(k**3 * a.mass_kg, rel=1e-4)
    assert (a.kapandji_score, a.kapandji_pattern) == (b.kapandji_score, b.kapandji_pattern)


def test_kinematic_metrics_round_trip_and_check_themselves(similar):
    a = similar[0]
    assert KinematicMetrics.from_dict(a.to_dict()) == a
    cols = a.columns()
    assert cols["opposition_total_cm3"] == pytest.approx(sum(a.opposition_cm3.values()))
    assert cols["mass_kg"] == pytest.approx(fivehand.load_hand(a.hand).total_mass)
    bad = a.to_dict() | {"kapandji_pattern": "+" * 10}
    with pytest.raises(fivehand.InvalidParameter, match="kapandji"):
        KinematicMetrics.from_dict(bad)


# -- grasp metrics ----------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def result():
    job = SynthesisJob(
        HandParameters(),
        {"type": "box", "size": [0.10, 0.05, 0.03], "mass": 0.1},
        mu=0.5,
        n_grasps=3,
        max_attempts=40,
        seed=0,
    )
    r = synthesize(job)
    assert len(r.grasps) >= 2, r.reason
    return r


def _virtual_work_torques(grasp) -> np.ndarray:
    """tau_j = sum_i f_i . dp_i/dq_j, each contact point moving with its link (central differences)."""
    hand = grasp.load_hand()
    model, data = hand.model, hand.model.createData()

    def points(q):
        pin.framesForwardKinematics(model, data, q)
        return [data.oMf[model.getFrameId(c.link)] for c in grasp.contacts]

    base = points(grasp.q)
    local = [M.actInv(c.position) for M, c in zip(base, grasp.contacts, strict=False)]
    tau = np.zeros(model.nv)
    h = 1e-7
    for j in range(model.nv):
        dq = np.zeros(model.nq)
        dq[j] = h
        plus = [M.act(p) for M, p in zip(points(grasp.q + dq), local, strict=False)]
        minus = [M.act(p) for M, p in zip(points(grasp.q - dq), local, strict=False)]
        tau[j] = sum(c.force @ (a - b) / (2 * h) for c, a, b in zip(grasp.contacts, plus, minus, strict=False))
    return tau


def test_run_metrics_mean_what_they_say(result):
    v = run_values(result)
    assert list(v) == list(RESULT_METRICS)
    eps = [g.metrics["epsilon"] for g in result.grasps]
    assert v["success_rate"] == len(result.grasps) / result.attempts
    assert v["n_grasps"] == len(result.grasps)
    assert v["best_epsilon"] == max(eps) and v["median_epsilon"] == statistics.median(eps)
    weight = 0.1 * 9.81
    normal = [sum(float(c.force @ c.normal) for c in g.contacts) for g in result.grasps]  # from the contacts
    assert v["force_ratio"] == pytest.approx(min(normal) / weight, rel=1e-6)
    tau = _virtual_work_torques(result.grasps[0])
    assert v["best_torque_nm"] == pytest.approx(np.abs(tau).max(), rel=1e-5, abs=1e-9)


def test_a_run_without_grasps_has_zero_quality_and_no_force(right_hand):
    job = SynthesisJob(
        HandParameters(), {"type": "box", "size": [0.3, 0.3, 0.3], "mass": 0.5}, mu=0.5, n_grasps=1, max_attempts=5
    )
    r = synthesize(job)
    assert r.grasps == () and r.attempts == 0
    v = run_values(r)
    assert (v["success_rate"], v["n_grasps"], v["best_epsilon"], v["median_epsilon"]) == (0, 0, 0, 0)
    assert math.isnan(v["force_ratio"]) and math.isnan(v["best_torque_nm"])


@given(st.lists(st.one_of(st.floats(-1e6, 1e6), st.just(math.nan)), max_size=8))
def test_spread_is_the_sample_statistics_of_the_finite_values(values):
    s = spread(values)
    finite = [v for v in values if math.isfinite(v)]
    assert s["n"] == len(finite)
    if not finite:
        assert all(math.isnan(s[k]) for k in ("mean", "std", "min", "max"))
        return
    assert s["mean"] == pytest.approx(statistics.fmean(finite), rel=1e-9, abs=1e-6)
    assert (s["min"], s["max"]) == (min(finite), max(finite))
    if len(finite) > 1:
        assert s["std"] == pytest.approx(statistics.stdev(finite), rel=1e-6, abs=1e-6)
    else:
        assert math.isnan(s["std"])


def _skyline(points: dict, directions) -> set:
    """2-D Pareto front characterised by columns: a point is on it when it has the best y among the
    points of its x, and a better y than every point of a better x."""
    sx = 1 if directions[0] == "max" else -1
    sy = 1 if directions[1] == "max" else -1
    p = {k: (sx * x, sy * y) for k, (x, y) in points.items()}
    front = set()
    for k, (x, y) in p.items():
        same = max(yy for xx, yy in p.values() if xx == x)
        better = [yy for xx, yy in p.values() if xx > x]
        if y == same and (not better or y > max(better)):
            front.add(k)
    return front


@settings(max_examples=60)
@given(
    st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=1, max_size=12),
    st.sampled_from(["max", "min"]),
    st.sampled_from(["max", "min"]),
)
def test_pareto_front_is_the_skyline(pts, dx, dy):
    points = {f"h{i}": (float(x), float(y)) for i, (x, y) in enumerate(pts)}
    assert set(pareto_front(points, (dx, dy))) == _skyline(points, (dx, dy))


# -- anthropometry -----------------------------------------------------------------------------------------


def test_percentile_hands_are_the_documented_ansur_numbers_and_valid_hands():
    """The table in docs/design-study.md and the code hold the same numbers, and every hand builds."""
    text = DOCS.read_text(encoding="utf-8")
    for sex in ("female", "male"):
        assert f"{SAMPLE_SIZES[sex]:,}" in text
        for p in (5, 50, 95):
            hl, hb = PERCENTILES[sex][p]
            assert re.search(rf"\|\s*{sex}\s*\|\s*{p}\s*\|\s*{hl}\s*\|\s*{hb}\s*\|", text), (sex, p)
    hands = percentile_hands()
    assert len(hands) == 6
    for h in hands:
        assert RATIO_RANGE[0] <= h.hb / h.hl <= RATIO_RANGE[1]
        h.parameters()
    # each length grows with the percentile, and men's hands are larger at each percentile
    for sex in ("female", "male"):
        assert [percentile_hand(sex, p).hl for p in (5, 50, 95)] == sorted(
            percentile_hand(sex, p).hl for p in (5, 50, 95)
        )
    assert all(percentile_hand("male", p).hb > percentile_hand("female", p).hb for p in (5, 50, 95))
    with pytest.raises(fivehand.InvalidParameter, match="percentile=25"):
        percentile_hand("male", 25)

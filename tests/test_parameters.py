"""Bad hand parameters raise InvalidParameter naming the value and the allowed range."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fivehand
from fivehand import HB_RANGE, HL_RANGE, RATIO_RANGE, HandParameters, InvalidParameter


@pytest.mark.parametrize(
    "kwargs,name",
    [
        ({"hl": 0.0}, "hl"),
        ({"hl": -0.19}, "hl"),
        ({"hl": float("nan")}, "hl"),
        ({"hl": float("inf")}, "hl"),
        ({"hl": "abc"}, "hl"),
        ({"hl": None}, "hl"),
        ({"hl": True}, "hl"),
        ({"hl": [0.19]}, "hl"),
        ({"hl": 0.6}, "hl"),
        ({"hl": 0.04}, "hl"),
        ({"hb": 0.0}, "hb"),
        ({"hb": -1}, "hb"),
        ({"hb": float("nan")}, "hb"),
        ({"hb": float("-inf")}, "hb"),
        ({"hb": "x"}, "hb"),
        ({"hb": 0.3}, "hb"),
        ({"hl": 0.19, "hb": 0.05}, "hb/hl"),
        ({"hl": 0.19, "hb": 0.12}, "hb/hl"),
        ({"side": "up"}, "side"),
        ({"side": "Right"}, "side"),
        ({"side": 1}, "side"),
        ({"proportions": "vitruvian"}, "proportions"),
        ({"radius_scale": 0.0}, "radius_scale"),
        ({"density": -5}, "density"),
    ],
)
def test_bad_parameters_raise(kwargs, name):
    with pytest.raises(InvalidParameter) as err:
        HandParameters(**kwargs)
    assert err.value.name == name
    assert name in str(err.value) and "allowed" in str(err.value)
    assert isinstance(err.value, fivehand.FivehandError) and isinstance(err.value, ValueError)


def test_urdf_string_validates():
    with pytest.raises(InvalidParameter, match=r"hl=-1.*\[0.05, 0.5\] m"):
        fivehand.urdf_string(hl=-1)
    with pytest.raises(InvalidParameter, match="side"):
        fivehand.urdf_string(side="middle")


@settings(max_examples=200, deadline=None)
@given(hl=st.floats(allow_nan=True, allow_infinity=True), hb=st.floats(allow_nan=True, allow_infinity=True))
def test_parameters_accept_exactly_the_documented_ranges(hl, hb):
    ok = (
        math.isfinite(hl)
        and math.isfinite(hb)
        and HL_RANGE[0] <= hl <= HL_RANGE[1]
        and HB_RANGE[0] <= hb <= HB_RANGE[1]
        and RATIO_RANGE[0] <= hb / hl <= RATIO_RANGE[1]
    )
    if ok:
        p = HandParameters(hl=hl, hb=hb)
        assert (p.hl, p.hb) == (hl, hb)
    else:
        with pytest.raises(InvalidParameter):
            HandParameters(hl=hl, hb=hb)


def test_parameters_are_frozen_and_coerced():
    p = HandParameters(hl="0.19", hb=9e-2)
    assert p.hl == 0.19 and isinstance(p.hl, float)
    with pytest.raises(AttributeError):
        p.hl = 0.2  # type: ignore[misc]


def test_hand_lookup_errors(right_hand):
    with pytest.raises(fivehand.UnknownName, match="finger 'pinky'"):
        right_hand.finger_q_indices("pinky")
    with pytest.raises(fivehand.UnknownName, match="joint"):
        right_hand.q_from_angles({"index_mcp": 0.1})
    with pytest.raises(InvalidParameter, match=r"q.shape"):
        right_hand.tip_positions([0.0] * 24)
    with pytest.raises(InvalidParameter, match="finite"):
        right_hand.tip_positions([float("nan")] * 25)

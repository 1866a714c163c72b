"""Joint drive gains: levers from Tables 1-2, kp = k r^2, validation."""

import math

import pytest

from fivehand import HandParameters, InvalidParameter
from fivehand.hand.actuators import joint_gains, joint_levers
from fivehand.hand.names import JOINTS


@pytest.mark.parametrize("hl, hb", [(0.19, 0.09), (0.15, 0.07), (0.21, 0.1)])
def test_levers_are_the_distal_segment_sums_of_tables_1_2(hl, hb):
    lev = joint_levers(HandParameters(hl=hl, hb=hb))
    # Table 2 ratios (paper proportions), independent of hand_data.yaml
    assert lev["index_dip_flex"] == pytest.approx(0.097 * hl, rel=1e-12)
    assert lev["index_pip_flex"] == pytest.approx((0.143 + 0.097) * hl, rel=1e-12)
    assert lev["middle_mcp_abd"] == pytest.approx((0.277 + 0.170 + 0.108) * hl, rel=1e-12)
    assert lev["thumb_ip_flex"] == pytest.approx(0.158 * hl, rel=1e-12)
    assert lev["thumb_tm_flex"] == pytest.approx((0.251 + 0.196 + 0.158) * hl, rel=1e-12)
    little_meta = math.hypot(0.295 * hl, 0.179 * hb)
    assert lev["little_cmc_abd"] == pytest.approx(little_meta + (0.206 + 0.117 + 0.093) * hl, rel=1e-12)


def test_gains_follow_the_formula_and_scale_with_size_and_weight():
    small, large = joint_gains(HandParameters(hl=0.15, hb=0.07)), joint_gains(HandParameters(hl=0.30, hb=0.14))
    heavy = joint_gains(HandParameters(hl=0.15, hb=0.07, density=2200.0))
    for j in JOINTS:
        # 2000 N/m at the reference hand, times density x HB^2 relative to it
        assert small.kp[j] == pytest.approx(2000.0 * (0.07 / 0.09) ** 2 * small.lever[j] ** 2)
        assert small.kv[j] == pytest.approx(0.05 * small.kp[j])
        assert small.armature[j] == pytest.approx(1e-4 * small.kp[j])
        assert small.damping[j] == pytest.approx(0.1 * small.kv[j])
        # twice the size: levers x2, HB^2 x4 -> kp x16, as the gravity torques (mass x8, lever x2)
        assert large.kp[j] / small.kp[j] == pytest.approx(16.0, rel=1e-9)
        assert heavy.kp[j] / small.kp[j] == pytest.approx(2.0, rel=1e-9)
    assert joint_gains().tip_stiffness == 2000.0
    fixed = joint_gains(HandParameters(hl=0.30, hb=0.14), tip_stiffness=2000.0)
    assert fixed.kp["index_dip_flex"] == pytest.approx(2000.0 * fixed.lever["index_dip_flex"] ** 2)


@pytest.mark.parametrize("kwargs", [{"tip_stiffness": 0.0}, {"tip_stiffness": float("nan")}, {"damping_time": -1}])
def test_bad_gain_arguments_are_refused(kwargs):
    with pytest.raises(InvalidParameter):
        joint_gains(**kwargs)

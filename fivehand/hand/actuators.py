"""Joint drives: the position-servo stiffness and damping of the hand's 25 joints.

One model serves two places, so a simulated hand and an analysed hand are the
same hand:

* the MJCF export gives every joint a position actuator with these ``kp`` and
  ``kv`` (and a ``forcerange`` of +-tau_max);
* compliance analysis takes ``kp`` as the default joint stiffness Kq.

The gains scale with the hand: a joint's stiffness is set so that, acting
alone, it gives the fingertip a translational stiffness of ``tip_stiffness``
[N/m] in the straight (neutral) pose::

    kp_j = tip_stiffness * r_j**2            [N m / rad]
    kv_j = damping_time * kp_j               [N m s / rad]

where ``r_j`` [m] is the lever of joint j, the distance from the joint to its
fingertip along the straight finger (the sum of the segment lengths distal to
it, Tables 1-2). Proximal joints, with long levers, are therefore stiffer.

By default the tip stiffness scales with the hand's weight per unit finger
length, density x HB^2 (the links are solids of radii proportional to HB)::

    tip_stiffness = TIP_STIFFNESS * (density / 1100) * (HB / 0.09)**2

so the default hand (HL 0.19 m, HB 0.09 m, 1100 kg/m^3) gets 2000 N/m, and
since a joint's gravity torque grows as density HB^2 HL^2 like kp, every hand
sags the same angle under its own weight (about 0.06 deg at the keyframes).
kp therefore grows as density HB^2 HL^2, with size and with mass.

The MJCF export also states each joint's armature (the reflected inertia of
its drive) and passive damping, from the same kp::

    armature_j = kp_j * SERVO_TIME**2        [kg m^2]
    damping_j  = PASSIVE_DAMPING * kv_j      [N m s / rad]

so a servo alone on its armature has the natural frequency 1 / SERVO_TIME
(100 rad/s): 0.2 rad per 2 ms MuJoCo step, well inside the stability limit of
2 for the explicit position gain (MuJoCo's ``implicitfast`` integrator treats
kv and the damping implicitly). Shadow's Menagerie model uses 2e-4 kg m^2 on
every joint; these give 1.8e-3 (MCP) to 6.8e-5 kg m^2 (DIP) on the default hand.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from .._util.validation import number_in_range
from .names import FINGER_JOINTS, FINGERS, JOINTS
from .parameters import HandParameters

#: Fingertip stiffness one joint gives at the neutral pose [N/m], on the
#: reference hand (REFERENCE_HB, REFERENCE_DENSITY); other hands scale it.
TIP_STIFFNESS = 2000.0
#: The hand breadth [m] and density [kg/m^3] at which the tip stiffness is TIP_STIFFNESS.
REFERENCE_HB = 0.09
REFERENCE_DENSITY = 1100.0
#: Default damping time constant kv / kp [s].
DAMPING_TIME = 0.05
#: Allowed tip stiffness [N/m] and damping time [s].
TIP_STIFFNESS_RANGE = (1.0, 1e6)
DAMPING_TIME_RANGE = (0.0, 10.0)
#: Armature time constant sqrt(armature / kp) [s].
SERVO_TIME = 0.01
#: Passive joint damping as a fraction of the servo's kv.
PASSIVE_DAMPING = 0.1

#: Index of the first segment distal to each joint of each finger, in the
#: finger's segment list (metacarpal, proximal, [middle,] distal); every segment
#: from that index on is part of the joint's lever.
_FIRST_DISTAL_SEGMENT: dict[str, tuple[int, ...]] = {
    "thumb": (0, 0, 1, 1, 2),  # tm_abd, tm_flex, mcp_abd, mcp_flex, ip_flex
    "index": (1, 1, 2, 3),  # mcp_abd, mcp_flex, pip, dip
    "middle": (1, 1, 2, 3),
    "ring": (0, 0, 1, 1, 2, 3),  # cmc_abd, cmc_flex, mcp_abd, mcp_flex, pip, dip
    "little": (0, 0, 1, 1, 2, 3),
}


@dataclass(frozen=True)
class JointGains:
    """Position-servo gains of the 25 joints, by joint name.

    Attributes:
        kp: Stiffness [N m/rad] per joint.
        kv: Damping [N m s/rad] per joint.
        lever: The lever r_j [m] each ``kp`` was computed from.
        tip_stiffness: The fingertip stiffness [N/m] the gains were set for.
        damping_time: kv / kp [s].
        armature: Reflected drive inertia [kg m^2] per joint (kp * SERVO_TIME^2).
        damping: Passive joint damping [N m s/rad] per joint (PASSIVE_DAMPING * kv).
    """

    kp: Mapping[str, float]
    kv: Mapping[str, float]
    lever: Mapping[str, float]
    tip_stiffness: float
    damping_time: float
    armature: Mapping[str, float]
    damping: Mapping[str, float]

    def kp_vector(self, q_index: Mapping[str, int]) -> np.ndarray:
        """``kp`` as an array (25,) [N m/rad] ordered by ``q_index`` (e.g. ``Hand.q_index``)."""
        return _vector(self.kp, q_index)

    def kv_vector(self, q_index: Mapping[str, int]) -> np.ndarray:
        """``kv`` as an array (25,) [N m s/rad] ordered by ``q_index``."""
        return _vector(self.kv, q_index)


def joint_levers(params: HandParameters) -> dict[str, float]:
    """The lever r_j [m] of every joint: distance to its fingertip along the straight finger."""
    lengths = params.segment_lengths()
    out = {}
    for f in FINGERS:
        for joint, first in zip(FINGER_JOINTS[f], _FIRST_DISTAL_SEGMENT[f], strict=False):
            out[joint] = float(sum(lengths[f][first:]))
    return out


def default_tip_stiffness(params: HandParameters) -> float:
    """TIP_STIFFNESS scaled by density x HB^2 (module doc) [N/m]."""
    return TIP_STIFFNESS * (params.density / REFERENCE_DENSITY) * (params.hb / REFERENCE_HB) ** 2


def joint_gains(
    params: HandParameters | None = None, *, tip_stiffness: float | None = None, damping_time: float = DAMPING_TIME
) -> JointGains:
    """The position-servo gains of ``params`` 's hand (formula in the module doc).

    Args:
        params: The hand; default ``HandParameters()``.
        tip_stiffness: Fingertip stiffness one joint gives [N/m], in ``TIP_STIFFNESS_RANGE``;
            default :func:`default_tip_stiffness` (2000 N/m on the default hand).
        damping_time: kv / kp [s], in ``DAMPING_TIME_RANGE``.

    Raises:
        InvalidParameter: a value outside its range.
    """
    params = HandParameters() if params is None else params
    if tip_stiffness is None:
        tip_stiffness = default_tip_stiffness(params)
    k = number_in_range("tip_stiffness", tip_stiffness, *TIP_STIFFNESS_RANGE, "N/m")
    t = number_in_range("damping_time", damping_time, *DAMPING_TIME_RANGE, "s")
    levers = joint_levers(params)
    kp = {j: k * levers[j] ** 2 for j in JOINTS}
    kv = {j: t * kp[j] for j in JOINTS}
    armature = {j: kp[j] * SERVO_TIME**2 for j in JOINTS}
    damping = {j: PASSIVE_DAMPING * kv[j] for j in JOINTS}
    return JointGains(
        MappingProxyType(kp),
        MappingProxyType(kv),
        MappingProxyType(levers),
        k,
        t,
        MappingProxyType(armature),
        MappingProxyType(damping),
    )


def _vector(values: Mapping[str, float], q_index: Mapping[str, int]) -> np.ndarray:
    out = np.zeros(len(JOINTS))
    for name, value in values.items():
        out[q_index[name]] = value
    return out

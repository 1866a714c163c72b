"""The seed paper's Eq. 1: standard Denavit-Hartenberg tables of each finger.

Eq. 1 is the standard DH link transform

    T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)

    = [[cos q, -sin q cos a, sin q sin a, L cos q],
       [sin q, cos q cos a, -cos q sin a, L sin q],
       [0, sin a, cos a, d],
       [0, 0, 0, 1]]

with q = joint angle + offset and L = a_i. A finger's tip pose in the wrist
frame is ``base @ T_1 @ ... @ T_n @ tool``, where ``base`` is the fixed
transform from the wrist to the DH frame 0 of the finger's first joint and
``tool`` turns the last DH frame into the ``{finger}_tip`` frame of the URDF
(x along the distal segment, y the flexion axis).

This is an implementation independent of the URDF: it is built from
``hand_data.yaml`` and :class:`~fivehand.HandParameters` alone, so tests can
compare it with Pinocchio's forward kinematics.

DH rows for a 2-DoF joint (abduction about sigma*z, then flexion about y) are
``(0, 0, 0, -sigma*pi/2)`` and ``(0, 0, L, alpha_next)``, where L is the
segment after the joint and ``alpha_next = sigma_next*pi/2`` when another
2-DoF joint follows (ring and little CMC -> MCP, thumb TM -> MCP), else 0.
Here sigma = side_sign * abduction_sign (the left hand flips local z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._util.errors import InvalidParameter
from .._util.validation import choice
from .data import hand_data
from .names import FINGER_JOINTS, FINGERS
from .parameters import HandParameters


@dataclass(frozen=True)
class FingerDH:
    """Standard DH description of one finger.

    Attributes:
        finger: Finger name.
        joints: Joint names in chain order, one per DH row.
        table: shape (n, 4): columns theta_offset [rad], d [m], a [m], alpha [rad].
        base: shape (4, 4): wrist -> DH frame 0.
        tool: shape (4, 4): last DH frame -> ``{finger}_tip`` frame.
    """

    finger: str
    joints: tuple[str, ...]
    table: np.ndarray
    base: np.ndarray
    tool: np.ndarray

    def tip_transform(self, q: np.ndarray) -> np.ndarray:
        """Tip pose in the wrist frame, shape (4, 4), for joint angles ``q`` (n,) [rad]."""
        q = np.asarray(q, dtype=float)
        if q.shape != (len(self.joints),):
            raise InvalidParameter(f"q.shape for {self.finger}", q.shape, f"({len(self.joints)},)")
        T = self.base.copy()
        for (offset, d, a, alpha), qi in zip(self.table, q, strict=False):
            T = T @ dh_matrix(qi + offset, d, a, alpha)
        return T @ self.tool

    def tip_positions(self, Q: np.ndarray) -> np.ndarray:
        """Tip positions [m] for many configurations: ``Q`` (N, n) -> (N, 3)."""
        Q = np.asarray(Q, dtype=float)
        if Q.ndim != 2 or Q.shape[1] != len(self.joints):
            raise InvalidParameter(f"Q.shape for {self.finger}", Q.shape, f"(N, {len(self.joints)})")
        T = np.broadcast_to(self.base, (len(Q), 4, 4))
        for (offset, d, a, alpha), qi in zip(self.table, Q.T, strict=False):
            T = T @ dh_matrices(qi + offset, d, a, alpha)
        return (T @ self.tool)[:, :3, 3]


def dh_matrix(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """The paper's Eq. 1 for one link, shape (4, 4)."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def dh_matrices(theta: np.ndarray, d: float, a: float, alpha: float) -> np.ndarray:
    """Eq. 1 for many angles at once: ``theta`` (N,) -> (N, 4, 4)."""
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    T = np.zeros((len(theta), 4, 4))
    T[:, 0, 0], T[:, 0, 1], T[:, 0, 2], T[:, 0, 3] = ct, -st * ca, st * sa, a * ct
    T[:, 1, 0], T[:, 1, 1], T[:, 1, 2], T[:, 1, 3] = st, ct * ca, -ct * sa, a * st
    T[:, 2, 1], T[:, 2, 2], T[:, 2, 3] = sa, ca, d
    T[:, 3, 3] = 1.0
    return T


def finger_dh(params: HandParameters, finger: str) -> FingerDH:
    """The DH description of ``finger`` for the hand ``params``."""
    choice("finger", finger, FINGERS)
    data = hand_data()
    s = params.mirror
    sigma = s * int(data["abduction_sign"][finger])
    lengths = params.segment_lengths()[finger]
    half_pi = math.pi / 2.0
    hl, hb = params.hl, params.hb
    bx, by = data["palm"]["base"][finger]
    origin = np.array([bx * hl, s * by * hb, 0.0])

    if finger == "thumb":
        roll, pitch, yaw = (math.radians(v) for v in data["thumb_rest_rpy_deg"])
        rest = _rz(s * yaw) @ _ry(pitch) @ _rx(s * roll)
    else:
        mx, my = data["palm"]["mcp"][finger]
        rest = _rz(s * math.atan2((my - by) * hb, (mx - bx) * hl))
    base = _homogeneous(rest, origin)

    rows: list[tuple[float, float, float, float]] = []
    if finger in ("index", "middle"):
        # Fixed metacarpal: frame 0 sits at the MCP centre.
        base = base @ _homogeneous(np.eye(3), np.array([lengths[0], 0.0, 0.0]))
        phalanges = lengths[1:]
    else:
        # 2-DoF base joint (thumb TM, ring/little CMC) then the metacarpal,
        # which ends at the next 2-DoF joint (the MCP) with the same sigma.
        rows += [(0.0, 0.0, 0.0, -sigma * half_pi), (0.0, 0.0, lengths[0], sigma * half_pi)]
        phalanges = lengths[1:]
    rows.append((0.0, 0.0, 0.0, -sigma * half_pi))  # MCP abduction
    rows += [(0.0, 0.0, length, 0.0) for length in phalanges]  # MCP flex, PIP/IP, DIP
    base = base @ _homogeneous(np.diag([1.0, sigma, sigma]), np.zeros(3))
    tool = _homogeneous(_rx(half_pi), np.zeros(3))
    table = np.array(rows)
    if len(table) != len(FINGER_JOINTS[finger]):  # a bug here, not bad input
        raise AssertionError(f"DH table of {finger} has {len(table)} rows")
    return FingerDH(finger, FINGER_JOINTS[finger], table, base, tool)


def hand_dh(params: HandParameters) -> dict[str, FingerDH]:
    """DH descriptions of all five fingers: ``{finger: FingerDH}``."""
    return {f: finger_dh(params, f) for f in FINGERS}


def _homogeneous(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

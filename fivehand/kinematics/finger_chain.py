"""Vectorised fingertip forward kinematics for millions of configurations.

A finger is a serial chain of revolute joints about principal axes of their
own frames (abduction about +-z, flexion about y). For joint k with fixed
placement (R_k, t_k) in its parent's frame and motion ``Rot_k(q_k)``, the tip
offset c in the last joint frame maps to the wrist frame as

    p = t_0 + R_0 Rot_0(q_0) (t_1 + R_1 Rot_1(q_1) (... (t_{n-1} + R_{n-1} Rot_{n-1}(q_{n-1}) c)))

evaluated from the tip inward on whole arrays of configurations, one numpy
pass per joint and coordinate: no Python loop over configurations. The
rotations need only cos q_k and sin q_k; the paper's grid takes them from a
table of the n + 1 grid values, so it computes no trigonometry per point.

The chain is read from the Pinocchio model itself (placements, axes, tip
frame), so it is the same kinematics evaluated by different arithmetic;
tests compare it with ``pinocchio.framesForwardKinematics`` to 1e-12 m.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, TypeAlias

import numpy as np
import pinocchio as pin

from .._util.errors import InvalidParameter, ModelError
from .._util.validation import choice
from ..hand.names import FINGERS

if TYPE_CHECKING:
    from ..hand.hand import Hand

#: One coordinate of a chunk of points: an array (m,), a constant, or None for zero.
_Coordinate: TypeAlias = "np.ndarray | float | None"

#: Configurations evaluated per numpy pass (keeps the work arrays in cache).
CHUNK = 8192


@dataclass(frozen=True, eq=False)
class ChainJoint:
    """One revolute joint of a :class:`FingerChain`.

    Attributes:
        name: Joint name.
        rotation: shape (3, 3), fixed placement rotation in the parent frame,
            or None when it is the identity.
        translation: shape (3,) [m], fixed placement translation.
        axis: 0, 1 or 2: the principal axis (x, y, z) of the joint frame.
        sign: +1.0 or -1.0: the joint turns about ``sign * e_axis``.
    """

    name: str
    rotation: np.ndarray | None
    translation: np.ndarray
    axis: int
    sign: float


@dataclass(frozen=True, eq=False)
class FingerChain:
    """The kinematic chain of one finger, for batched tip positions.

    Attributes:
        finger: Finger name.
        joints: The joints, proximal to distal.
        tip: shape (3,) [m], the tip point in the last joint's frame.
        lower, upper: shape (n,) [rad], joint limits.
    """

    finger: str
    joints: tuple[ChainJoint, ...]
    tip: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    @property
    def dof(self) -> int:
        """Number of joints n."""
        return len(self.joints)

    def tip_positions(self, Q: np.ndarray) -> np.ndarray:
        """Tip positions [m] in the wrist frame: ``Q`` (N, n) [rad] -> (N, 3)."""
        Q = np.asarray(Q, dtype=float)
        if Q.ndim != 2 or Q.shape[1] != self.dof:
            raise InvalidParameter(f"Q.shape for {self.finger}", Q.shape, f"(N, {self.dof})")
        out = np.empty((len(Q), 3))
        for start in range(0, len(Q), CHUNK):
            qt = np.ascontiguousarray(Q[start : start + CHUNK].T)
            out[start : start + CHUNK] = self.tip_from_trig(np.cos(qt), np.sin(qt)).T
        return out

    def tip_from_trig(self, C: np.ndarray, S: np.ndarray) -> np.ndarray:
        """Tip positions from cosines ``C`` and sines ``S`` of the joints, (n, N) -> (3, N) [m]."""
        v: list = [float(x) if x != 0.0 else None for x in self.tip]
        for k in range(self.dof - 1, -1, -1):
            joint = self.joints[k]
            v = _rotate(v, joint.axis, C[k], S[k] if joint.sign > 0 else -S[k])
            if joint.rotation is not None:
                v = _matvec(joint.rotation, v)
            v = [_add(vi, ti) for vi, ti in zip(v, joint.translation, strict=False)]
        n = C.shape[1]
        return np.stack([np.broadcast_to(0.0 if vi is None else vi, (n,)) for vi in v])


def finger_chain(hand: Hand, finger: str) -> FingerChain:
    """The :class:`FingerChain` of ``finger`` read from ``hand.model``; ModelError if unsupported."""
    choice("finger", finger, FINGERS)
    model = hand.model
    ids = hand.finger_joint_ids[finger]
    joints = []
    for k, jid in enumerate(ids):
        if k > 0 and model.parents[jid] != ids[k - 1]:
            raise ModelError(f"{model.names[jid]} is not the child of {model.names[ids[k - 1]]}")
        axis, sign = _principal_axis(model.joints[jid], model.names[jid])
        M = model.jointPlacements[jid]
        R = None if np.allclose(M.rotation, np.eye(3), rtol=0.0, atol=0.0) else M.rotation.copy()
        joints.append(ChainJoint(model.names[jid], R, M.translation.copy(), axis, sign))
    if model.parents[ids[0]] != 0:
        raise ModelError(f"{finger}'s first joint is not attached to the wrist")
    tip = model.frames[hand.tip_frame_ids[finger]]
    if tip.parentJoint != ids[-1]:
        raise ModelError(f"{finger}_tip is not on the finger's last joint")
    q = list(hand.finger_q_indices(finger))
    return FingerChain(finger, tuple(joints), tip.placement.translation.copy(), hand.lower[q], hand.upper[q])


def hand_chains(hand: Hand) -> dict[str, FingerChain]:
    """``{finger: FingerChain}`` for the five fingers."""
    return {f: finger_chain(hand, f) for f in FINGERS}


def _principal_axis(joint: pin.JointModel, name: str) -> tuple[int, float]:
    short = joint.shortname()
    fixed = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}
    if short in fixed:
        return fixed[short], 1.0
    if short == "JointModelRevoluteUnaligned":
        axis = np.asarray(joint.extract().axis, dtype=float)
        k = int(np.argmax(np.abs(axis)))
        if abs(abs(axis[k]) - 1.0) < 1e-15 and np.count_nonzero(axis) == 1:
            return k, float(np.sign(axis[k]))
    raise ModelError(f"joint {name} ({short}) does not turn about a principal axis of its frame")


def _add(a: _Coordinate, b: float) -> _Coordinate:
    if b == 0.0:
        return a
    return b if a is None else a + b


def _rotate(v: list, axis: int, c: np.ndarray, s: np.ndarray) -> list:
    """Rotate v = [x, y, z] (arrays, floats or None for zero) about ``axis`` by (c, s)."""
    i, j = {0: (1, 2), 1: (2, 0), 2: (0, 1)}[axis]  # right-handed (i, j, axis)
    a, b = v[i], v[j]
    out = list(v)
    # [a'; b'] = [[c, -s], [s, c]] [a; b]
    out[i] = _lin(c, a, -1.0, s, b)
    out[j] = _lin(s, a, 1.0, c, b)
    return out


def _lin(p: np.ndarray, a: _Coordinate, sign: float, r: np.ndarray, b: _Coordinate) -> _Coordinate:
    """P * a + sign * r * b, with None meaning zero."""
    first = None if a is None else p * a
    if b is None:
        return first
    second = r * b
    if first is None:
        return second if sign > 0 else -second
    return first + second if sign > 0 else first - second


def _matvec(R: np.ndarray, v: list) -> list:
    out = []
    for row in R:
        acc = None
        for rij, vj in zip(row, v, strict=False):
            if vj is None or rij == 0.0:
                continue
            term = rij * vj
            acc = term if acc is None else acc + term
        out.append(acc)
    return out

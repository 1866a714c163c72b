"""Closing a finger on the object, GraspIt-style: the power-grasp half of :mod:`.candidates`.

:func:`close_finger` closes a finger's flexion joints in turn, proximal first.
Each joint sweeps from where it is towards its upper limit in steps of
:data:`CLOSE_STEP` and stops when a link it moves first comes within
:data:`CLOSE_GAP` of the object, or comes within :data:`OBSTACLE_GAP` of the
rest of the hand (the hand's registered self-collision pairs). Between the
last free step and the first touching one, the stop is found by false
position on the signed gap (Illinois rule; bisection when the touching end is
blocked by the hand), until the gap is in (0, CLOSE_GAP], or, while the
touching end is blocked by the hand, until the bracket is narrower than
:data:`BLOCKED_TOL` (the stop is then its free end). A touch by the
joint's own link lets the next joint close; a touch by a more distal link
ends the finger.

What the joint moves is fixed per (finger, joint) and precomputed once per
hand (:func:`closing_plan`): the moving shapes, their obstacle pairs and the
bounding-sphere radii. Per step only the moving shapes are placed; bounding
spheres screen both the object (shapes whose sphere cannot be the nearest are
skipped) and the hand pairs (coal only for pairs whose spheres are within
:data:`OBSTACLE_GAP`, and within one joint's sweep only for pairs whose last coal
distance, less the most the turn since can have closed it, does not clear it).
The screens are exact: a bounding-sphere gap is a lower bound of the signed
distance (also of minus a penetration depth), and a turn of ``d_theta`` moves no
point of a moving shape farther than its distance from the joint times ``d_theta``.
Gaps to the object are :mod:`.distances`' (cores swept by balls, the object's
real surface; a non-convex mesh screened by its hull above :data:`SCREEN`).
Nothing here is trusted: :func:`.verify.verify_grasp` checks every candidate.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from .distances import coal_transform, core_distance, shape_core
from .hand_model import ContactShape, SynthesisHand
from .object_model import ObjectModel

#: Gap [m] a closing joint stops at (well below the 1 mm contact tolerance).
CLOSE_GAP = 3e-4
#: Clearance [m] a closing finger keeps from the rest of the hand.
OBSTACLE_GAP = 1e-3
#: Sweep step of a closing joint [rad].
CLOSE_STEP = 0.12
#: Most gap evaluations when refining a stop.
REFINE_STEPS = 30
#: Width [rad] at which a bracket whose closed end is blocked by the hand ends (at ~10 cm from the
#: joint, 0.1 mm of the 1 mm the finger keeps from the hand).
BLOCKED_TOL = 1e-3
#: A hand pair is cleared without coal when its last distance, less the most the joint has turned
#: it since, exceeds OBSTACLE_GAP by this [m] (100 x coal's GJK tolerance: the same decision as coal's).
SWEEP_MARGIN = 1e-4
#: Gaps above this [m] may be lower bounds (a non-convex mesh measured by its hull, see
#: :mod:`.distances`): every decision of the closing is made below it.
SCREEN = 5e-3

_HAND_REQ = coal.DistanceRequest()


@dataclass(frozen=True, eq=False)
class JointPlan:
    """What one closing joint moves.

    Attributes:
        q_index: The joint's index in q.
        moving: The shapes it moves (its own link and those distal to it).
        own: Positions in ``moving`` of the shapes on the joint's own link.
        moving_index: Indices of ``moving`` in ``sh.shapes``, (m,).
        moving_bounds: Their bounding-sphere radii [m], (m,).
        pair_a: Per obstacle pair, the position of its moving shape in ``moving``, (p,).
        pair_b: Per pair, the index of the other shape in ``sh.shapes``, (p,).
        pair_bounds: Per pair, the sum of the two bounding-sphere radii [m], (p,).
        static: The obstacle shapes the joint does not move, with their indices in ``sh.shapes``.
        joint: The joint's id in the model.
    """

    q_index: int
    moving: tuple[ContactShape, ...]
    own: frozenset
    moving_index: np.ndarray
    moving_bounds: np.ndarray
    pair_a: np.ndarray
    pair_b: np.ndarray
    pair_bounds: np.ndarray
    static: tuple[tuple[int, ContactShape], ...]
    joint: int


@functools.lru_cache(maxsize=64)
def closing_plan(sh: SynthesisHand, finger: str) -> tuple[JointPlan, ...]:
    """The :class:`JointPlan` of each of ``finger`` 's closing joints, proximal first (cached)."""
    model = sh.hand.model
    shapes = sh.finger_shapes(finger)
    plans = []
    for i in sh.closing_joints[finger]:
        jid = _joint_of_q(model, i)
        moving = tuple(s for s in shapes if jid in _chain(model, s.joint))
        own = frozenset(k for k, s in enumerate(moving) if s.joint == jid)
        index = np.array([sh.index[s] for s in moving], dtype=int)
        a = np.array([k for k, s in enumerate(moving) for _ in sh.obstacle_index[sh.index[s]]], dtype=int)
        b = np.array([int(j) for s in moving for j in sh.obstacle_index[sh.index[s]]], dtype=int)
        static = tuple((j, sh.shapes[j]) for j in sorted(set(b.tolist()) - set(index.tolist())))
        plans.append(
            JointPlan(i, moving, own, index, sh.bounds[index], a, b, sh.bounds[index][a] + sh.bounds[b], static, jid)
        )
    return tuple(plans)


class _Closing:
    """Gap of one joint's moving shapes at an angle (q and data updated in place)."""

    def __init__(
        self,
        sh: SynthesisHand,
        data: pin.Data,
        q: np.ndarray,
        plan: JointPlan,
        om: ObjectModel,
        object_pose: coal.Transform3s,
        object_centre: np.ndarray,
    ) -> None:
        self.sh, self.data, self.q, self.plan, self.om = sh, data, q, plan, om
        self.object_pose, self.object_centre = object_pose, object_centre
        self.cores = [shape_core(s) for s in plan.moving]
        # the obstacles the joint does not move keep their centres and poses; the moving
        # shapes' are set per angle
        self.centres = np.zeros((len(sh.shapes), 3))
        self.placed: dict[int, pin.SE3] = {}  # coal's poses are made from these when first needed
        self.poses: dict[int, coal.Transform3s] = {}
        for j, t in plan.static:
            M = self.placed[j] = sh.shape_transform(data, t)
            self.centres[j] = M.translation
        self.position = {int(j): k for k, j in enumerate(plan.moving_index)}
        self.mounts = [(s.joint, s.placement) for s in plan.moving]
        self.result = coal.DistanceResult()
        self.model = sh.hand.model
        # per obstacle pair: the last distance coal gave and the angle it was at; turning by d_theta moves
        # a point of the moving shape by at most its distance from the joint's origin times d_theta
        origin = data.oMi[plan.joint].translation
        reach = np.array([np.linalg.norm(sh.shape_transform(data, m).translation - origin) for m in plan.moving])
        self.speed = (reach + plan.moving_bounds)[plan.pair_a] if len(plan.pair_a) else np.zeros(0)
        self.last = np.full(len(plan.pair_a), -np.inf)
        self.last_theta = np.zeros(len(plan.pair_a))

    def __call__(self, theta: float) -> tuple[float, int]:
        """(signed gap [m] to the object, position in ``moving`` of the nearest shape) at ``theta``.

        (-1, -1) when the moving shapes come within :data:`OBSTACLE_GAP` of the hand.
        """
        plan, data = self.plan, self.data
        self.q[plan.q_index] = theta
        pin.forwardKinematics(self.model, data, self.q)
        oMi = data.oMi
        M = [oMi[j] * placement for j, placement in self.mounts]
        Mc = _Poses(M)
        Cm = np.array([m.translation for m in M])
        if len(plan.pair_a) and self._blocked(Mc, Cm, theta):
            return -1.0, -1
        lower = _norms(Cm - self.object_centre) - plan.moving_bounds - self.om.bound_radius
        best, arg = np.inf, -1
        result = self.result
        for k in np.argsort(lower, kind="stable"):
            if lower[k] >= best:
                break
            core = self.cores[k]
            d = core_distance(self.om, self.object_pose, core.geometry, Mc[k], result, SCREEN) - core.radius
            if d < best:
                best, arg = d, int(k)
        return float(best), arg

    def _blocked(self, Mc: _Poses, Cm: np.ndarray, theta: float) -> bool:
        """True when a moving shape is within :data:`OBSTACLE_GAP` of an obstacle.

        ``Mc`` are the moving shapes' coal poses, ``Cm`` (m, 3) [m] their centres, ``theta`` [rad]
        the joint's angle. Bounding spheres first, then the pair's last coal distance less the most
        the joint's turn since can have closed it (:data:`SWEEP_MARGIN` to spare), coal for the
        pairs neither clears.
        """
        plan, C, sh = self.plan, self.centres, self.sh
        C[plan.moving_index] = Cm
        near = np.flatnonzero(_norms(Cm[plan.pair_a] - C[plan.pair_b]) - plan.pair_bounds < OBSTACLE_GAP)
        if not len(near):
            return False
        result = self.result
        # lower bounds of the distances
        left = self.last[near] - self.speed[near] * np.abs(theta - self.last_theta[near])
        for p in near[left <= OBSTACLE_GAP + SWEEP_MARGIN]:
            a, b = int(plan.pair_a[p]), int(plan.pair_b[p])
            k = self.position.get(b)
            if k is not None:
                Mb = Mc[k]
            else:
                Mb = self.poses.get(b)
                if Mb is None:
                    Mb = self.poses[b] = coal_transform(self.placed[b])
            result.clear()
            d = coal.distance(plan.moving[a].geometry, Mc[a], sh.shapes[b].geometry, Mb, _HAND_REQ, result)
            self.last[p], self.last_theta[p] = d, theta
            if d < OBSTACLE_GAP:
                return True
        return False


def _norms(D: np.ndarray) -> np.ndarray:
    """Row norms (k,) of ``D`` (k, 3): ``np.linalg.norm(D, axis=1)``'s arithmetic, without its overhead."""
    return np.sqrt(np.add.reduce(D * D, axis=1))


class _Poses:
    """The coal poses of the moving shapes (pin poses ``M``), each converted when first used."""

    def __init__(self, M: Sequence[pin.SE3]) -> None:
        self.M = M
        self.cache: dict[int, coal.Transform3s] = {}

    def __getitem__(self, k: int) -> coal.Transform3s:
        hit = self.cache.get(k)
        if hit is None:
            hit = self.cache[k] = coal_transform(self.M[k])
        return hit


def close_finger(
    sh: SynthesisHand,
    data: pin.Data,
    q: np.ndarray,
    finger: str,
    om: ObjectModel,
    object_pose: coal.Transform3s,
    object_centre: np.ndarray,
) -> None:
    """Close ``finger`` 's flexion joints in turn until its links touch the object (module doc).

    ``q`` (25,) and ``data`` are updated in place; ``object_centre`` (3,) [m] is
    the object's frame origin in the wrist frame (the centre of its bounding sphere).
    """
    upper = sh.hand.upper
    for plan in closing_plan(sh, finger):
        i = plan.q_index
        gap = _Closing(sh, data, q, plan, om, object_pose, object_centre)
        lo, hi = q[i], upper[i]
        d0, _ = gap(lo)
        if d0 <= CLOSE_GAP:
            q[i] = lo
            return
        prev, d_prev, hit, d_hit = lo, d0, None, 0.0
        theta = lo
        while theta < hi:
            theta = min(theta + CLOSE_STEP, hi)
            d, k = gap(theta)
            if d <= 0.0:
                hit, d_hit = theta, d
                break
            if d <= CLOSE_GAP:
                q[i] = theta
                if k in plan.own:
                    break
                _settle(gap, q, i)
                return
            prev, d_prev = theta, d
        else:
            q[i] = hi
            _settle(gap, q, i)
            continue
        if hit is None:
            _settle(gap, q, i)
            continue
        a, k = _refine(gap, prev, d_prev, hit, d_hit, k == -1)
        q[i] = a
        _settle(gap, q, i)
        if k not in plan.own:
            return


def _settle(gap: _Closing, q: np.ndarray, i: int) -> None:
    """Leave ``data.oMi`` at the final ``q`` (the next joint starts from it)."""
    pin.forwardKinematics(gap.model, gap.data, q)


def _refine(gap: _Closing, a: float, da: float, b: float, db: float, blocked_b: bool) -> tuple[float, int]:
    """The stop between ``a`` (gap ``da`` > CLOSE_GAP) and ``b`` (gap ``db`` <= 0, or blocked).

    ``b`` may be ``blocked_b`` by the hand. False position on gap - CLOSE_GAP / 2 (Illinois; a gap
    inside a non-convex mesh counts as 0), bisection while ``b`` is blocked, down to
    :data:`BLOCKED_TOL`. Returns (angle with a gap in (0, CLOSE_GAP] or the last free one, nearest
    shape there or -1).
    """
    target = 0.5 * CLOSE_GAP
    # a non-convex mesh's penetration depth is that of one triangle pair, which the BVH's order (and
    # so the file's frame) picks: only its sign is used, so the stop does not depend on the frame
    convex = gap.om.is_convex
    fa, fb = da - target, (db if convex else 0.0) - target
    side = 0
    k = -1
    for _ in range(REFINE_STEPS):
        if blocked_b and b - a < BLOCKED_TOL:
            break
        if blocked_b or fa == fb:
            m = 0.5 * (a + b)
        else:
            m = b - fb * (b - a) / (fb - fa)
            if not a < m < b:
                m = 0.5 * (a + b)
        d, k = gap(m)
        if d > CLOSE_GAP:
            a, fa = m, d - target
            if side == 1 and not blocked_b:
                fb *= 0.5
            side = 1
        elif d <= 0.0:
            b, fb = m, (d if convex else 0.0) - target
            blocked_b = k == -1
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            return m, k
    return a, k


def obstacle_clearance(sh: SynthesisHand, data: pin.Data, moving: Iterable[ContactShape]) -> float:
    """Reference for the screened check: the distance [m] from the ``moving`` shapes to their obstacles.

    The obstacles are every shape they may collide with (registered self-collision pairs) at
    ``data.oMi``, by coal on every pair.
    """
    best = np.inf
    for s in moving:
        Ms = coal_transform(sh.shape_transform(data, s))
        for t in sh.obstacles[s.link]:
            d = coal.distance(
                s.geometry,
                Ms,
                t.geometry,
                coal_transform(sh.shape_transform(data, t)),
                _HAND_REQ,
                coal.DistanceResult(),
            )
            best = min(best, float(d))
    return float(best)


def _chain(model: pin.Model, jid: int) -> list[int]:
    out = []
    while jid > 0:
        out.append(jid)
        jid = model.parents[jid]
    return out


def _joint_of_q(model: pin.Model, i: int) -> int:
    for jid in range(1, model.njoints):
        if model.idx_qs[jid] == i:
            return jid
    raise ValueError(i)  # pragma: no cover

"""Position IK for any set of points on the hand, within the joint limits.

Targets are points fixed on links (tips, contact points) and where they
should be in the wrist frame. Each iteration solves the box-constrained QP of
:mod:`fivehand.kinematics.ik_step` (damped least squares, joint limits as
bounds) with ProxSuite, then backtracks until the weighted squared error
decreases. Outcomes (:attr:`IKResult.status`):

* ``"converged"``: every target within ``tolerance`` [m];
* ``"unreachable"``: no target's distance decreased by more than
  ``tolerance / 1000`` per step, three steps running, above the tolerance,
  from the start and from every restart: a target out of reach, or a local
  minimum at the joint limits. ``q`` and ``positions`` are the closest
  configuration and points reached;
* ``"max_iterations"``: still improving when the iterations ran out.

Unreachable targets are results, not exceptions; bad arguments raise
:class:`~fivehand.InvalidParameter`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from .._util.errors import InvalidParameter
from .._util.validation import number_in_range
from .forward import point_positions_from_data
from .ik_step import build_ik_step, solve_ik_step
from .jacobians import jacobian_from_data
from .limits import check_joint_limits, mid_configuration
from .points import LinkPoint, as_link_point, link_frame_id, vector3

if TYPE_CHECKING:
    from ..hand.hand import Hand

IK_STATUSES: tuple[str, ...] = ("converged", "unreachable", "max_iterations")


@dataclass(frozen=True, eq=False)
class IKTarget:
    """Put ``point`` at ``position`` (3,) [m, wrist frame], with a weight > 0."""

    point: LinkPoint
    position: np.ndarray
    weight: float = 1.0


@dataclass(frozen=True, eq=False)
class IKResult:
    """Outcome of :func:`solve_ik`.

    Attributes:
        status: One of ``IK_STATUSES``.
        q: shape (25,) [rad], the final (best) configuration, within the limits.
        targets: The targets, as given.
        positions: shape (k, 3) [m], where the target points are at ``q``.
        errors: shape (k,) [m], distance of each point to its target.
        iterations: QP steps taken (over all restarts).
    """

    status: str
    q: np.ndarray
    targets: tuple[IKTarget, ...]
    positions: np.ndarray
    errors: np.ndarray
    iterations: int

    @property
    def converged(self) -> bool:
        """True when every target was reached to the tolerance."""
        return self.status == "converged"

    @property
    def max_error(self) -> float:
        """Largest distance [m] from a point to its target."""
        return float(np.max(self.errors))

    def residual(self, hand: Hand) -> float:
        """Recompute the points by FK at ``q``: the largest disagreement [m] with ``positions``."""
        data = hand.model.createData()
        pin.forwardKinematics(hand.model, data, self.q)
        again = point_positions_from_data(hand.model, data, [t.point for t in self.targets])
        return float(np.max(np.abs(again - self.positions)))


def ik_target(spec: IKTarget | Sequence[Any]) -> IKTarget:
    """An :class:`IKTarget` from itself, ``(link, position)`` or ``(link, offset, position)``."""
    if isinstance(spec, IKTarget):
        return spec
    try:
        parts = tuple(spec)
    except TypeError:
        parts = ()
    if len(parts) == 2:
        return IKTarget(as_link_point(parts[0]), vector3("target", parts[1]))
    if len(parts) == 3:
        return IKTarget(LinkPoint(parts[0], parts[1]), vector3("target", parts[2]))
    raise InvalidParameter(
        "target", spec, "an IKTarget, (link, position) or (link, offset in link frame, position in wrist frame)"
    )


def solve_ik(
    hand: Hand,
    targets: Sequence[IKTarget | Sequence[Any]],
    q0: np.ndarray | None = None,
    weights: Sequence[float] | None = None,
    max_iterations: int = 200,
    tolerance: float = 1e-4,
    damping: float = 1.0,
    max_step: float = 0.3,
    restarts: int = 3,
    seed: int = 0,
) -> IKResult:
    """Move the target points of ``hand`` to their positions.

    Args:
        hand: The hand.
        targets: Each an :class:`IKTarget`, ``(link, position)`` (the link
            frame's origin, e.g. a ``"{finger}_tip"``) or ``(link, offset,
            position)``: offset (3,) [m] in the link frame, position (3,) [m]
            in the wrist frame.
        q0: Start (25,) [rad] within the limits; default the middle of every range.
        weights: One per target (> 0), overriding the targets' own weights.
        max_iterations: QP steps allowed, in [1, 100000].
        tolerance: Distance [m] each point must reach, in (0, 0.1].
        damping: Scale of the error-dependent damping [1/rad^2], in [0, 1e6].
        max_step: Largest joint change per step [rad], in (0, pi].
        restarts: When a descent ends above the tolerance, retry this many
            times from seeded uniform random configurations, in [0, 1000];
            the best attempt is returned.
        seed: Seed of the restarts.
    """
    goals = tuple(ik_target(t) for t in targets)
    if not goals:
        raise InvalidParameter("targets", list(targets), "at least one target")
    model = hand.model
    for t in goals:
        link_frame_id(model, t.point.link)
    if weights is not None:
        weights = list(weights)
        if len(weights) != len(goals):
            raise InvalidParameter("len(weights)", len(weights), f"{len(goals)} (one per target)")
        goals = tuple(IKTarget(t.point, t.position, w) for t, w in zip(goals, weights, strict=False))
    w_each = [number_in_range("weight", t.weight, 0.0, 1e12, lo_open=True) for t in goals]
    tolerance = number_in_range("tolerance", tolerance, 0.0, 0.1, "m", lo_open=True)
    damping = number_in_range("damping", damping, 0.0, 1e6, "1/rad^2")
    max_step = number_in_range("max_step", max_step, 0.0, np.pi, "rad", lo_open=True)
    if (
        isinstance(max_iterations, bool)
        or not isinstance(max_iterations, (int, np.integer))
        or not (1 <= max_iterations <= 100_000)
    ):
        raise InvalidParameter("max_iterations", max_iterations, "an integer in [1, 100000]")
    if isinstance(restarts, bool) or not isinstance(restarts, (int, np.integer)) or not 0 <= restarts <= 1000:
        raise InvalidParameter("restarts", restarts, "an integer in [0, 1000]")
    q = mid_configuration(hand) if q0 is None else check_joint_limits(hand, q0, tol=1e-9).copy()
    q = np.clip(q, hand.lower, hand.upper)

    points = [t.point for t in goals]
    x_star = np.concatenate([t.position for t in goals])
    w = np.repeat(w_each, 3)
    settings = _Settings(max_iterations, tolerance, damping, max_step, 1e-3 * tolerance)
    rng = np.random.default_rng(seed)
    best: tuple[str, np.ndarray, np.ndarray, np.ndarray] | None = None
    total = 0
    for attempt in range(restarts + 1):
        if attempt > 0:
            q = rng.uniform(hand.lower, hand.upper)
        status, q_end, x, e, iterations = _descend(hand, points, x_star, w, q, settings)
        total += iterations
        if best is None or _max_distance(e) < _max_distance(best[3]):
            best = (status, q_end, x, e)
        if status == "converged":
            break
    assert best is not None  # the loop runs at least once
    status, q, x, e = best
    errors = np.linalg.norm(e.reshape(-1, 3), axis=1)
    return IKResult(status, q, goals, x.reshape(-1, 3).copy(), errors, total)


@dataclass(frozen=True)
class _Settings:
    max_iterations: int
    tolerance: float
    damping: float
    max_step: float
    stall: float  # [m] smallest worthwhile decrease of a target's distance per step


#: Consecutive steps below the stall threshold before giving up as unreachable.
PATIENCE = 3


def _descend(
    hand: Hand, points: Sequence[LinkPoint], x_star: np.ndarray, w: np.ndarray, q: np.ndarray, cfg: _Settings
) -> tuple[str, np.ndarray, np.ndarray, np.ndarray, int]:
    """Damped QP steps from ``q``: (status, q, x (3k,), e (3k,), iterations)."""
    model = hand.model
    data = model.createData()
    lower, upper = hand.lower, hand.upper

    def evaluate(qc: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        pin.forwardKinematics(model, data, qc)
        x = point_positions_from_data(model, data, points).ravel()
        e = x_star - x
        return x, e, float(e @ (w * e))

    x, e, cost = evaluate(q)
    slow = 0
    for it in range(cfg.max_iterations):
        if _max_distance(e) <= cfg.tolerance:
            return "converged", q, x, e, it
        pin.computeJointJacobians(model, data, q)
        J = jacobian_from_data(hand, data, points)
        dq = solve_ik_step(build_ik_step(J, e, w, q, lower, upper, cfg.damping, cfg.max_step))
        for _ in range(20):  # backtrack until the error decreases
            q_try = np.clip(q + dq, lower, upper)
            x_try, e_try, cost_try = evaluate(q_try)
            if cost_try < cost:
                break
            dq = 0.5 * dq
        else:
            return "unreachable", q, x, e, it + 1
        # Progress of the best-improving target: one stuck target must not
        # stop the others from converging.
        gain = float(np.max(_distances(e) - _distances(e_try)))
        q, x, e, cost = q_try, x_try, e_try, cost_try
        slow = slow + 1 if gain < cfg.stall else 0
        if slow >= PATIENCE and _max_distance(e) > cfg.tolerance:
            return "unreachable", q, x, e, it + 1
    status = "converged" if _max_distance(e) <= cfg.tolerance else "max_iterations"
    return status, q, x, e, cfg.max_iterations


def _distances(e: np.ndarray) -> np.ndarray:
    return np.linalg.norm(e.reshape(-1, 3), axis=1)


def _max_distance(e: np.ndarray) -> float:
    return float(np.max(_distances(e)))

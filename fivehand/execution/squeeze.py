"""The squeeze: the servo offset that makes the grasp hold, chosen by the forces it produces.

Servos aimed at ``q + dq`` hold the object, once it is let go and loaded by an
external wrench ``w``, with the contact forces ``lambda(w) = P Kc J dq - R w``
(:mod:`.servo_model`): an internal part ``f_int = P Kc J dq`` (``G f_int = 0``)
that the servos control, plus the load's compliant share. The press ``dq_p``
(25,) [rad] is the solution of a small dense QP (ProxSuite) over ``dq``::

    min   |P Kc J dq|^2 / F^2  +  EPS dq^T Kp dq / (F^2 / k)
    s.t.  for every test load w_j (:func:`.prediction.load_cases`: none, and the
          weight m|g| along each axis direction):
            lambda(w_j) inside the pyramid inscribed in the cone of CONE_FRACTION x mu,
            |J^T lambda(w_j)| <= TORQUE_FRACTION x tau_max

(F the weight, k a servo scale; the small second term picks the least
servo-energy ``dq`` among those giving the same forces), and ``q + dq`` within
the joint limits. The cases fall in two groups, rest and gravity first and then
all seven, each with a slack on its rows (an exact penalty, the first group's a
thousand times heavier), so the QP always has a solution; ProxQP's answer is
polished on its active set (:func:`polish`, so that it repeats bit for bit);
the press is then the least servo-energy offset with the QP's forces (:func:`least_energy`).
The QP is posed first for test loads :data:`LOAD_SAFETY` times the weight (a safety factor on
the servo model, which predicts less squeeze than the MuJoCo hold test needs), and for the test
loads themselves when that cannot meet every case. With the zero load among the cases (``rest``,
in both groups), each group's rows only tighten as the loads are scaled up: a group's cone bound
``max_j rows . R w_j`` is >= 0 and grows with the scale, and its torque band
``[max_j J^T s_j, min_j J^T s_j] +- tau`` narrows. So when the test loads themselves cannot
all be met, the scaled ones cannot either, and that QP is skipped (the loads' own is solved
first). The
squeeze forces are ``f* = lambda(m g) = f_hold + f_int``, with ``f_hold = -R m g``
balancing the weight along the grasp's gravity; :attr:`SqueezePress.cases` names
the load cases met, and the compliant check (:mod:`.prediction`) judges the
press like any other.

Held fixed, the servos press the object with ``Kc J dq``; their torques
``Kp (dq - dq_def)`` balance ``J^T`` of those forces, so with rigid contacts
``dq = Kp^-1 J^T f`` plus a motion that moves no contact: the least-energy
press is Dexonomy's ``q + Kp^-1 J^T f*`` (JYChen18/Dexonomy,
``get_squeeze_qpos``), here with the contact springs' compression added and
with contacts no servo moves (the palm), which the fingers load by pressing
the object onto them. A contact ``gap`` [m] short of the surface is closed
first by the least servo-energy free motion ``dq_c`` that moves each movable
contact by its gap along its normal. The target is ``clip(q + dq_c + dq_p)``
to the joint limits.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from .._util.linalg import kkt_polish
from .servo_model import ServoContactModel

#: The squeeze forces keep inside the pyramid of this fraction of mu under every load case.
CONE_FRACTION = 0.7
#: The squeeze is planned first for the test loads times this (the rest case unchanged); the
#: choice is measured in bench/README.md, "The execution plan".
LOAD_SAFETY = 3.0
#: ... and their joint torques within this fraction of tau_max.
TORQUE_FRACTION = 0.9
#: Edges of the friction pyramids.
PYRAMID_EDGES = 8
#: Relative singular-value cut-off of the least-squares solves.
RCOND = 1e-9


#: Weight of the servo-energy regulariser (relative to the squared internal force).
EPS = 1e-6
#: Weights of a load case's slack t and t^2 [1/weight, 1/weight^2]: rest and gravity first, then the pulls.
SLACK_WEIGHT_FIRST, SLACK_WEIGHT = 1e6, 1e3
#: A load case whose slack is at most this [weights] is met.
SLACK_TOL = 1e-6
#: Primal residual [weights] at which a QP stopped by its iteration cap is still used.
PRIMAL_TOL = 1e-6
#: "No bound" for the QP.
BIG = 1e20
#: Relative tolerance of the QP's residuals: the slack weights make ``|g|`` ~1e6, so its dual residual
#: is met to ~1e-3 of the objective's scale; :func:`polish` then puts the answer on its active set,
#: and the QP is solved again with ``eps_rel`` 0 when it cannot (ProxQP's own answer does not repeat
#: bit for bit).
EPS_REL = 1e-9
#: Iteration cap of the QP (it is always feasible; a few hundred iterations suffice).
MAX_ITER = 1000


@dataclass(frozen=True, eq=False)
class SqueezePress:
    """The squeeze of a grasp (module doc).

    Attributes:
        dq: The press ``dq_p`` (25,) [rad] past the contact pose.
        cases: The load cases whose rows it meets (() when the QP could not be solved and the
            press is zero).
    """

    dq: np.ndarray
    cases: tuple[str, ...]


def squeeze_press(
    model: ServoContactModel,
    weight: np.ndarray,
    loads: Mapping[str, np.ndarray],
    tau_max: float | None,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    safety: float = LOAD_SAFETY,
) -> SqueezePress:
    """The squeeze press (module doc).

    Args:
        model: The grasp's servo model.
        weight: The weight wrench ``[m g, 0, 0, 0]`` (6,) [N].
        loads: The test loads (label -> external wrench (6,) [N, N m]); the one equal to ``weight``
            and ``rest`` are the load cases that must hold first.
        tau_max: Servo torque bound [N m], or None.
        bounds: ``(lower, upper)`` (25,) [rad] of the press (the joint limits less the pose), or None.
        safety: The loads are first scaled by this (>= 1; 1: planned for the loads alone); the press
            of the loads themselves when the scaled ones cannot all be met. :attr:`SqueezePress.cases`
            names the cases met at the scale used.
    """
    if not (math.isfinite(safety) and safety >= 1.0):
        raise InvalidParameter("safety", safety, "a load factor >= 1")
    resp = model.response()
    if resp is None:
        return SqueezePress(np.zeros_like(model.kp), ())
    Kc, R, P = resp
    A = P @ Kc @ model.jacobian  # internal force per unit dq, (3m, 25) [N/rad]
    press = None
    if safety > 1.0 and any(not np.any(w) for w in loads.values()):
        # With a zero load in every group of cases, scaling the loads only tightens each group's
        # rows (module doc): when the loads themselves cannot all be met, the scaled ones cannot.
        press = _press(model, A, R, weight, loads, tau_max, bounds)
        if len(press.cases) < len(loads):
            return press
    if safety > 1.0:
        scaled = {k: safety * np.asarray(w, dtype=float) for k, w in loads.items()}
        sp = _press(model, A, R, safety * np.asarray(weight, dtype=float), scaled, tau_max, bounds)
        if len(sp.cases) == len(loads):
            return sp
    return press if press is not None else _press(model, A, R, weight, loads, tau_max, bounds)


def _press(
    model: ServoContactModel,
    A: np.ndarray,
    R: np.ndarray,
    weight: np.ndarray,
    loads: Mapping[str, np.ndarray],
    tau_max: float | None,
    bounds: tuple[np.ndarray, np.ndarray] | None,
) -> SqueezePress:
    """:func:`squeeze_press` for the loads as given, with the model's ``A = P Kc J`` (3m, 25) and ``R`` (3m, 6)."""
    labels = tuple(loads)
    first = [k == "rest" or np.allclose(loads[k], weight, rtol=0, atol=1e-12) for k in labels]
    shares = [R @ loads[k] for k in labels]
    dq, slack = _solve(model, A, shares, first, weight, None, bounds)  # the torque rows only when needed
    if (
        tau_max is not None
        and max(np.max(np.abs(model.jacobian.T @ (A @ dq - s))) for s in shares) > TORQUE_FRACTION * tau_max
    ):
        dq, slack = _solve(model, A, shares, first, weight, tau_max, bounds)
    low = least_energy(A, dq, model.kp)
    if bounds is None or (
        np.all(low >= np.minimum(bounds[0], 0.0) - 1e-12) and np.all(low <= np.maximum(bounds[1], 0.0) + 1e-12)
    ):
        dq = low
    cases = tuple(k for k, t in zip(labels, slack, strict=False) if t <= SLACK_TOL)
    return SqueezePress(dq, cases)


def worst_contact(model: ServoContactModel, dq: np.ndarray, weight: np.ndarray) -> int:
    """The contact whose force the press ``dq`` (25,) puts farthest outside its planned cone.

    Over rest and the ``weight`` (6,) [N, N m], with every contact held (no separation): the largest
    ``|f_t| - mu' f_n`` [N], ``mu'`` the pyramid's inscribed :data:`CONE_FRACTION` x mu.
    """
    resp = model.response()
    if resp is None:
        return 0
    Kc, R, P = resp
    internal = P @ Kc @ model.jacobian @ dq
    inscribed = CONE_FRACTION * model.mu * math.cos(math.pi / PYRAMID_EDGES)
    worst = np.full(model.m, -np.inf)
    for w in (np.zeros(6), weight):
        lam = (internal - R @ w).reshape(-1, 3)
        fn = np.einsum("ij,ij->i", lam, model.normals)
        ft = np.linalg.norm(lam - fn[:, None] * model.normals, axis=1)
        worst = np.maximum(worst, ft - inscribed * fn)
    return int(np.argmax(worst))


def least_energy(A: np.ndarray, dq: np.ndarray, kp: np.ndarray) -> np.ndarray:
    """The least servo-energy offset (25,) with the internal forces ``A dq`` of ``dq``.

    ``Kp^-1 A^T (A Kp^-1 A^T)^+ A dq``. The QP pins ``A dq`` to its tolerance but the rest of ``dq``
    only through its small regulariser; this makes the press a function of its forces alone.
    """
    AK = A / kp
    return AK.T @ (np.linalg.pinv(AK @ A.T, rcond=RCOND, hermitian=True) @ (A @ dq))


#: cos and sin of the pyramid's edge angles 2 pi e / PYRAMID_EDGES, (E, 1) each.
_EDGE_COS = np.array([[math.cos(2 * math.pi * e / PYRAMID_EDGES)] for e in range(PYRAMID_EDGES)])
_EDGE_SIN = np.array([[math.sin(2 * math.pi * e / PYRAMID_EDGES)] for e in range(PYRAMID_EDGES)])
_CONE_ROWS: weakref.WeakKeyDictionary[ServoContactModel, np.ndarray] = weakref.WeakKeyDictionary()


def cone_rows(model: ServoContactModel) -> np.ndarray:
    """The friction-pyramid rows (E m, 3m) of the model's contacts: ``rows @ lambda >= 0`` inside (cached, read-only).

    Per contact ``k`` and edge ``e``: ``mu' n_k - cos(a_e) t1 - sin(a_e) t2``, with ``mu'`` the
    inscribed :data:`CONE_FRACTION` x mu and ``(t1, t2)`` tangents of ``n_k``.
    """
    hit = _CONE_ROWS.get(model)
    if hit is not None:
        return hit
    m = model.m
    rows = np.zeros((PYRAMID_EDGES * m, 3 * m))
    for k in range(m):
        nk = model.normals[k]
        t1 = np.cross(nk, [0.0, 0.0, 1.0] if abs(nk[2]) < 0.9 else [1.0, 0.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(nk, t1)
        inscribed = CONE_FRACTION * model.mu[k] * math.cos(math.pi / PYRAMID_EDGES)
        rows[PYRAMID_EDGES * k : PYRAMID_EDGES * (k + 1), 3 * k : 3 * k + 3] = (
            inscribed * nk - _EDGE_COS * t1 - _EDGE_SIN * t2
        )
    rows.setflags(write=False)
    _CONE_ROWS[model] = rows
    return rows


def _solve(
    model: ServoContactModel,
    A: np.ndarray,
    shares: Sequence[np.ndarray],
    first: Sequence[bool],
    weight: np.ndarray,
    tau_max: float | None,
    bounds: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The QP of the module doc for the load cases whose compliant shares ``R w`` (3m,) are given.

    With a slack ``t >= 0`` (in units of the weight) on the cone and torque rows of each group of
    cases (``first``, then all) so that the QP always has a solution; ``(dq (25,) [rad], shortfall
    of each case (L,) [weights])``.
    """
    import proxsuite

    n, L = len(model.kp), len(shares)
    F = max(float(np.linalg.norm(weight[:3])), 1e-6)  # [N]: forces in units of the weight
    rows = cone_rows(model)
    Cf = rows @ A / F  # cone rows on the internal force, per unit dq
    JT = model.jacobian.T
    tau = None if tau_max is None else TORQUE_FRACTION * tau_max
    CT = None if tau is None else JT @ A / tau
    # Every load case has the same rows, only their bounds differ (lambda_j = A dq - s_j): the cases of
    # a group hold together when the rows meet the tightest bound of the group, elementwise. Two
    # groups: rest and gravity (first), and every case; a slack t_g >= 0 each.
    groups = [[s for s, f in zip(shares, first, strict=False) if f], list(shares)]
    S = len(groups)
    blocks, lower, upper = [], [], []
    for j, group in enumerate(groups):  # Cf dq + t_j >= max_s C s / F;  |J^T A dq - J^T s| <= tau (1 + t_j)
        if not group:
            continue
        e = np.zeros((1, S))
        e[0, j] = 1.0
        blocks.append(np.hstack([Cf, np.repeat(e, len(rows), axis=0)]))
        lower.append(np.max([rows @ s for s in group], axis=0) / F)
        upper.append(np.full(len(rows), BIG))
        if CT is not None:
            b = np.array([JT @ s / tau for s in group])
            blocks.append(np.hstack([CT, -np.repeat(e, n, axis=0)]))
            lower.append(np.full(n, -BIG))
            upper.append(1.0 + b.min(axis=0))
            blocks.append(np.hstack([CT, np.repeat(e, n, axis=0)]))
            lower.append(-1.0 + b.max(axis=0))
            upper.append(np.full(n, BIG))
    blocks.append(np.hstack([np.zeros((S, n)), np.eye(S)]))  # t >= 0
    lower.append(np.zeros(S))
    upper.append(np.full(S, BIG))
    if bounds is not None:  # the targets within the joint limits
        blocks.append(np.hstack([np.eye(n), np.zeros((n, S))]))
        lower.append(np.minimum(np.asarray(bounds[0], dtype=float), 0.0))
        upper.append(np.maximum(np.asarray(bounds[1], dtype=float), 0.0))
    C, lo, hi = np.vstack(blocks), np.concatenate(lower), np.concatenate(upper)
    kp_median = float(np.median(model.kp))
    H = np.zeros((n + S, n + S))
    H[:n, :n] = (A.T @ A) / F**2 + EPS * np.diag(model.kp) * kp_median / F**2
    w = np.array([SLACK_WEIGHT_FIRST, SLACK_WEIGHT])
    H[n:, n:] = np.diag(w)
    g = np.r_[np.zeros(n), w]  # the linear part makes the penalty exact: no slack where none is needed
    polished = None
    for eps_rel in (EPS_REL, 0.0):  # the tight solve only when the loose one's answer does not polish
        res = proxsuite.proxqp.dense.solve(
            H, g, None, None, C, lo, hi, eps_abs=1e-7, eps_rel=eps_rel, max_iter=MAX_ITER
        )
        x = np.asarray(res.x, dtype=float)
        solved = res.info.status == proxsuite.proxqp.PROXQP_SOLVED or res.info.pri_res <= PRIMAL_TOL
        if not solved or not np.all(np.isfinite(x)):
            break
        polished = polish(H, g, C, lo, hi, x)
        if polished is not x:
            break
    if polished is None:
        return np.zeros(n), np.full(L, np.inf)
    dq = polished[:n]
    # each case's own shortfall (in weights): how far its rows are from their bounds
    out = []
    for s in shares:
        short = float(np.max(rows @ s / F - Cf @ dq, initial=0.0))
        if CT is not None:
            t = CT @ dq - JT @ s / tau
            short = max(short, float(np.max(np.abs(t) - 1.0, initial=0.0)))
        out.append(max(short, 0.0))
    return dq, np.array(out)


#: Rows within this of a bound [weights] are active in :func:`polish` (ProxQP's eps_abs is 1e-7).
ACTIVE_TOL = 1e-6
#: Active-set refinements of :func:`polish`, and how much worse than ProxQP's its optimum may be
#: (relative: ProxQP's answer meets the rows only to its tolerance).
POLISH_ROUNDS, OBJECTIVE_RTOL = 4, 1e-5


def polish(H: np.ndarray, g: np.ndarray, C: np.ndarray, lo: np.ndarray, hi: np.ndarray, x: np.ndarray) -> np.ndarray:
    """ProxQP's answer ``x`` moved onto the QP's optimum on its active set, so that it repeats bit for bit.

    :func:`~fivehand._util.linalg.kkt_polish` with :data:`ACTIVE_TOL`, a bound violation of
    10 x :data:`PRIMAL_TOL`, :data:`OBJECTIVE_RTOL`, :data:`POLISH_ROUNDS` refinements and least
    squares (its active rows are often dependent); ``x``
    itself when no round gives a point within the bounds and as good.
    """
    return kkt_polish(H, g, C, lo, hi, x, ACTIVE_TOL, 10 * PRIMAL_TOL, OBJECTIVE_RTOL, POLISH_ROUNDS, lu=False)


def gap_motion(model: ServoContactModel, gaps: np.ndarray, movable: np.ndarray) -> np.ndarray:
    """``dq_c`` (25,) [rad]: the free motion closing each movable contact's gap (m,) [m].

    See the module doc; a negative gap (a penetration) counts as 0.
    """
    return normal_motion(model, np.maximum(np.asarray(gaps, dtype=float), 0.0), movable)


def normal_motion(model: ServoContactModel, distances: np.ndarray, movable: np.ndarray) -> np.ndarray:
    """The least servo-energy joint motion (25,) [rad] moving each movable contact along its normal.

    Each moves ``distances`` (m,) [m] (to first order); zero when none is movable.
    """
    idx = np.flatnonzero(movable)
    if not len(idx):
        return np.zeros_like(model.kp)
    A = np.stack([model.normals[k] @ model.jacobian[3 * k : 3 * k + 3] for k in idx])  # (k, 25)
    AC = A / model.kp
    return AC.T @ np.linalg.lstsq(AC @ A.T, np.asarray(distances, dtype=float)[idx], rcond=RCOND)[0]

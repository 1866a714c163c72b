"""Linear algebra shared by the grasp, compliance, kinematics and design packages.

- :func:`skew` and :data:`SKEW_MAP`: the cross-product matrix [r]× of one vector, and the linear
  map that gives it for many vectors in one product;
- :func:`full_row_rank_qr`: a Householder QR of Aᵀ (orthonormal bases of range(Aᵀ) and
  null(A), and R⁻¹) when A clearly has full row rank, the rank test chosen by the caller;
- :func:`upper_mask`, :func:`eye`: cached read-only constant matrices (:func:`cached_constant`);
- :func:`kkt_polish`: a QP's optimum on the active set of an iterative solver's answer.

LAPACK is called through ``scipy.linalg.lapack``; R⁻¹ comes from ``dtrtri`` rather than
``dtrtrs``, which goes through OpenBLAS threads and can stall on a loaded machine.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
from scipy.linalg import lapack


def skew(r: np.ndarray) -> np.ndarray:
    """The cross-product matrix [r]× of ``r`` (3,): ``skew(r) @ f == cross(r, f)``, shape (3, 3)."""
    x, y, z = np.asarray(r, dtype=float).tolist()
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _skew_matrix_map() -> np.ndarray:
    E = np.zeros((3, 3, 3))
    E[2, 0, 1], E[1, 0, 2] = -1.0, 1.0  # row 0: (0, -z, y)
    E[2, 1, 0], E[0, 1, 2] = 1.0, -1.0  # row 1: (z, 0, -x)
    E[1, 2, 0], E[0, 2, 1] = -1.0, 1.0  # row 2: (-y, x, 0)
    M = E.reshape(3, 9)
    M.setflags(write=False)
    return M


#: E (3, 9) with ``(r @ E).reshape(3, 3) == skew(r)``: the cross-product matrix is linear in r,
#: so ``(R @ E).reshape(m, 3, 3)`` gives [r_i]× of every row of R (m, 3) at once.
SKEW_MAP = _skew_matrix_map()

#: :func:`full_row_rank_qr`'s default rank test: LAPACK's estimate of 1/κ₁(R) above this.
QR_RCOND = 1e-6


def full_row_rank_qr(
    A: np.ndarray, rcond: float = QR_RCOND, pivot_ratio: float | None = None
) -> tuple[np.ndarray, np.ndarray] | None:
    """``(Q, R⁻¹)`` with Aᵀ = Q[:, :m] R for ``A`` (m, n), m < n, when A clearly has full row rank, else None.

    Q (n, n) is orthogonal: its first m columns span range(Aᵀ), its last n − m null(A); R⁻¹
    (m, m) is upper triangular (zeros below). One Householder QR (dgeqrf, dtrtri, dorgqr).

    Args:
        A: The matrix, shape (m, n).
        rcond: Full rank when LAPACK's estimate of 1/κ₁(R) (dtrcon) exceeds this.
        pivot_ratio: If given, the rank test is min |R_ii| <= ``pivot_ratio`` max |R_ii| (rank
            deficient) instead, which needs no condition estimate.
    """
    m, n = A.shape
    if m == 0 or m >= n:
        return None
    # [Aᵀ 0] (n × n) factorises into the same reflectors (the zero columns add none), so
    # dorgqr builds all of Q in place from dgeqrf's output
    pad = np.zeros((n, n), order="F")
    pad[:, :m] = A.T
    qr, tau, _, info = lapack.dgeqrf(pad, overwrite_a=1)
    if info != 0:
        return None
    if pivot_ratio is None:
        estimate, info = lapack.dtrcon(qr[:m, :m])  # reads R, the upper triangle only
        if info != 0 or not estimate > rcond:
            return None
    else:
        piv = np.abs(qr.diagonal()[:m])
        if piv.min() <= pivot_ratio * piv.max():
            return None
    # dtrtri reads and writes the upper triangle only (before dorgqr overwrites qr)
    Rinv, info = lapack.dtrtri(qr[:m, :m], lower=0)
    if info != 0:  # pragma: no cover - a nonzero diagonal is invertible
        return None
    Q, _, info = lapack.dorgqr(qr, tau, overwrite_a=1)
    if info != 0:  # pragma: no cover
        return None
    Rinv *= upper_mask(m)  # the reflectors below R's diagonal are masked off
    return Q, Rinv


def cached_constant(make: Callable[..., np.ndarray]) -> Callable[..., np.ndarray]:
    """Decorator: ``make(*args)`` computed once per argument (64 kept) and returned read-only.

    Every caller shares one array.

    Args:
        make: The function that builds the array from hashable arguments.
    """

    @functools.lru_cache(maxsize=64)
    @functools.wraps(make)
    def get(*args: object) -> np.ndarray:
        out = make(*args)
        out.setflags(write=False)
        return out

    return get


@cached_constant
def upper_mask(m: int) -> np.ndarray:
    """The (m, m) matrix of ones on and above the diagonal, zeros below (read-only)."""
    return np.triu(np.ones((m, m)))


@cached_constant
def eye(n: int) -> np.ndarray:
    """The (n, n) identity (read-only)."""
    return np.eye(n)


def kkt_polish(
    H: np.ndarray,
    g: np.ndarray,
    C: np.ndarray,
    lo: np.ndarray,
    up: np.ndarray,
    y: np.ndarray,
    active_tol: float,
    check_tol: float,
    objective_rtol: float = 1e-9,
    rounds: int = 1,
    lu: bool = True,
) -> np.ndarray:
    """The optimum of ``min y^T H y / 2 + g^T y, lo <= C y <= up`` on the rows active at ``y``, by a KKT solve.

    ProxSuite's SIMD builds sum in an order that depends on where their buffers land in memory, so one
    QP solved twice can give answers a few ulps apart. On the rows within ``active_tol`` (relative to
    ``1 + |bound|``) of a bound at ``y`` this solves ``[[H, C_A^T], [C_A, 0]] [y; lambda] = [-g; bounds_A]``
    (LAPACK LU, or least squares when the active rows are dependent or ``lu`` is False: an
    ill-conditioned system is better left to least squares): a function of the problem and
    the active set alone, which repeats bit for bit. With ``rounds`` > 1, rows the solution crosses
    join the active set and it is solved again.

    Args:
        H: The objective's Hessian (n, n).
        g: The objective's linear part (n,).
        C: The constraint rows (k, n).
        lo: Their lower bounds (k,); a bound of magnitude >= 1e20 (or infinite) is absent.
        up: Their upper bounds (k,), likewise.
        y: The solver's answer (n,).
        active_tol: Relative distance to a bound within which a row is active.
        check_tol: Absolute violation of a bound the polished point may have.
        objective_rtol: How much worse (relative) than ``y`` the polished objective may be.
        rounds: Active-set refinements (>= 1).
        lu: Try LU first (else least squares with pivoted QR only).

    Returns:
        The polished point (n,), or ``y`` itself when it is not finite, or no round gave a point
        within the bounds and at least as good.
    """
    from numpy.linalg import solve as lu_solve
    from scipy.linalg import lstsq

    y = np.asarray(y, dtype=float)
    if y.size == 0 or not np.all(np.isfinite(y)):
        return y
    lo_on, up_on = np.abs(lo) < 1e20, np.abs(up) < 1e20
    Cy = C @ y
    with np.errstate(invalid="ignore"):
        at_lo = lo_on & (Cy - lo <= active_tol * (1.0 + np.abs(lo)))
        at_up = up_on & (up - Cy <= active_tol * (1.0 + np.abs(up)))

    def objective(v: np.ndarray) -> float:
        return float(0.5 * v @ (H @ v) + g @ v)

    k = H.shape[0]
    for _ in range(rounds):
        rows = np.flatnonzero(at_lo | at_up)
        a = rows.size
        K = np.zeros((k + a, k + a))
        K[:k, :k] = H
        K[k:, :k] = C[rows]
        K[:k, k:] = C[rows].T
        rhs = np.r_[-g, np.where(at_up, up, lo)[rows]]
        try:  # LU when the active rows are independent, else least squares (QR with pivoting)
            sol = lu_solve(K, rhs) if lu and a <= k else None
        except np.linalg.LinAlgError:
            sol = None
        if sol is None or not np.all(np.isfinite(sol)):
            sol = lstsq(K, rhs, lapack_driver="gelsy", check_finite=False)[0]
        yp = sol[:k]
        if not np.all(np.isfinite(yp)):
            return y
        Cyp = C @ yp
        below, above = lo_on & (Cyp < lo - check_tol), up_on & (Cyp > up + check_tol)
        if not (below.any() or above.any()):
            return yp if objective(yp) <= objective(y) + objective_rtol * (1.0 + abs(objective(y))) else y
        at_lo, at_up = at_lo | below, at_up | above
    return y

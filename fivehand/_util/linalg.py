"""Linear algebra shared by the grasp, compliance, kinematics and design packages.

- :func:`skew` and :data:`SKEW_MAP`: the cross-product matrix [r]× of one vector, and the linear
  map that gives it for many vectors in one product;
- :func:`full_row_rank_qr`: a Householder QR of Aᵀ (orthonormal bases of range(Aᵀ) and
  null(A), and R⁻¹) when A clearly has full row rank, the rank test chosen by the caller;
- :func:`upper_mask`, :func:`eye`: cached read-only constant matrices (:func:`cached_constant`).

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

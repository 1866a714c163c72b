"""Small dense linear algebra for the compliance analyses (LAPACK called directly).

numpy's wrappers cost most of a grasp's analysis on these small matrices; these
helpers call LAPACK through ``scipy.linalg.lapack`` and fall back to numpy if LAPACK
reports a failure.

Rank decisions use one relative tolerance, :data:`RANK_RTOL`, on singular
values (or on eigenvalues of a symmetric positive semi-definite matrix). The QR of a
full-row-rank matrix and the cross-product matrix shared with other packages are in
:mod:`fivehand._util.linalg`.
"""

from __future__ import annotations

from typing import SupportsFloat

import numpy as np
from scipy.linalg import lapack

#: A singular value below ``RANK_RTOL`` times the largest counts as zero.
RANK_RTOL = 1e-10


def svd(A: np.ndarray, full: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``U, s, Vt`` of ``A`` (m, n); ``U`` (m, m) and ``Vt`` (n, n) when ``full``."""
    if A.size == 0:
        m, n = A.shape
        return np.eye(m), np.zeros(0), np.eye(n)
    u, s, vt, info = lapack.dgesdd(A, compute_uv=1, full_matrices=1 if full else 0)
    if info != 0:  # pragma: no cover - LAPACK convergence failure
        return np.linalg.svd(A, full_matrices=full)
    return u, s, vt


def singular_values(A: np.ndarray) -> np.ndarray:
    """Singular values of ``A``, descending."""
    if A.size == 0:
        return np.zeros(0)
    _, s, _, info = lapack.dgesdd(A, compute_uv=0)
    if info != 0:  # pragma: no cover
        return np.linalg.svd(A, compute_uv=False)
    return s


def rank_of(s: np.ndarray, rtol: float = RANK_RTOL, scale: float | None = None) -> int:
    """Numerical rank from singular values ``s`` (descending).

    The rank counts those above ``rtol`` times ``scale`` (default the largest; pass the
    size of the terms a matrix was computed from when it may be rounding noise only).
    """
    top = (float(s[0]) if s.size else 0.0) if scale is None else float(scale)
    if s.size == 0 or not top > 0.0:
        return 0
    return int(np.count_nonzero(s > rtol * top))


def range_and_null(
    A: np.ndarray, rtol: float = RANK_RTOL, scale: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Orthonormal bases of range(A), null(A), null(Aᵀ), and the rank r.

    The bases are (m, r), (n, n - r) and (m, m - r); ``scale`` as in :func:`rank_of`.
    """
    u, s, vt = svd(A, full=True)
    r = rank_of(s, rtol, scale)
    return u[:, :r], vt[r:].T.copy(), u[:, r:].copy(), r


def cholesky_inverse_factor(C: np.ndarray) -> np.ndarray | None:
    """R⁻¹ (upper triangular) with C = Rᵀ R, so C⁻¹ = R⁻¹ R⁻ᵀ; ``None`` if C is not SPD.

    Uses ``dpotrf`` and ``dtrtri`` (``dpotri``, the direct inverse, goes through OpenBLAS
    threads).
    """
    r, info = lapack.dpotrf(C, lower=0, clean=1)
    if info != 0:
        return None
    rinv, info = lapack.dtrtri(r, lower=0)
    if info != 0:  # pragma: no cover - a positive diagonal is invertible
        return None
    return rinv


def spd_logdet(C: np.ndarray) -> float | None:
    """Log det C of a symmetric positive-definite ``C`` (Cholesky); ``None`` if not SPD."""
    r, info = lapack.dpotrf(C, lower=0, clean=0)
    if info != 0:
        return None
    return 2.0 * float(np.log(np.diagonal(r)).sum())


def sym_eig(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (ascending) and orthonormal eigenvectors (columns) of symmetric ``A``."""
    w, v, info = lapack.dsyevd(A, compute_v=1, lower=0)
    if info != 0:  # pragma: no cover
        return np.linalg.eigh(A)
    return w, v


def sym_eigvals(A: np.ndarray) -> np.ndarray:
    """Eigenvalues (ascending) of symmetric ``A``."""
    w, _, info = lapack.dsyevd(A, compute_v=0, lower=0)
    if info != 0:  # pragma: no cover
        return np.linalg.eigvalsh(A)
    return w


def relative(residual: SupportsFloat, *scales: SupportsFloat) -> float:
    """``residual`` divided by the largest of ``scales`` (1 if all are ~0)."""
    scale = max((float(s) for s in scales), default=0.0)
    return float(residual) / scale if scale > 1e-300 else float(residual)

"""The grasp-force QP with its equalities eliminated, and the null spaces that do it.

The equalities A x = b are eliminated as x = x0 + Z y, with Z an orthonormal null-space basis
of A from a QR of Aᵀ (:func:`fivehand._util.linalg.full_row_rank_qr`), or one SVD near rank
deficiency; that leaves a small inequality-only QP in y (:class:`ReducedQP`). Normal-force rows
n·f >= 0 that the friction rows already imply (f_min = 0, no f_max, μ > 0) are left out of it
(their multipliers are 0). The null space of an A seen before (the same grasp under another
load, objective or bounds) is reused from a bounded, thread-safe cache.

:func:`polish` moves a solved answer onto the exact optimum of its active set, so that it is
the same bits in every process.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..._util.linalg import eye, full_row_rank_qr, kkt_polish
from .problem import GraspForceQP
from .result import CHECK_TOL


@dataclass(frozen=True)
class ReducedQP:
    """The QP after eliminating A x = b: x = x0 + Z y, min ½yᵀHy + gᵀy, l <= Cy <= u.

    Attributes:
        x0: particular solution, shape (n,); Z: null-space basis, shape (n, n − rank A).
        H, g, C, l, u: the reduced QP in y (C, l, u: the rows ``rows`` of the QP's C).
        eq_gap: ‖A x0 − b‖_∞; > 0 means the equalities cannot hold.
        rows: indices of the QP's inequality rows kept (the others are implied).
        h: when the QP's H is h·I (every objective the builder makes), H = h·I exactly here
            too (Z is orthonormal) and this is h; else None.
    """

    x0: np.ndarray
    Z: np.ndarray
    H: np.ndarray
    g: np.ndarray
    C: np.ndarray
    l: np.ndarray  # noqa: E741 (ProxQP's name for the lower bounds, l <= C x <= u; a public field)
    u: np.ndarray
    eq_gap: float
    rows: np.ndarray | None = None
    h: float | None = None

    def full_duals(self, z: np.ndarray, n_in: int) -> np.ndarray:
        """Multipliers of all ``n_in`` inequality rows from those of the kept rows (0 elsewhere)."""
        return full_duals(z, self.rows, n_in)


def full_duals(z: np.ndarray, rows: np.ndarray | None, n_in: int) -> np.ndarray:
    """Multipliers of all ``n_in`` inequality rows from those ``z`` of the rows ``rows``, 0 elsewhere.

    ``rows`` None means all rows.
    """
    if rows is None:
        return np.array(z)
    out = np.zeros(n_in)
    if leading_block(rows):
        out[: len(rows)] = z
    else:
        out[rows] = z
    return out


#: A QR of Aᵀ is trusted for the null space when min|R_ii| / max|R_ii| exceeds this;
#: closer to rank deficiency the SVD decides the rank (tolerance 1e-10 relative).
QR_PIVOT_RATIO = 1e-6


def _null_space_qr(A: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(P, Z) from a Householder QR of Aᵀ = Q R: P = Q₁ R⁻ᵀ, Z = Q₂.

    None when A is close to rank deficient (:data:`QR_PIVOT_RATIO`).
    """
    qr = full_row_rank_qr(A, pivot_ratio=QR_PIVOT_RATIO)
    if qr is None:
        return None
    Q, Rinv = qr
    m = A.shape[0]
    return Q[:, :m] @ Rinv.T, np.ascontiguousarray(Q[:, m:])


def _null_space_svd(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(P, Z) from one SVD of A = U S Vᵀ, the rank r decided at 1e-10 relative.

    P = V_r S_r⁻¹ U_rᵀ (the pseudo-inverse), Z = the last n − r columns of V.
    """
    U, s, Vt = np.linalg.svd(A)
    r = int(np.sum(s > 1e-10 * max(1.0, s[0]))) if s.size else 0
    return Vt[:r].T @ (U[:, :r].T / s[:r, None]), np.ascontiguousarray(Vt[r:].T)


#: Null spaces kept for reuse, keyed by the bytes of A: the same grasp under another
#: load (or objective, or bounds) has the same A, and its QR is then skipped.
_NULL_SPACES: dict[tuple[tuple[int, ...], bytes], tuple[np.ndarray, np.ndarray]] = {}


_NULL_SPACES_MAX = 256


_NULL_SPACES_LOCK = threading.Lock()


def _null_space(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(P, Z) with x0 = P b the minimum-norm solution of A x = b and Z an orthonormal null-space basis.

    Both are read-only, shared between calls with the same A.
    """
    key = (A.shape, A.tobytes())
    hit = _NULL_SPACES.get(key)
    if hit is not None:
        return hit
    out = _null_space_qr(A) or _null_space_svd(A)
    for arr in out:
        arr.setflags(write=False)
    with _NULL_SPACES_LOCK:
        if len(_NULL_SPACES) >= _NULL_SPACES_MAX:
            _NULL_SPACES.pop(next(iter(_NULL_SPACES)))
        _NULL_SPACES[key] = out
    return out


def kept_rows(qp: GraspForceQP) -> tuple[np.ndarray | None, np.ndarray, np.ndarray, np.ndarray]:
    """``rows, C, l, u``: the indices ``_implied_rows`` keeps (None: all) and those inequality rows.

    A leading block is sliced, not gathered.
    """
    rows = _implied_rows(qp)
    if rows is None:
        return rows, qp.C, qp.l, qp.u
    if leading_block(rows):
        k = len(rows)
        return rows, qp.C[:k], qp.l[:k], qp.u[:k]
    return rows, qp.C[rows], qp.l[rows], qp.u[rows]


def _implied_rows(qp: GraspForceQP) -> np.ndarray | None:
    """Indices of the inequality rows to keep; None when all are kept.

    All but the normal-force rows n·f >= 0 that the friction rows imply (f_min = 0, no f_max,
    a contact with cone rows and μ > 0, where the face rows sum to −k μ cos(π/k) n·f <= 0).
    """
    if qp.kept_rows is not None:  # found by the builder
        return qp.kept_rows if len(qp.kept_rows) < qp.C.shape[0] else None
    nb = qp.blocks["normal"]
    if nb.stop == nb.start:
        return None
    lo, hi = qp.l[nb], qp.u[nb]
    if lo.any() or np.isfinite(hi).any():
        return None
    implied = [c.model != "fpc" and c.mu > 0.0 for c in qp.contacts]
    if not any(implied):
        return None
    keep = np.ones(qp.C.shape[0], dtype=bool)
    keep[nb.start : nb.stop] = ~np.array(implied)
    return np.flatnonzero(keep)


def multiple_of_identity(H: np.ndarray) -> float | None:
    """H when H = h·I exactly with h > 0, else None."""
    n = H.shape[0]
    h = float(H[0, 0]) if n else 0.0
    if not h > 0.0:
        return None
    if H.dtype == np.float64 and H.shape == (n, n):  # one comparison of bytes with a cached h·I
        return h if H.tobytes() == _scaled_eye_bytes(n, h) else None
    return h if np.count_nonzero(H) == n and (H.diagonal() == h).all() else None


@lru_cache(maxsize=64)
def _scaled_eye_bytes(n: int, h: float) -> bytes:
    return (np.eye(n) * h).tobytes()


def leading_block(rows: np.ndarray | None) -> bool:
    """True when ``rows`` (sorted, distinct) are 0, 1, …, len − 1: a slice, not a gather."""
    return rows is not None and len(rows) > 0 and rows[0] == 0 and rows[-1] == len(rows) - 1


def reduce_equalities(qp: GraspForceQP) -> ReducedQP:
    """Eliminate the equalities of ``qp``: a QR of Aᵀ, or one SVD of A near rank deficiency.

    The QR is used when A is well away from rank deficiency, else one SVD of A (which also
    decides the rank); the null space of an A seen before is reused. Implied normal-force rows
    are dropped.

    With H = h·I (every objective the builder makes) the reduced Hessian is h·I and
    the reduced gradient Zᵀg exactly: x0 lies in the range of Aᵀ, orthogonal to Z.
    """
    A, b = qp.A, qp.b
    P, Z = _null_space(A)
    x0 = P @ b
    eq_gap = float(np.maximum.reduce(np.abs(A @ x0 - b))) if b.size else 0.0
    rows, C, lo, u = kept_rows(qp)
    shift = C @ x0
    H, g = qp.H, qp.g
    h = multiple_of_identity(H)
    if h is not None:
        Hr = eye(Z.shape[1]) * h
        gr = Z.T @ g if g.any() else np.zeros(Z.shape[1])
    else:
        Hr, gr = Z.T @ (H @ Z), Z.T @ (H @ x0 + g)
    return ReducedQP(x0=x0, Z=Z, H=Hr, g=gr, C=C @ Z, l=lo - shift, u=u - shift, eq_gap=eq_gap, rows=rows, h=h)


#: A row of C y within this of its bound (relative to ``1 + |bound|``) is active when polishing.
POLISH_ACTIVE_TOL = 1e-9


def polish(red: ReducedQP, y: np.ndarray) -> np.ndarray:
    """The optimum of ``red`` on the active set of ProxQP's answer ``y`` (:func:`~fivehand._util.linalg.kkt_polish`).

    Rows within :data:`POLISH_ACTIVE_TOL` of a bound are active; ``y`` itself is returned when the
    polished point is not feasible (to :data:`CHECK_TOL`) or not at least as good. The optimum is
    unique (strictly convex objective), so the answer repeats bit for bit across processes.
    """
    return kkt_polish(red.H, red.g, red.C, red.l, red.u, y, POLISH_ACTIVE_TOL, CHECK_TOL)

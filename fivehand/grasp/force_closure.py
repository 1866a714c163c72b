"""Force-closure test, exact for the discretised (pyramid) cones.

Definition (``docs/conventions.md``): a grasp with primitive
wrenches w_1 … w_n in R^d (d = 3 planar, 6 spatial) is in force closure when the
w_i span R^d and a strictly positive combination Σ λ_i w_i = 0 exists;
equivalently the origin lies strictly inside their convex hull. Degenerate sets
(rank < d, fewer than d + 1 wrenches, empty) are simply *not* force closure.

Method, for one wrench set or a stack of them (:func:`closure_stack`):

1. rank by SVD (singular values above ``RANK_TOL`` times the largest);
2. two certificates from the projection p of the all-ones vector on the column
   space of W (p = W y, y the least-squares solution of W y = 1): if every p_i > 0,
   the hyperplane normal to y has every w_i strictly on one side, so no positive
   combination can vanish (*not* force closure); if every 1 − p_i > 0, then
   λ = 1 − p is a strictly positive combination with Wᵀλ = 0 (force closure).
   Together they decide about half of random 5-contact grasps without solving anything;
3. otherwise one non-negative least-squares problem (Lawson–Hanson active set,
   finite and exact up to round-off). Writing λ = 1 + μ with μ >= 0, a strictly
   positive combination exists iff min_{μ >= 0} ‖Wᵀ μ + Wᵀ 1‖ = 0.

``margin`` is min λ / Σ λ of the certificate λ found (NNLS gives min λ = 1): every weight of the
normalised certificate λ / Σλ is >= margin, so it is a lower bound on the LP
margin t* = max { min_i λ_i : Wᵀλ = 0, Σλ = 1 } (which lies in (0, 1/n]). It is
> 0 exactly when the grasp is in force closure, and 0 otherwise.

Scale: the verdict is invariant under any invertible linear map of the wrench space
(such as a change of torque reference or of ρ). :func:`force_closure` therefore
tests the grasp's normalised wrenches (:func:`.wrench.normalized_wrenches`), and
:func:`force_closure_test` divides each column of the wrenches it is given by its
largest magnitude first, so that neither verdict depends on units.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import nnls

try:  # scipy >= 1.15 runs Lawson–Hanson in compiled code behind a Python wrapper whose
    # argument checks cost about a third of the call on these small problems
    from scipy.optimize._slsqplib import nnls as _nnls_kernel
except ImportError:  # pragma: no cover - older scipy: the public function only
    _nnls_kernel = None

from .._util.errors import InvalidParameter
from .contact import Contact, contact_arrays
from .friction import DEFAULT_EDGES, check_edges
from .wrench import normalized_wrenches, user_convention

#: Relative tolerance on singular values for the rank.
RANK_TOL = 1e-9
#: Relative tolerance on the NNLS residual for "a zero combination exists".
RESIDUAL_TOL = 1e-9
#: A projection certificate (module docs, step 2) must clear zero by this much (its
#: entries are O(1)), far above their round-off.
SEPARATION_TOL = 1e-12


@dataclass(frozen=True)
class ForceClosureResult:
    """Verdict of :func:`force_closure_test`.

    Attributes:
        is_force_closure: the verdict.
        margin: lower bound on the LP margin t* (see module docs); 0 if not FC.
        rank: rank of the wrench set (d means it spans the wrench space).
        dim: d, the wrench-space dimension (3 planar, 6 spatial).
        residual: ‖Wᵀλ‖ / ‖Wᵀ1‖ of the best certificate λ found, in [0, 1]; ~0 when FC,
            1 when the verdict needed no NNLS (rank < d or a separating hyperplane),
            NaN for an empty set.
    """

    is_force_closure: bool
    margin: float
    rank: int
    dim: int
    residual: float

    def __bool__(self) -> bool:
        return self.is_force_closure


def as_wrench_array(wrenches: npt.ArrayLike) -> np.ndarray:
    """``wrenches`` as a finite float array of shape (n, d), else raise."""
    W = np.asarray(wrenches, dtype=float)
    if W.ndim != 2:
        raise InvalidParameter("wrenches", f"array of shape {W.shape}", "shape (n, d)")
    if not np.all(np.isfinite(W)):
        raise InvalidParameter("wrenches", "non-finite entries", "finite numbers")
    return W


def column_scales(W: np.ndarray) -> np.ndarray:
    """Largest |entry| of each column of ``W`` (..., n, d), 1 for a zero column: (..., d)."""
    s = np.max(np.abs(W), axis=-2) if W.shape[-2] else np.ones(W.shape[:-2] + W.shape[-1:])
    return np.where(s > 0.0, s, 1.0)


def solve_nnls(A: np.ndarray, b: np.ndarray, maxiter: int) -> tuple[np.ndarray | None, float]:
    """(μ, ‖Aμ − b‖) of min ‖Aμ − b‖ over μ >= 0; (None, nan) when it does not terminate.

    Lawson–Hanson, at most ``maxiter`` iterations. The kernel of the force-closure test and of
    the grasp-force solver's least-distance start.
    """
    if _nnls_kernel is not None:
        try:
            mu, res, info = _nnls_kernel(A, b, maxiter)
        except (TypeError, ValueError):  # pragma: no cover - the private signature changed
            pass
        else:
            return (mu, res) if info != 3 else (None, float("nan"))
    try:
        return nnls(A, b, maxiter=maxiter)
    except RuntimeError:  # pragma: no cover
        return None, float("nan")


def nnls_certificate(W: np.ndarray) -> tuple[bool, float, float]:
    """(force closure, margin, residual) of one full-rank set ``W`` (n, d) by NNLS."""
    n = W.shape[0]
    A = np.ascontiguousarray(W.T)
    b = -A.sum(axis=1)
    scale = float(np.sqrt(b @ b))
    if scale == 0.0:  # the plain sum already vanishes: λ = 1 is a certificate
        return True, 1.0 / n, 0.0
    mu, res = solve_nnls(A, b, 50 * n)
    if mu is None:  # pragma: no cover - Lawson–Hanson did not terminate
        return _lp_fallback(W)
    residual = float(res) / scale
    if residual > RESIDUAL_TOL:
        return False, 0.0, residual
    return True, 1.0 / float(n + mu.sum()), residual


def _decide(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """From projections p (N, n) of full-rank sets: (not FC certified, FC certified, margin).

    The margin is that of the FC certificate λ = 1 − p; shapes (N,).
    """
    lam = 1.0 - p
    low = np.minimum.reduce(lam, axis=1)
    pos = low > SEPARATION_TOL
    sep = np.minimum.reduce(p, axis=1) > SEPARATION_TOL
    return sep, pos, low / np.add.reduce(lam, axis=1)


def closure_stack(W: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Force closure of every wrench set of the stack ``W`` (N, n, d).

    ``W`` should be normalised (columns of comparable size, as the grasp's normalised
    wrenches or :func:`column_scales` give), since the rank is decided relative to
    the largest singular value. One batched QR gives R (d × d) per set: its singular
    values are those of W (the rank), and p = W (RᵀR)⁻¹ Wᵀ 1 the projection of the
    certificates (module docs, step 2); NNLS runs only for the sets they leave open.

    Returns:
        (fc, margin, rank, residual), shapes (N,) each: bool, float, int, float.
    """
    N, n, d = W.shape
    fc = np.zeros(N, dtype=bool)
    margin = np.zeros(N)
    residual = np.ones(N) if n else np.full(N, np.nan)
    if n == 0 or N == 0:
        return fc, margin, np.zeros(N, dtype=int), residual
    R = np.linalg.qr(W, mode="r")
    s = np.linalg.svd(R, compute_uv=False)
    rank = np.sum(s > RANK_TOL * s[:, :1], axis=1)
    if n <= d:
        return fc, margin, rank, residual
    live = np.flatnonzero(rank == d)
    if not live.size:
        return fc, margin, rank, residual
    Wl, Rl = W[live], R[live]
    z = np.linalg.solve(Rl.transpose(0, 2, 1), Wl.sum(axis=1)[:, :, None])
    p = (Wl @ np.linalg.solve(Rl, z))[:, :, 0]
    sep, pos, low = _decide(p)
    fc[live[pos]] = True
    margin[live[pos]] = low[pos]
    residual[live[pos]] = 0.0
    rest = live[~(sep | pos)]
    if rest.size:
        fc[rest], margin[rest], residual[rest] = _nnls_stack(W[rest])
    return fc, margin, rank, residual


def _nnls_stack(W: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`nnls_certificate` of each set of ``W`` (K, n, d), the data laid out once."""
    K, n, _ = W.shape
    A = np.ascontiguousarray(W.transpose(0, 2, 1))
    b = -np.add.reduce(A, axis=2)
    scale = np.sqrt(np.add.reduce(b * b, axis=1))
    fc, margin, residual = np.zeros(K, dtype=bool), np.zeros(K), np.zeros(K)
    for j in range(K):
        if scale[j] == 0.0:  # the plain sum already vanishes: λ = 1 is a certificate
            fc[j], margin[j] = True, 1.0 / n
            continue
        mu, res = solve_nnls(A[j], b[j], 50 * n)
        if mu is None:  # pragma: no cover - Lawson–Hanson did not terminate
            fc[j], margin[j], residual[j] = _lp_fallback(W[j])
            continue
        residual[j] = res / scale[j]
        if residual[j] <= RESIDUAL_TOL:
            fc[j], margin[j] = True, 1.0 / (n + mu.sum())
    return fc, margin, residual


def _lp_fallback(W: np.ndarray) -> tuple[bool, float, float]:  # pragma: no cover
    """The LP max t s.t. Wᵀλ = 0, Σλ = 1, λ >= t, for when NNLS does not converge."""
    from scipy.optimize import linprog

    n, d = W.shape
    c = np.r_[np.zeros(n), -1.0]
    A_eq = np.vstack([np.c_[W.T, np.zeros(d)], np.r_[np.ones(n), 0.0]])
    b_eq = np.r_[np.zeros(d), 1.0]
    A_ub = np.c_[-np.eye(n), np.ones(n)]
    r = linprog(c, A_ub=A_ub, b_ub=np.zeros(n), A_eq=A_eq, b_eq=b_eq, bounds=[(None, None)] * (n + 1), method="highs")
    t = float(r.x[-1]) if r.status == 0 else 0.0
    fc = t > RESIDUAL_TOL
    return fc, t if fc else 0.0, 0.0 if fc else 1.0


def closure_one(W: np.ndarray) -> tuple[bool, float, int, float]:
    """:func:`closure_stack` for one set ``W`` (n, d), with scalar bookkeeping.

    The same steps and tolerances, with one thin SVD for the rank and the projection.
    """
    n, d = W.shape
    if n == 0:
        return False, 0.0, 0, float("nan")
    U, s, _ = np.linalg.svd(W, full_matrices=False)
    rank = int(np.count_nonzero(s > RANK_TOL * s[0]))
    if n <= d or rank < d:
        return False, 0.0, rank, 1.0
    p = U @ np.add.reduce(U, axis=0)
    if np.minimum.reduce(p) > SEPARATION_TOL:
        return False, 0.0, rank, 1.0
    lam = 1.0 - p
    low = np.minimum.reduce(lam)
    if low > SEPARATION_TOL:
        return True, float(low / np.add.reduce(lam)), rank, 0.0
    fc, margin, residual = nnls_certificate(W)
    return fc, margin, rank, residual


def _result(W: np.ndarray) -> ForceClosureResult:
    fc, margin, rank, residual = closure_one(W)
    return ForceClosureResult(fc, margin, rank, W.shape[1], residual)


def force_closure_test(wrenches: npt.ArrayLike) -> ForceClosureResult:
    """Whether the origin is strictly inside the convex hull of ``wrenches``.

    Args:
        wrenches: primitive wrenches, shape (n, d), one per row. Each column is
            divided by its largest |entry| first (the verdict does not change), so
            the rank does not depend on the units of the columns.

    Returns:
        A :class:`ForceClosureResult`; never raises on degenerate sets.
    """
    W = as_wrench_array(wrenches)
    return _result(W / column_scales(W))


def force_closure(
    contacts: Sequence[Contact],
    friction_edges: int = DEFAULT_EDGES,
    center: npt.ArrayLike | None = None,
    torque_length: float | None = None,
) -> ForceClosureResult:
    """Force-closure test of a grasp given as contacts (see :func:`primitive_wrenches`).

    The verdict, rank and margin do not depend on ``center`` or ``torque_length``
    (they are checked, then the grasp's normalised wrenches are tested), so they are
    the same at every scale and placement of the grasp.
    """
    arr = contact_arrays(contacts)
    k = check_edges(friction_edges)
    if center is not None or torque_length is not None:
        user_convention(arr, center, torque_length)  # validated, though the verdict ignores them
    return _result(normalized_wrenches(arr, k)[0])

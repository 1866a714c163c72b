"""Starting points of a ProxQP solve: the least-distance optimum, cold, and a previous result, warm.

After the elimination the Hessian of every QP the builder makes is h·I, so the optimum is that
of a least-distance problem, which one non-negative least-squares problem gives
(:func:`ldp_start`; Lawson & Hanson 1974, ch. 23; the same NNLS kernel as the force-closure
test). On the full problem the equalities are handled by the projector onto null(A) from one
Cholesky of A Aᵀ (:func:`projected_ldp_start`), which needs no elimination. ProxQP only starts
at these points: its own convergence test decides the answer. A previous result of a QP of the
same shape starts the next solve (:func:`warm_point`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Final

import numpy as np
from scipy.linalg import lapack

from ..._util.errors import InvalidParameter
from ..._util.linalg import eye
from ..force_closure import solve_nnls
from .problem import GraspForceQP
from .reduce import ReducedQP, kept_rows, multiple_of_identity
from .result import CHECK_TOL, GraspForceResult


class _Verdict(enum.Enum):
    """The type of :data:`INCONSISTENT` (an enum member, so that the checker narrows ``is`` tests)."""

    INCONSISTENT = enum.auto()


#: Returned by :func:`ldp_start` when the inequalities are inconsistent.
INCONSISTENT: Final = _Verdict.INCONSISTENT


#: Starting penalty μ of a solve started from the LDP point (the optimum up to round-off):
#: small, so that ProxQP certifies that point in a few iterations.
LDP_MU = 1e-5


def ldp_start(red: ReducedQP) -> tuple[np.ndarray, np.ndarray] | _Verdict | None:
    """ProxQP's starting point (y, z) from the least-distance problem, or None.

    After the elimination the Hessian of every QP the builder makes is h·I (Z is
    orthonormal and H = I or r·I), so the problem is min ‖y − y_c‖ subject to the rows
    of C, y_c = −g/h: a least-distance program, which Lawson & Hanson (1974, ch. 23)
    reduce to one non-negative least-squares problem, min ‖E u − e‖ over u >= 0 with
    E = [Gᵀ; hᵀ] for the rows written G v >= h. Its solution gives the optimum
    v = −r[:n] / r[n] (r = E u − e) and the multipliers λ = −u / r[n]; r = 0 means the
    rows are inconsistent (``INCONSISTENT`` is returned, for the LP to confirm). The
    answer still comes from ProxQP, which only starts at this point; None when H is not
    a multiple of I or a row is two-sided. ``red`` may also be the projected form of
    :func:`projected_ldp_start` (Z the projector onto null(A), C the rows C Z): only H (or
    ``red.h``), g, C, l and u are read.
    """
    H, C, lo, u = red.H, red.C, red.l, red.u
    n, m = H.shape[0], C.shape[0]
    if n == 0 or m == 0:
        return None
    h = red.h
    if h is None:  # not known from the reduction: check
        h = H[0, 0]
        if not h > 0.0 or np.maximum.reduce(np.abs(H - h * np.eye(n)), axis=None) > 1e-12 * h:
            return None
    gz = not red.g.any()  # y_c = −g / h = 0
    if np.maximum.reduce(lo) == -np.inf:  # every row one-sided above (friction and normal rows)
        sign: float | np.ndarray = -1.0  # G v >= h: −C v >= −(u − C y_c)
        if gz:
            yc, rhs = None, -u
        else:
            yc = red.g * (-1.0 / h)
            rhs = C @ yc
            rhs -= u
    else:
        upper = u < np.inf
        lower = lo > -np.inf
        if (upper & lower).any():  # torque rows (two-sided): left to ProxQP alone
            return None
        yc = red.g * (-1.0 / h)
        Cy = C @ yc
        sign = np.where(upper, -1.0, 1.0)  # G v >= h: −C v >= −(u − C y_c) above, C v >= l − C y_c below
        rhs = np.where(upper, Cy - u, lo - Cy)
    s = float(np.maximum.reduce(rhs))
    if not s > 0.0:  # v = 0 already satisfies every row
        return (np.zeros(n) if yc is None else yc), np.zeros(m)
    # solve for v / s: r[n] = −1 / (1 + ‖v / s‖²) then stays far from 0 unless the rows
    # are inconsistent (unscaled, a distance of 1e6 would put it at 1e-12)
    E = np.empty((n + 1, m))
    if type(sign) is float:
        np.negative(C.T, out=E[:n])
    else:
        np.multiply(C.T, sign, out=E[:n])
    np.multiply(rhs, 1.0 / s, out=E[n])
    e = np.zeros(n + 1)
    e[n] = 1.0
    lam, _ = solve_nnls(E, e, 50 * m)
    if lam is None:  # pragma: no cover - Lawson–Hanson did not terminate
        return None
    r = E @ lam
    rn = float(r[n]) - 1.0
    # r = E λ − e carries round-off ~ eps ‖λ‖₁ (E's entries are O(1)): inconsistent rows leave
    # |r[n]| at that level, consistent ones far above; the test is relative to ‖λ‖₁ because an
    # absolute one misreads a large λ (a "normal" objective's far centre)
    if not abs(rn) > 1e-9 * max(1.0, float(np.add.reduce(lam))):
        return INCONSISTENT
    y = r[:n] * (-s / rn)
    if yc is not None:
        y += yc
    lam *= sign * (h * s / rn)
    return y, lam


#: The projected start (:func:`projected_ldp_start`) is used when the Cholesky factor of
#: A Aᵀ has min / max diagonal above this (cond(A) within ~1e3: the projector's round-off is then
#: ~1e-10, which only moves the start); otherwise the QR elimination decides.
PROJECTED_PIVOT_RATIO = 1e-3


@dataclass(frozen=True)
class ProjectedStart:
    """The exact optimum of a QP (equalities kept) and its multipliers, from :func:`projected_ldp_start`.

    x (n,), y (n_eq,) of A x = b, z (k,) of the rows ``rows`` of C (C, l, u: those rows).
    """

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    C: np.ndarray
    l: np.ndarray  # noqa: E741 (ProxQP's name for the lower bounds, l <= C x <= u; a public field)
    u: np.ndarray
    rows: np.ndarray | None


def projected_ldp_start(qp: GraspForceQP) -> ProjectedStart | None:
    """The optimum of ``qp`` by one least-distance problem on the full variables, or None.

    None when it does not apply (H not h·I, A not clearly of full row rank, a two-sided row,
    inconsistent rows, or no row binds at the equality optimum: the elimination path handles those).

    With N = I − Aᵀ(AAᵀ)⁻¹A the projector onto null(A) and x0 = Aᵀ(AAᵀ)⁻¹b, every
    equality-feasible x is x0 + N v, and min ½h‖x‖² + gᵀx over them is the least-distance problem
    of :func:`ldp_start` in v with the rows C N (its minimiser lies in the range of N, so it needs
    no null-space basis): one Cholesky of the d × d matrix A Aᵀ and one NNLS. The equality
    multipliers y = −(AAᵀ)⁻¹A(Hx + g + Cᵀz) make the dual residual 0.
    """
    H, A, b = qp.H, qp.A, qp.b
    d, n = A.shape
    if d == 0 or d >= n:
        return None
    h = multiple_of_identity(H)
    if h is None:
        return None
    rows, C, lo, u = kept_rows(qp)
    if not C.shape[0]:
        return None
    # Rᵀ R = A Aᵀ (dpotrf) and R⁻¹ (dtrtri, not dpotrs/dtrtrs, which go through OpenBLAS
    # threads): W = R⁻ᵀA has orthonormal rows and N = I − WᵀW
    R, info = lapack.dpotrf(A @ A.T, lower=0, clean=1)
    if info != 0:
        return None
    piv = R.diagonal()
    if not piv.min() > PROJECTED_PIVOT_RATIO * piv.max():
        return None
    Rinv, info = lapack.dtrtri(R, lower=0)
    if info != 0:
        return None
    W = Rinv.T @ A
    N = eye(n) - W.T @ W
    x0 = W.T @ (Rinv.T @ b)
    g = qp.g
    gnz = bool(g.any())
    shift = C @ x0
    if not gnz and np.maximum.reduce(shift - u) <= CHECK_TOL and np.minimum.reduce(shift - lo) >= -CHECK_TOL:
        return None  # the equality optimum satisfies every row: the elimination path returns it as is
    proj = ReducedQP(
        x0=x0,
        Z=N,
        H=eye(n) if h == 1.0 else eye(n) * h,
        g=(N @ g) if gnz else np.zeros(n),
        C=C @ N,
        l=lo - shift,
        u=u - shift,
        eq_gap=0.0,
        rows=rows,
        h=h,
    )
    start = ldp_start(proj)
    if start is None or start is INCONSISTENT:
        return None
    x = x0 + start[0]
    z = start[1]
    dual = C.T @ z  # Hx + g + Cᵀz, which A y must cancel
    dual += h * x
    if gnz:
        dual += g
    y = Rinv @ (W @ dual)
    np.negative(y, out=y)
    return ProjectedStart(x, y, z, C, lo, u, rows)


#: Starting penalty μ of a warm-started solve (ProxQP's default, 1e-1, throws most of a
#: warm start away; much smaller values can stall on load sequences).
WARM_MU = 1e-3


def warm_point(qp: GraspForceQP, red: ReducedQP, warm: GraspForceResult) -> tuple[np.ndarray, np.ndarray] | None:
    """(y0, z0) in the reduced coordinates of ``qp`` from a previous result, checked.

    None when that result is not a solved one (the solve then starts cold).
    """
    n_in = qp.C.shape[0]
    if not isinstance(warm, GraspForceResult):
        raise InvalidParameter("warm_start", type(warm).__name__, "a GraspForceResult or None")
    if not warm.solved:
        return None
    x, z = warm.x, warm.duals
    if x.shape != (qp.n,) or z is None or z.shape != (n_in,) or not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
        got = (
            f"a result with {getattr(x, 'shape', '?')} forces and "
            f"{'no' if z is None else getattr(z, 'shape', '?')} duals"
        )
        raise InvalidParameter(
            "warm_start", got, f"a solved GraspForceResult of a QP with {qp.n} variables and {n_in} inequality rows"
        )
    return red.Z.T @ (x - red.x0), (z if red.rows is None else z[red.rows])


def free_optimum(qp: GraspForceQP, red: ReducedQP) -> np.ndarray | None:
    """The minimiser y of the reduced objective alone when it satisfies every inequality, else None.

    The inequalities hold to ``CHECK_TOL``. Tried for the ``"l2"`` objective, whose free optimum
    is x0 itself, the minimum-norm equilibrium (then g = Zᵀx0 = 0 and y = 0), and
    whenever nothing is left to optimise.
    """
    g = red.g
    if red.Z.shape[1] and not (qp.objective == "l2" and (not g.any() or np.maximum.reduce(np.abs(g)) < 1e-12)):
        return None
    if not red.u.size or (
        np.minimum.reduce(red.u) >= -CHECK_TOL and np.maximum.reduce(red.l) <= CHECK_TOL
    ):  # C y = 0 at y = 0
        return np.zeros(red.Z.shape[1])
    return None

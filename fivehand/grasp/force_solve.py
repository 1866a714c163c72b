"""Solve the grasp-force QP of :mod:`.force_qp` with ProxSuite (ProxQP).

Small problems (up to ``DENSE_MAX_VARS`` force coordinates, about 15 point
contacts) use ProxQP dense after the equalities A x = b are eliminated
(x = x0 + Z y, with Z an orthonormal null-space basis of A from a QR of Aᵀ, or an
SVD near rank deficiency), which leaves a small inequality-only QP in y; that is
both faster and better conditioned for ProxQP on these tiny problems. Normal-force
rows n·f >= 0 that the friction rows already imply (f_min = 0, no f_max, μ > 0) are
left out of that QP (their multipliers are 0). Larger problems go to ProxQP sparse on
the full problem (the reduced one would be dense and cost O(n³) per iteration).

If b is not in the range of A (e.g. an external torque about the line through
collinear contacts), the problem is infeasible before any solve. When the equality
optimum already satisfies every inequality (e.g. no load and f_min = 0), it is the
answer and ProxQP does not run. The result reports forces, normal forces, residuals
and the solver statistics, and can re-check itself against the QP it came from.

ProxQP dense runs with the PrimalDualLDLT backend (``Automatic`` picks PrimalLDLT for
these shapes, ~1.5x slower here) and without Ruiz equilibration on the first
attempt (these problems are already well scaled; setup drops from ~26 to ~8 µs).
A cold solve starts at the optimum of a least-distance problem (:func:`ldp_start`:
one Lawson–Hanson NNLS, the same kernel as the force-closure test). First on the full
problem (:func:`projected_ldp_start`: the equalities handled by the projector onto
null(A) from one Cholesky of A Aᵀ, so no elimination is needed): ProxQP dense runs on
the full problem with its equalities from that point and its multipliers, and its own
convergence test (primal and dual residuals and the duality gap) usually passes at
once; when that start does not apply (H not h·I, A Aᵀ near singular, two-sided rows,
no row binding) or ProxQP does not certify it within ``PROBE_ITER`` iterations, the
elimination path above solves from scratch, from the LDP optimum of the reduced QP (then
1-5 iterations instead of 11-19). Either way ProxQP's test decides the answer.
A previous result can warm-start the next solve (``warm_start=``); a
:class:`GraspForceSolver` keeps one ProxQP object for a sequence of QPs of one
shape and updates it in place (the fastest path, ~5 iterations per step).

Budget (every solve is bounded): a first attempt of at most ``max_iter`` (default
1000) ProxQP iterations, each with at most ``MAX_INNER`` = 100 inner Newton steps.
If it has not converged after ``PROBE_ITER`` = 50 iterations, an exact LP (HiGHS)
decides whether any force vector with every coordinate within ±``MAX_FORCE`` = 1e6 N
satisfies the constraints: if none does, the status is ``"infeasible"`` at once;
otherwise the attempt continues, and if it fails, one preconditioned retry of at
most 10 × ``max_iter`` iterations follows. The whole solve also stops at ``time_limit`` seconds
(default 10 s), checked every ``CHUNK`` = 200 iterations. A solve stopped by either
budget has status ``"max_iter"`` and a reason saying which budget and how much was used.

Statuses: ``"solved"``, ``"infeasible"`` (with a reason), ``"max_iter"`` (stopped at a
budget), ``"inaccurate"`` (the solver said solved but the re-check failed).
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import numpy as np
import proxsuite
from numpy.linalg import solve as lapack_solve
from scipy.linalg import lapack
from scipy.linalg import lstsq as scipy_lstsq

from .._util.errors import InvalidParameter
from .._util.validation import number_in_range, positive_number
from .force_closure import _nnls
from .force_qp import MAX_FORCE, GraspForceQP, uniform_slices

#: Default absolute tolerance handed to ProxQP.
EPS_ABS = 1e-10
#: Tolerance of :meth:`GraspForceResult.check` on residuals and violations.
CHECK_TOL = 1e-8
#: Problems with more force coordinates go to ProxQP sparse without elimination.
DENSE_MAX_VARS = 45
#: ProxQP iterations per call; the time budget is checked between calls.
CHUNK = 200
#: Inner (semismooth Newton) steps per ProxQP iteration. ProxQP's default, 1500, let
#: one hostile 6-contact problem run 66 million inner steps (117 s) on its retry.
MAX_INNER = 100
#: Default wall-clock budget of one solve [s].
TIME_LIMIT = 10.0
#: ``eps_abs`` is absolute for problems asking for forces up to this [N] and relative
#: beyond (double precision resolves 1e-10 N next to 1e3 N, not next to 1e6 N).
ABSOLUTE_UP_TO = 1e3
#: The retry gets this many times ``max_iter``.
RETRY_FACTOR = 10
#: Iterations after which an unsolved problem is checked by the LP first: feasible
#: problems here need 5-20 iterations, while ProxQP (with its infeasibility test off,
#: see :func:`configure`) would spend all ``max_iter`` on an infeasible one (~16 ms).
PROBE_ITER = 50

#: Dense factorisation used for every solve (see the module docstring).
DENSE_BACKEND = proxsuite.proxqp.dense.DenseBackend.PrimalDualLDLT
# looked up once: proxsuite's module attributes go through a Python __getattr__
_DENSE_QP, _DENSE = proxsuite.proxqp.dense.QP, proxsuite.proxqp.dense.Dense
_WARM_START = proxsuite.proxqp.InitialGuess.WARM_START

_STATUS = {
    proxsuite.proxqp.PROXQP_SOLVED: "solved",
    proxsuite.proxqp.PROXQP_PRIMAL_INFEASIBLE: "infeasible",
    proxsuite.proxqp.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE: "infeasible",
    proxsuite.proxqp.PROXQP_DUAL_INFEASIBLE: "unbounded",
    proxsuite.proxqp.PROXQP_MAX_ITER_REACHED: "max_iter",
    proxsuite.proxqp.PROXQP_NOT_RUN: "not_run",
}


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
    l: np.ndarray
    u: np.ndarray
    eq_gap: float
    rows: np.ndarray | None = None
    h: float | None = None

    def full_duals(self, z: np.ndarray, n_in: int) -> np.ndarray:
        """Multipliers of all ``n_in`` inequality rows from those of the kept rows (0 elsewhere)."""
        rows = self.rows
        if rows is None:
            return np.array(z)
        out = np.zeros(n_in)
        if len(rows) and rows[0] == 0 and rows[-1] == len(rows) - 1:  # a leading block
            out[:len(rows)] = z
        else:
            out[rows] = z
        return out
#: A QR of Aᵀ is trusted for the null space when min|R_ii| / max|R_ii| exceeds this;
#: closer to rank deficiency the SVD decides the rank (tolerance 1e-10 relative).
QR_PIVOT_RATIO = 1e-6


def _null_space_qr(A: np.ndarray):
    """(P, Z) from a Householder QR of Aᵀ = Q R (LAPACK dgeqrf/dorgqr/dtrtri, ~10 µs
    here against ~25 µs for numpy's SVD): P = Q₁ R⁻ᵀ, Z = Q₂; None when A is close
    to rank deficient."""
    m, n = A.shape
    if m == 0 or m >= n:
        return None
    # [Aᵀ 0] (n × n) factorises into the same reflectors (the zero columns add none), so
    # dorgqr can build all of Q in place from dgeqrf's output
    pad = np.zeros((n, n), order="F")
    pad[:, :m] = A.T
    qr, tau, _, info = lapack.dgeqrf(pad, overwrite_a=1)
    piv = np.abs(qr.diagonal()[:m])
    if info != 0 or piv.min() <= QR_PIVOT_RATIO * piv.max():
        return None
    # R⁻¹ by dtrtri: dtrtrs went through OpenBLAS threads here and stalled for
    # milliseconds when the two cores were busy with other processes. dtrtri reads and
    # writes the upper triangle only: the reflectors below it are masked off.
    Rinv, info2 = lapack.dtrtri(qr[:m, :m], lower=0)
    Q, _, info = lapack.dorgqr(qr, tau, overwrite_a=1)
    if info != 0 or info2 != 0:
        return None
    Rinv *= _upper_mask(m)
    return Q[:, :m] @ Rinv.T, np.ascontiguousarray(Q[:, m:])


@lru_cache(maxsize=64)
def _upper_mask(m: int) -> np.ndarray:
    out = np.triu(np.ones((m, m)))
    out.setflags(write=False)
    return out


@lru_cache(maxsize=64)
def _eye(n: int) -> np.ndarray:
    out = np.eye(n)
    out.setflags(write=False)
    return out


def _null_space_svd(A: np.ndarray):
    """(P, Z) from one SVD of A = U S Vᵀ, the rank r decided at 1e-10 relative:
    P = V_r S_r⁻¹ U_rᵀ (the pseudo-inverse), Z = the last n − r columns of V."""
    U, s, Vt = np.linalg.svd(A)
    r = int(np.sum(s > 1e-10 * max(1.0, s[0]))) if s.size else 0
    return Vt[:r].T @ (U[:, :r].T / s[:r, None]), np.ascontiguousarray(Vt[r:].T)


#: Null spaces kept for reuse, keyed by the bytes of A: the same grasp under another
#: load (or objective, or bounds) has the same A, and its QR is then skipped.
_NULL_SPACES: dict = {}
_NULL_SPACES_MAX = 256
_NULL_SPACES_LOCK = threading.Lock()


def _null_space(A: np.ndarray):
    """(P, Z) with x0 = P b the minimum-norm solution of A x = b and Z an orthonormal
    null-space basis (both read-only, shared between calls with the same A)."""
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


def _kept_rows(qp: GraspForceQP) -> tuple[np.ndarray | None, np.ndarray, np.ndarray, np.ndarray]:
    """``rows, C, l, u``: the indices ``_implied_rows`` keeps (None: all) and those inequality
    rows (a leading block is sliced, not gathered)."""
    rows = _implied_rows(qp)
    if rows is None:
        return rows, qp.C, qp.l, qp.u
    if _leading(rows):
        k = len(rows)
        return rows, qp.C[:k], qp.l[:k], qp.u[:k]
    return rows, qp.C[rows], qp.l[rows], qp.u[rows]


def _implied_rows(qp: GraspForceQP) -> np.ndarray | None:
    """Indices of the inequality rows to keep: all but the normal-force rows n·f >= 0
    that the friction rows imply (f_min = 0, no f_max, a contact with cone rows and
    μ > 0, where the face rows sum to −k μ cos(π/k) n·f <= 0). None when all are kept."""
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
    keep[nb.start:nb.stop] = ~np.array(implied)
    return np.flatnonzero(keep)


def _multiple_of_identity(H: np.ndarray) -> float | None:
    """h when H = h·I exactly with h > 0, else None."""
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


def _leading(rows: np.ndarray | None) -> bool:
    """True when ``rows`` (sorted, distinct) are 0, 1, …, len − 1: a slice, not a gather."""
    return rows is not None and len(rows) > 0 and rows[0] == 0 and rows[-1] == len(rows) - 1


def reduce_equalities(qp: GraspForceQP) -> ReducedQP:
    """Eliminate the equalities of ``qp``: a QR of Aᵀ when A is well away from
    rank deficiency, else one SVD of A (which also decides the rank); the null
    space of an A seen before is reused. Implied normal-force rows are dropped.

    With H = h·I (every objective the builder makes) the reduced Hessian is h·I and
    the reduced gradient Zᵀg exactly: x0 lies in the range of Aᵀ, orthogonal to Z."""
    A, b = qp.A, qp.b
    P, Z = _null_space(A)
    x0 = P @ b
    eq_gap = float(np.maximum.reduce(np.abs(A @ x0 - b))) if b.size else 0.0
    rows, C, l, u = _kept_rows(qp)
    shift = C @ x0
    H, g = qp.H, qp.g
    h = _multiple_of_identity(H)
    if h is not None:
        Hr = _eye(Z.shape[1]) * h
        gr = Z.T @ g if g.any() else np.zeros(Z.shape[1])
    else:
        Hr, gr = Z.T @ (H @ Z), Z.T @ (H @ x0 + g)
    return ReducedQP(x0=x0, Z=Z, H=Hr, g=gr, C=C @ Z, l=l - shift, u=u - shift, eq_gap=eq_gap,
                     rows=rows, h=h)


@dataclass(frozen=True)
class GraspForceResult:
    """Contact forces found for a :class:`~fivehand.grasp.force_qp.GraspForceQP`.

    Attributes:
        status: ``"solved"`` | ``"infeasible"`` | ``"max_iter"`` | ``"inaccurate"`` | ...
        reason: one line explaining a status other than ``"solved"`` ("" if solved).
        x: the stacked force vector, shape (n,) (NaN if none was found).
        forces: per-contact force, shape (m, 2 | 3) [N], object frame.
        torsion: per-contact torsional moment, shape (m,) [N·m] (0 unless sfc).
        normal_forces: n_i · f_i, shape (m,) [N].
        total_normal_force: Σ normal forces [N].
        equilibrium_residual: ‖G x + w_ext‖_∞ [N, N·m].
        cone_margin: smallest friction-row slack [N] (>= 0 inside every pyramid).
        objective: objective value at x.
        iterations: solver iterations; solve_time: wall time of the solve [s].
        qp: the problem solved.
        duals: ProxQP's multipliers of the inequality rows ``qp.C``, shape (n_in,)
            (None when no solve ran); used by ``warm_start=``.
    """

    status: str
    reason: str
    x: np.ndarray
    forces: np.ndarray
    torsion: np.ndarray
    normal_forces: np.ndarray
    total_normal_force: float
    equilibrium_residual: float
    cone_margin: float
    objective: float
    iterations: int
    solve_time: float
    qp: GraspForceQP
    duals: np.ndarray | None = None

    @property
    def solved(self) -> bool:
        """True when a force vector satisfying every constraint was found."""
        return self.status == "solved"

    def check(self, tol: float = CHECK_TOL) -> bool:
        """Re-check x against the QP: equalities and inequalities hold to ``tol``."""
        if not np.all(np.isfinite(self.x)):
            return False
        return (
            self.qp.equality_residual(self.x) <= tol
            and self.qp.inequality_violation(self.x) <= tol
        )


def _split(qp: GraspForceQP, x: np.ndarray):
    """(forces (m, d), torsion (m,)) from the stacked x, without a loop when all contacts alike."""
    sl = qp.slices
    m, d, n = len(sl), qp.contacts[0].dim, qp.n
    nv = n // m
    if nv * m == n and sl == uniform_slices(m, nv):
        X = x.reshape(m, nv)
        return X[:, :d].copy(), (X[:, d].copy() if nv > d else np.zeros(m))
    forces = np.array([x[s][:d] for s in sl])
    torsion = np.array([x[s][d] if s.stop - s.start > d else 0.0 for s in sl])
    return forces, torsion


def make_result(qp: GraspForceQP, x, status: str, reason: str, iterations: int,
                solve_time: float, tol: float = CHECK_TOL, duals=None) -> GraspForceResult:
    """Assemble a :class:`GraspForceResult` from a candidate ``x`` (or None).

    One product each with A, G, C and N gives every reported residual and the
    self-check (the same values as the :class:`GraspForceQP` methods).
    """
    if x is None:
        m, d = len(qp.contacts), qp.contacts[0].dim
        nan = np.full(qp.n, np.nan)
        return GraspForceResult(status, reason, nan, np.full((m, d), np.nan), np.full(m, np.nan),
                                np.full(m, np.nan), float("nan"), float("nan"), float("nan"),
                                float("nan"), iterations, solve_time, qp, duals)
    x = np.asarray(x, dtype=float)
    forces, torsion = _split(qp, x)
    normal = qp.normals @ x
    mx = np.maximum.reduce
    b = qp.b
    if b.size:
        r = qp.A @ x
        r -= b
        eq_res = float(mx(np.abs(r, out=r)))
    else:
        eq_res = 0.0
    e = qp.G @ x  # in N, N·m about the caller's c
    e += qp.external_wrench
    equilibrium = float(mx(np.abs(e, out=e)))
    Cx = qp.C @ x
    if Cx.size:
        over = Cx - qp.u
        cone = qp.blocks["cone"]
        margin = -float(mx(over[cone])) if cone.stop > cone.start else np.inf  # min(u − Cx)
        viol = max(0.0, float(mx(over)), float(mx(qp.l - Cx)))
    else:
        margin, viol = np.inf, 0.0
    objective = 0.5 * float(x @ (qp.H @ x)) + float(qp.g @ x)
    # a NaN or inf in x reaches A x − b (0 · inf is NaN), so the residual test sees it
    if status == "solved" and not (eq_res <= tol and viol <= tol and (b.size or np.isfinite(x).all())):
        status = "inaccurate"
        reason = f"solver reported success but a constraint is off by {max(eq_res, viol):.2e}"
    return GraspForceResult(status, reason, x, forces, torsion, normal, float(np.add.reduce(normal)),
                            equilibrium, margin, objective, iterations, solve_time, qp, duals)


INFEASIBLE_REASON = (
    "no contact forces within ±{cap:g} N inside the friction pyramids and normal-force"
    "{torque} bounds balance the external wrench"
)


def _reason(qp: GraspForceQP) -> str:
    has_tau = qp.blocks["torque"].stop > qp.blocks["torque"].start
    return INFEASIBLE_REASON.format(cap=MAX_FORCE, torque=" and joint-torque" if has_tau else "")


def force_scale(qp: GraspForceQP) -> float:
    """The size of the forces the problem asks for [N]: max(1, |b|, finite |l|, |u|);
    ProxQP's absolute tolerances are taken relative to it."""
    if qp.force_scale is not None:  # found by the builder
        return qp.force_scale
    v = np.abs(np.concatenate([qp.b, qp.l, qp.u]))
    v = v[v < np.inf]
    return max(1.0, float(np.maximum.reduce(v))) if v.size else 1.0


def configure(settings, eps_abs: float = EPS_ABS, max_iter: int = 1000) -> None:
    """The ProxQP settings used throughout: tight absolute, no relative tolerance."""
    settings.eps_abs = eps_abs
    settings.eps_rel = 0.0
    settings.max_iter = max_iter
    settings.max_iter_in = MAX_INNER
    # ProxQP's default infeasibility test (1e-4) fires falsely on the nearly-linear
    # "normal" objective; infeasibility is confirmed by an exact LP instead.
    settings.eps_primal_inf = 1e-12
    settings.eps_dual_inf = 1e-12
    # A small dual residual alone can leave the objective 1e-5 off on these problems;
    # also require the duality gap to close.
    settings.check_duality_gap = True
    settings.eps_duality_gap_abs = 1e1 * eps_abs
    settings.eps_duality_gap_rel = 0.0
    settings.verbose = False


def setup_reduced(red: ReducedQP, eps_abs: float, max_iter: int, *,
                  precondition: bool = False, mu: float | None = None):
    """A ProxQP dense solver object (PrimalDualLDLT) initialised on a reduced QP."""
    n, n_in = red.H.shape[0], red.C.shape[0]
    solver = _DENSE_QP(n, 0, n_in, False, _DENSE, DENSE_BACKEND)
    configure(solver.settings, eps_abs, max_iter)
    solver.init(red.H, red.g, None, None, red.C, red.l, red.u,
                compute_preconditioner=precondition, mu_eq=mu, mu_in=mu)
    return solver


def _setup_sparse(qp: GraspForceQP, eps_abs: float, max_iter: int, *,
                  precondition: bool = False, mu: float | None = None):
    """A ProxQP sparse solver object on the full problem (equalities kept)."""
    import scipy.sparse as sp

    solver = proxsuite.proxqp.sparse.QP(qp.n, qp.A.shape[0], qp.C.shape[0])
    configure(solver.settings, eps_abs, max_iter)
    solver.init(sp.csc_matrix(qp.H), qp.g, sp.csc_matrix(qp.A), qp.b, sp.csc_matrix(qp.C),
                qp.l, qp.u, compute_preconditioner=precondition, mu_eq=mu, mu_in=mu)
    return solver


@dataclass
class _Run:
    """What a budgeted ProxQP run did: status, inner steps, outer iterations."""

    status: str
    inner: int
    outer: int


def _run(solver, max_iter: int, deadline: float, start=None, continued: bool = False) -> _Run:
    """Run ``solver`` for at most ``max_iter`` iterations, in chunks of ``CHUNK``, and
    stop between chunks once ``deadline`` (perf_counter) has passed. ``continued``:
    go on from the solver's previous result instead of starting."""
    st = solver.settings
    st.max_iter = min(CHUNK, max_iter)
    if continued:
        st.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        solver.solve()
    elif start is None:
        solver.solve()
    else:
        solver.solve(start[0], None, start[1])
    info = solver.results.info
    run = _Run(_STATUS.get(info.status, "not_run"), int(info.iter), int(info.iter_ext))
    while run.status == "max_iter" and run.outer < max_iter and time.perf_counter() < deadline:
        # continue from where it stopped (set only after a solve: proxsuite 0.8.0
        # segfaults on WARM_START_WITH_PREVIOUS_RESULT before the first one)
        st.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        st.max_iter = min(CHUNK, max_iter - run.outer)
        solver.solve()
        info = solver.results.info
        run = _Run(_STATUS.get(info.status, "not_run"), run.inner + int(info.iter),
                   run.outer + int(info.iter_ext))
    return run


#: Starting penalty μ of a warm-started solve (ProxQP's default, 1e-1, throws most of
#: a warm start away: 14 iterations instead of 5). 1e-5 and below sometimes stalled
#: to max_iter on load sequences; 1e-4 to 1e-3 never did in the cases measured.
WARM_MU = 1e-3


def _warm_point(qp: GraspForceQP, red: ReducedQP, warm: GraspForceResult):
    """(y0, z0) in the reduced coordinates of ``qp`` from a previous result, checked;
    None when that result is not a solved one (the solve then starts cold)."""
    n_in = qp.C.shape[0]
    if not isinstance(warm, GraspForceResult):
        raise InvalidParameter("warm_start", type(warm).__name__, "a GraspForceResult or None")
    if not warm.solved:
        return None
    x, z = warm.x, warm.duals
    if (x.shape != (qp.n,) or z is None
            or z.shape != (n_in,) or not (np.all(np.isfinite(x)) and np.all(np.isfinite(z)))):
        got = (f"a result with {getattr(x, 'shape', '?')} forces and "
               f"{'no' if z is None else getattr(z, 'shape', '?')} duals")
        raise InvalidParameter("warm_start", got,
                               f"a solved GraspForceResult of a QP with {qp.n} variables "
                               f"and {n_in} inequality rows")
    return red.Z.T @ (x - red.x0), (z if red.rows is None else z[red.rows])


@dataclass(frozen=True)
class _Budget:
    """The limits of one solve (module docs, "Budget")."""

    eps_abs: float
    max_iter: int
    time_limit: float
    t0: float
    #: polish a solved answer (:func:`polish`) so that it repeats bit for bit
    repeatable: bool = False

    @property
    def deadline(self) -> float:
        return self.t0 + self.time_limit


def _budget(qp: GraspForceQP, eps_abs, max_iter, time_limit, t0, repeatable=False) -> _Budget:
    if not (type(eps_abs) is float and 0.0 < eps_abs < np.inf):
        eps_abs = positive_number("eps_abs", eps_abs)
    if not (type(max_iter) is int and 1 <= max_iter <= 10**7):
        max_iter = int(number_in_range("max_iter", max_iter, 1, 10**7))
    if not (type(time_limit) is float and 0.0 < time_limit < np.inf):
        time_limit = positive_number("time_limit", time_limit, "s")
    return _Budget(eps_abs * max(1.0, force_scale(qp) / ABSOLUTE_UP_TO), max_iter, time_limit, t0,
                   bool(repeatable))


def solve_grasp_force_qp(qp: GraspForceQP, *, eps_abs: float = EPS_ABS,
                         max_iter: int = 1000,
                         warm_start: GraspForceResult | None = None,
                         time_limit: float = TIME_LIMIT,
                         repeatable: bool = False) -> GraspForceResult:
    """Solve ``qp`` with ProxQP, within the budget of the module docs.

    Args:
        eps_abs: ProxQP's absolute tolerance [N], multiplied by force_scale / 1e3 for
            problems asking for more than 1 kN (:func:`force_scale`).
        max_iter: iterations of the first attempt (the retry gets 10×).
        warm_start: a previous result of a QP of the same shape (same contacts and
            constraint rows, e.g. the same grasp under a changing load); its forces and
            duals start the solve (an unsolved one is ignored). The answer does not
            depend on it, only the time. Used by the dense path (≤ 45 coordinates).
        time_limit: wall-clock budget [s] of the whole solve.
        repeatable: :func:`polish` a solved answer so that it is the same bits in every
            process (the synthesiser's results are compared byte for byte); costs one
            small KKT solve. Dense path only (the sparse path, above 45 coordinates,
            returns ProxQP's answer).

    Never raises for an infeasible problem: the result's status says so.
    """
    t0 = time.perf_counter()
    bud = _budget(qp, eps_abs, max_iter, time_limit, t0, repeatable)
    if qp.n > DENSE_MAX_VARS:
        return _solve_sparse(qp, bud)
    if warm_start is None and not repeatable:
        res = _solve_from_projected_ldp(qp, bud)
        if res is not None:
            return res
    red = reduce_equalities(qp)
    if red.eq_gap > CHECK_TOL:
        return make_result(
            qp, None, "infeasible",
            "the contact forces cannot balance the external wrench at all: it is outside "
            f"the span of the grasp matrix (gap {red.eq_gap:.2e})", 0,
            time.perf_counter() - t0,
        )
    n_in = qp.C.shape[0]
    y = _free_optimum(qp, red)
    if y is not None:  # no inequality binds: the equality optimum is the answer
        return _finish(qp, red, y, "solved", _Run("solved", 0, 0), bud, duals=np.zeros(n_in))
    if red.Z.shape[1] == 0:  # the equalities fix the forces, and they violate a bound
        return make_result(qp, None, "infeasible", _reason(qp), 0, time.perf_counter() - t0)
    mu = WARM_MU
    if warm_start is not None:
        warm = _warm_point(qp, red, warm_start)
    else:
        warm = ldp_start(red)
        if warm is INCONSISTENT:  # an exact LP decides at once, before any ProxQP iteration
            if not feasible_within_cap(qp):
                return make_result(qp, None, "infeasible", _reason(qp), 0, time.perf_counter() - t0)
            warm = None
        mu = LDP_MU
    solver = setup_reduced(red, bud.eps_abs, bud.max_iter, mu=None if warm is None else mu)
    if warm is not None:
        solver.settings.initial_guess = _WARM_START
    return _probe_and_finish(qp, red, solver, bud, warm)


#: The projected start (:func:`_solve_from_projected_ldp`) is used when the Cholesky factor of
#: A Aᵀ has min / max diagonal above this (cond(A) within ~1e3: the projector's round-off is then
#: ~1e-10, which only moves the start); otherwise the QR elimination decides.
PROJECTED_PIVOT_RATIO = 1e-3


@dataclass(frozen=True)
class ProjectedStart:
    """The exact optimum of a QP (equalities kept) and its multipliers, from
    :func:`projected_ldp_start`: x (n,), y (n_eq,) of A x = b, z (k,) of the rows ``rows``
    of C (C, l, u: those rows)."""

    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    C: np.ndarray
    l: np.ndarray
    u: np.ndarray
    rows: np.ndarray | None


def projected_ldp_start(qp: GraspForceQP) -> ProjectedStart | None:
    """The optimum of ``qp`` by one least-distance problem on the full variables, or None when
    it does not apply (H not h·I, A not clearly of full row rank, a two-sided row, inconsistent
    rows, or no row binds at the equality optimum: the elimination path handles those).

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
    h = _multiple_of_identity(H)
    if h is None:
        return None
    rows, C, l, u = _kept_rows(qp)
    if not C.shape[0]:
        return None
    # Rᵀ R = A Aᵀ (dpotrf) and R⁻¹ (dtrtri; not dpotrs/dtrtrs, which went through OpenBLAS threads
    # and stalled here when the cores were busy): W = R⁻ᵀA has orthonormal rows and N = I − WᵀW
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
    N = _eye(n) - W.T @ W
    x0 = W.T @ (Rinv.T @ b)
    g = qp.g
    gnz = bool(g.any())
    shift = C @ x0
    if not gnz and np.maximum.reduce(shift - u) <= CHECK_TOL and np.minimum.reduce(shift - l) >= -CHECK_TOL:
        return None  # the equality optimum satisfies every row: the elimination path returns it as is
    proj = ReducedQP(x0=x0, Z=N, H=_eye(n) if h == 1.0 else _eye(n) * h, g=(N @ g) if gnz else np.zeros(n),
                     C=C @ N, l=l - shift, u=u - shift, eq_gap=0.0, rows=rows, h=h)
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
    return ProjectedStart(x, y, z, C, l, u, rows)


def setup_full(qp: GraspForceQP, start: ProjectedStart, eps_abs: float, max_iter: int):
    """A ProxQP dense solver (PrimalDualLDLT) on the full problem with its equalities, its
    inequality rows those of ``start``, set to start at ``start`` with μ = ``LDP_MU``."""
    n, d, k = qp.n, qp.A.shape[0], start.C.shape[0]
    solver = _DENSE_QP(n, d, k, False, _DENSE, DENSE_BACKEND)
    configure(solver.settings, eps_abs, max_iter)
    solver.settings.initial_guess = _WARM_START
    solver.init(qp.H, qp.g, qp.A, qp.b, start.C, start.l, start.u, compute_preconditioner=False,
                mu_eq=LDP_MU, mu_in=LDP_MU)
    return solver


def _solve_from_projected_ldp(qp: GraspForceQP, bud: _Budget) -> GraspForceResult | None:
    """A cold dense solve on the full problem (equalities kept), started at its exact optimum
    (:func:`projected_ldp_start`); None when that does not apply or ProxQP does not certify
    the point within ``PROBE_ITER`` iterations (the elimination path then solves from
    scratch, so the answer never depends on this path). ProxQP's own convergence test
    (primal and dual residuals and the duality gap, to ``eps_abs``) decides the answer; from
    this start it usually passes at once (0 iterations).
    """
    start = projected_ldp_start(qp)
    if start is None:
        return None
    solver = setup_full(qp, start, bud.eps_abs, min(PROBE_ITER, bud.max_iter))
    solver.solve(start.x, start.y, start.z)
    r = solver.results
    info = r.info
    if _STATUS.get(info.status) != "solved":
        return None
    rows = start.rows
    if rows is None:
        duals = np.array(r.z)
    else:
        duals = np.zeros(qp.C.shape[0])
        if _leading(rows):
            duals[:len(rows)] = r.z
        else:
            duals[rows] = r.z
    res = make_result(qp, np.array(r.x), "solved", "", int(info.iter), time.perf_counter() - bud.t0,
                      duals=duals)
    return res if res.status == "solved" else None


#: Returned by :func:`ldp_start` when the inequalities are inconsistent.
INCONSISTENT = object()
#: Starting penalty μ of a solve started from the LDP point (the optimum up to round-off):
#: from there ProxQP certifies it in 2-5 iterations (1e-3: 8; ProxQP's default 1e-1: ~9).
LDP_MU = 1e-5


def ldp_start(red: ReducedQP):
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
    H, C, l, u = red.H, red.C, red.l, red.u
    n, m = H.shape[0], C.shape[0]
    if n == 0 or m == 0:
        return None
    h = red.h
    if h is None:  # not known from the reduction: check
        h = H[0, 0]
        if not h > 0.0 or np.maximum.reduce(np.abs(H - h * np.eye(n)), axis=None) > 1e-12 * h:
            return None
    gz = not red.g.any()  # y_c = −g / h = 0
    if np.maximum.reduce(l) == -np.inf:  # every row one-sided above (friction and normal rows)
        sign = -1.0  # G v >= h: −C v >= −(u − C y_c)
        if gz:
            yc, rhs = None, -u
        else:
            yc = red.g * (-1.0 / h)
            rhs = C @ yc
            rhs -= u
    else:
        upper = u < np.inf
        lower = l > -np.inf
        if (upper & lower).any():  # torque rows (two-sided): left to ProxQP alone
            return None
        yc = red.g * (-1.0 / h)
        Cy = C @ yc
        sign = np.where(upper, -1.0, 1.0)  # G v >= h: −C v >= −(u − C y_c) above, C v >= l − C y_c below
        rhs = np.where(upper, Cy - u, l - Cy)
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
    lam, _ = _nnls(E, e, 50 * m)
    if lam is None:  # pragma: no cover - Lawson–Hanson did not terminate
        return None
    r = E @ lam
    rn = float(r[n]) - 1.0
    # r = E λ − e carries round-off ~ eps ‖λ‖₁ (E's entries are O(1)): inconsistent rows leave
    # |r[n]| at that level (<= 6e-16 ‖λ‖₁ on 879 infeasible problems), consistent ones far above
    # (>= 3e-6 ‖λ‖₁ on 801); an absolute 1e-9 misread λ ~ 1e7 (a "normal" objective's far centre)
    if not abs(rn) > 1e-9 * max(1.0, float(np.add.reduce(lam))):
        return INCONSISTENT
    y = r[:n] * (-s / rn)
    if yc is not None:
        y += yc
    lam *= sign * (h * s / rn)
    return y, lam


def _probe_and_finish(qp: GraspForceQP, red: ReducedQP | None, solver, bud: _Budget,
                      start=None) -> GraspForceResult:
    """Run the first attempt with the LP probe of the module docs, then finish."""
    n_in = qp.C.shape[0]
    run = _run(solver, min(PROBE_ITER, bud.max_iter), bud.deadline, start)
    known = None
    if run.status != "solved" and run.outer < bud.max_iter:
        known = feasible_within_cap(qp)
        if not known:
            return make_result(qp, None, "infeasible", _reason(qp), run.inner,
                               time.perf_counter() - bud.t0)
        more = _run(solver, bud.max_iter - run.outer, bud.deadline, continued=True)
        run = _Run(more.status, run.inner + more.inner, run.outer + more.outer)
    y, z = np.array(solver.results.x), np.array(solver.results.z)
    retry = _retry(qp, red, run, bud) if red is not None else _retry_sparse(qp, run, bud)
    duals = z if red is None else red.full_duals(z, n_in)
    return _finish(qp, red, y, run.status, run, bud, retry, duals=duals, feasible=known)


def _free_optimum(qp: GraspForceQP, red: ReducedQP) -> np.ndarray | None:
    """The minimiser y of the reduced objective alone when it satisfies every inequality
    (to ``CHECK_TOL``), else None. Tried for the ``"l2"`` objective, whose free optimum
    is x0 itself, the minimum-norm equilibrium (then g = Zᵀx0 = 0 and y = 0), and
    whenever nothing is left to optimise."""
    g = red.g
    if red.Z.shape[1] and not (qp.objective == "l2" and (not g.any() or np.maximum.reduce(np.abs(g)) < 1e-12)):
        return None
    if not red.u.size or (np.minimum.reduce(red.u) >= -CHECK_TOL
                          and np.maximum.reduce(red.l) <= CHECK_TOL):  # C y = 0 at y = 0
        return np.zeros(red.Z.shape[1])
    return None


def _retry(qp, red, first: _Run, bud: _Budget):
    """The second attempt after a failed solve of a feasible QP: preconditioned,
    10x the iterations, larger starting penalties, from scratch."""
    def retry() -> GraspForceResult:
        again = setup_reduced(red, bud.eps_abs, bud.max_iter, precondition=True, mu=1e-2)
        run = _run(again, RETRY_FACTOR * bud.max_iter, bud.deadline)
        both = _Run(run.status, first.inner + run.inner, first.outer + run.outer)
        return _finish(qp, red, again.results.x, run.status, both, bud,
                       duals=red.full_duals(again.results.z, qp.C.shape[0]), feasible=True)
    return retry


def _stopped_reason(run: _Run, bud: _Budget, elapsed: float) -> str:
    which = "time" if elapsed >= bud.time_limit else "iteration"
    return (f"ProxQP stopped at its {which} budget ({run.outer} iterations, {run.inner} inner "
            f"steps, {elapsed:.2f} s; budget {bud.max_iter} + {RETRY_FACTOR * bud.max_iter} "
            f"iterations, {bud.time_limit:g} s) before reaching its tolerance {bud.eps_abs:.1e}")


#: A row of C y within this of its bound (relative to 1 + |bound|) is active when polishing.
POLISH_ACTIVE_TOL = 1e-9


def polish(red: ReducedQP, y: np.ndarray) -> np.ndarray:
    """The optimum of ``red`` on the active set of ProxQP's answer ``y``, by one KKT solve.

    ProxSuite's SIMD builds sum in an order that depends on where their internal
    buffers land in memory, so one problem solved twice (two runs, two processes)
    gave answers ~1e-16 apart, which the force QP amplified to ~1e-12 N and the
    rounded metrics of a seed then differed from run to run. The optimum is
    unique (strictly convex objective); on the rows active at ``y`` (within
    :data:`POLISH_ACTIVE_TOL`) it solves
    [[H, C_Aᵀ], [C_A, 0]] [y; λ] = [−g; bounds_A] (LAPACK LU, or least squares when
    the active rows are dependent), a
    function of the problem and the active set only, so it repeats bit for bit.
    ``y`` itself is returned when the polished point is not feasible (to
    :data:`CHECK_TOL`) or not at least as good.
    """
    y = np.asarray(y, dtype=float)
    if y.size == 0 or not np.all(np.isfinite(y)):
        return y
    H, g, C, lo, up = red.H, red.g, red.C, red.l, red.u
    Cy = C @ y
    with np.errstate(invalid="ignore"):
        at_lo = np.isfinite(lo) & (Cy - lo <= POLISH_ACTIVE_TOL * (1.0 + np.abs(lo)))
        at_up = np.isfinite(up) & (up - Cy <= POLISH_ACTIVE_TOL * (1.0 + np.abs(up)))
    rows = np.flatnonzero(at_lo | at_up)
    target = np.where(at_up, up, lo)[rows]
    k, a = H.shape[0], rows.size
    K = np.zeros((k + a, k + a))
    K[:k, :k] = H
    K[k:, :k] = C[rows]
    K[:k, k:] = C[rows].T
    rhs = np.r_[-g, target]
    try:  # LU when the active rows are independent, else least squares (QR with pivoting)
        sol = lapack_solve(K, rhs) if a <= k else None
    except np.linalg.LinAlgError:
        sol = None
    if sol is None or not np.all(np.isfinite(sol)):
        sol = scipy_lstsq(K, rhs, lapack_driver="gelsy", check_finite=False)[0]
    yp = sol[:k]
    Cyp = C @ yp
    feasible = np.all(np.isfinite(yp)) and np.all(Cyp >= lo - CHECK_TOL) and np.all(Cyp <= up + CHECK_TOL)

    def objective(v):
        return 0.5 * v @ (H @ v) + g @ v

    if feasible and objective(yp) <= objective(y) + 1e-9 * (1.0 + abs(objective(y))):
        return yp
    return y


def _finish(qp, red, y, status, run: _Run, bud: _Budget, retry=None, duals=None,
            feasible: bool | None = None) -> GraspForceResult:
    """Turn ProxQP's answer into a result; confirm infeasibility before reporting it
    (``feasible``: already known from the LP)."""
    if status == "solved" and bud.repeatable and red is not None:
        y = polish(red, y)
    x = y if red is None else red.x0 + red.Z @ y  # red is None on the sparse path
    if status == "solved":
        return make_result(qp, x, status, "", run.inner, time.perf_counter() - bud.t0, duals=duals)
    if not feasible and not feasible_within_cap(qp):
        return make_result(qp, None, "infeasible", _reason(qp), run.inner, time.perf_counter() - bud.t0)
    if retry is not None and time.perf_counter() < bud.deadline:  # feasible after all
        return retry()
    elapsed = time.perf_counter() - bud.t0
    reason = _stopped_reason(run, bud, elapsed) if status == "max_iter" else \
        f"ProxQP stopped with status {status}"
    return make_result(qp, x, status if status != "not_run" else "max_iter", reason, run.inner,
                       elapsed, duals=duals)


def feasible_within_cap(qp: GraspForceQP, cap: float = MAX_FORCE) -> bool:
    """Exact check (HiGHS LP) that some x with |x_i| <= ``cap`` satisfies A x = b and
    l <= C x <= u."""
    from scipy.optimize import linprog

    fu, fl = np.isfinite(qp.u), np.isfinite(qp.l)
    A_ub = np.vstack([qp.C[fu], -qp.C[fl]])
    b_ub = np.r_[qp.u[fu], -qp.l[fl]]
    r = linprog(np.zeros(qp.n), A_ub=A_ub if len(A_ub) else None, b_ub=b_ub if len(b_ub) else None,
                A_eq=qp.A if qp.A.size else None, b_eq=qp.b if qp.b.size else None,
                bounds=[(-cap, cap)] * qp.n, method="highs")
    return r.status == 0


def _solve_sparse(qp: GraspForceQP, bud: _Budget) -> GraspForceResult:
    """ProxQP sparse on the full problem, for grasps too large for the dense reduction."""
    return _probe_and_finish(qp, None, _setup_sparse(qp, bud.eps_abs, bud.max_iter), bud)


def _retry_sparse(qp: GraspForceQP, first: _Run, bud: _Budget):
    def retry() -> GraspForceResult:
        again = _setup_sparse(qp, bud.eps_abs, bud.max_iter, precondition=True, mu=1e-2)
        r2 = _run(again, RETRY_FACTOR * bud.max_iter, bud.deadline)
        both = _Run(r2.status, first.inner + r2.inner, first.outer + r2.outer)
        return _finish(qp, None, np.array(again.results.x), r2.status, both, bud,
                       duals=np.array(again.results.z), feasible=True)
    return retry


class GraspForceSolver:
    """Solve a sequence of grasp-force QPs keeping one ProxQP object between calls.

    When a QP has the same reduced shape as the previous one (e.g. the same grasp
    under another load), the solver object is ``update()``d in place instead of being
    set up again; it starts from the least-distance optimum like
    :func:`solve_grasp_force_qp` (or, for QPs that have none, from its previous answer,
    ProxQP's ``WARM_START_WITH_PREVIOUS_RESULT``); after a failed solve it starts
    afresh. Each result checks itself like :func:`solve_grasp_force_qp`'s. Not
    thread-safe: use one per thread. Problems beyond the dense size go to
    :func:`solve_grasp_force_qp`.
    """

    def __init__(self, *, eps_abs: float = EPS_ABS, max_iter: int = 1000,
                 time_limit: float = TIME_LIMIT) -> None:
        self.eps_abs = positive_number("eps_abs", eps_abs)
        self.max_iter = int(number_in_range("max_iter", max_iter, 1, 10**7))
        self.time_limit = positive_number("time_limit", time_limit, "s")
        self._solver = None
        self._shape: tuple[int, int] | None = None

    def solve(self, qp: GraspForceQP) -> GraspForceResult:
        """Solve ``qp``; never raises for an infeasible problem (see the status)."""
        t0 = time.perf_counter()
        kw = dict(eps_abs=self.eps_abs, max_iter=self.max_iter, time_limit=self.time_limit)
        if qp.n > DENSE_MAX_VARS:
            self._solver = None
            return solve_grasp_force_qp(qp, **kw)
        red = reduce_equalities(qp)
        if red.eq_gap > CHECK_TOL or red.Z.shape[1] == 0:
            self._solver = None
            return solve_grasp_force_qp(qp, **kw)
        bud = _budget(qp, self.eps_abs, self.max_iter, self.time_limit, t0)
        shape = (red.H.shape[0], red.C.shape[0])
        start = ldp_start(red)
        if start is INCONSISTENT or _free_optimum(qp, red) is not None:
            self._solver = None  # decided without ProxQP's iterations
            return solve_grasp_force_qp(qp, **kw)
        s = self._solver
        if s is None or shape != self._shape:
            s = setup_reduced(red, bud.eps_abs, bud.max_iter, mu=None if start is None else LDP_MU)
        else:
            s.settings.eps_abs = bud.eps_abs
            s.settings.eps_duality_gap_abs = 1e1 * bud.eps_abs
            s.update(H=red.H, g=red.g, C=red.C, l=red.l, u=red.u, update_preconditioner=False,
                     mu_in=None if start is None else LDP_MU)
        if start is not None:  # the least-distance optimum, as in solve_grasp_force_qp
            s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START
            s.solve(start[0], None, start[1])
        else:
            s.solve()
            # only after a first solve: WARM_START_WITH_PREVIOUS_RESULT before any result
            # segfaults proxsuite 0.8.0
            s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        r = s.results
        run = _Run(_STATUS.get(r.info.status, "not_run"), int(r.info.iter), int(r.info.iter_ext))
        res = _finish(qp, red, r.x, run.status, run, bud, _retry(qp, red, run, bud),
                      duals=red.full_duals(r.z, qp.C.shape[0]))
        kept = res.solved and run.inner == res.iterations
        self._solver, self._shape = (s, shape) if kept else (None, None)
        return res


def batch_solvers(reds: Sequence[ReducedQP], eps_abs: float = EPS_ABS, max_iter: int = 1000):
    """A ``proxsuite.proxqp.dense.VectorQP`` of initialised solvers, one per reduced QP.

    A VectorQP, not a BatchQP: ``BatchQP.init_qp_in_place`` takes no backend and
    gets PrimalLDLT (~1.5x slower here), and QPs added by ``BatchQP.insert`` were
    left unsolved by ``solve_in_parallel`` (proxsuite 0.8.0). The VectorQP copies
    each solver when it is filled (~80 µs each here).
    """
    return proxsuite.proxqp.dense.VectorQP([setup_reduced(r, eps_abs, max_iter) for r in reds])


def solve_batch(qps: Sequence[GraspForceQP], num_threads: int = 1, *,
                eps_abs: float = EPS_ABS, max_iter: int = 1000,
                time_limit: float = TIME_LIMIT) -> list[GraspForceResult]:
    """Solve many QPs at once with ``proxsuite.proxqp.dense.solve_in_parallel``.

    Each solver starts at its least-distance point as in :func:`solve_grasp_force_qp`
    (written into its results, since ``solve_in_parallel`` passes no start). Each result equals :func:`solve_grasp_force_qp` on the same QP (same settings;
    a failed solve is retried the same way, and ``time_limit`` applies to each retry);
    ``solve_time`` is the wall time from the start of the batch to that result.
    """
    eps_abs = positive_number("eps_abs", eps_abs)
    num_threads = int(number_in_range("num_threads", num_threads, 1, 1024))
    max_iter = int(number_in_range("max_iter", max_iter, 1, 10**7))
    time_limit = positive_number("time_limit", time_limit, "s")
    kw = dict(eps_abs=eps_abs, max_iter=max_iter, time_limit=time_limit)
    t0 = time.perf_counter()
    buds, reds, live, starts = [], [], [], []
    for i, qp in enumerate(qps):
        bud = _budget(qp, eps_abs, max_iter, time_limit, t0)
        buds.append(bud)
        if qp.n > DENSE_MAX_VARS:
            reds.append(None)
            continue
        red = reduce_equalities(qp)
        reds.append(red)
        if red.eq_gap <= CHECK_TOL and red.Z.shape[1] and _free_optimum(qp, red) is None:
            start = ldp_start(red)
            if start is not INCONSISTENT:  # (inconsistent rows: the single path's LP decides)
                live.append(i)
                starts.append(start)
    solvers = []
    for i, start in zip(live, starts):
        s = setup_reduced(reds[i], buds[i].eps_abs, max_iter, mu=None if start is None else LDP_MU)
        if start is not None:  # solve_in_parallel takes no start: it goes in the results
            s.results.x[:] = start[0]
            s.results.z[:] = start[1]
            s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START
        solvers.append(s)
    vec = proxsuite.proxqp.dense.VectorQP(solvers)
    if live:
        proxsuite.proxqp.dense.solve_in_parallel(num_threads=num_threads, qps=vec)
    slot = {i: j for j, i in enumerate(live)}
    out = []
    for i, (qp, red) in enumerate(zip(qps, reds)):
        if i not in slot:  # nothing for ProxQP to do here: the single-problem path decides
            out.append(solve_grasp_force_qp(qp, **kw))
            continue
        res = vec[slot[i]].results
        run = _Run(_STATUS.get(res.info.status, "not_run"), int(res.info.iter), int(res.info.iter_ext))
        bud = _Budget(buds[i].eps_abs, max_iter, time_limit, time.perf_counter())
        r = _finish(qp, red, res.x, run.status, run, bud, _retry(qp, red, run, bud),
                    duals=red.full_duals(res.z, qp.C.shape[0]))
        out.append(_with_time(r, time.perf_counter() - t0))
    return out


def _with_time(r: GraspForceResult, t: float) -> GraspForceResult:
    from dataclasses import replace

    return replace(r, solve_time=t)

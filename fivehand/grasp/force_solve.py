"""Solve the grasp-force QP of :mod:`.force_qp` with ProxSuite (ProxQP dense).

The equalities A x = b are eliminated before the solve (x = x0 + Z y, with Z
an orthonormal null-space basis of A from one SVD), which leaves a small
inequality-only QP in y; that is both faster and better conditioned for ProxQP
on these tiny problems. If b is not in the range of A (e.g. an external torque
about the line through collinear contacts), the problem is infeasible before
any solve. The result reports forces, normal forces, residuals and the solver
statistics, and can re-check itself against the QP it came from.

Statuses: ``"solved"``, ``"infeasible"`` (with a reason), ``"max_iter"``,
``"inaccurate"`` (the solver said solved but the re-check failed).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import proxsuite

from ..validation import positive_number
from .force_qp import GraspForceQP

#: Default absolute tolerance handed to ProxQP.
EPS_ABS = 1e-10
#: Tolerance of :meth:`GraspForceResult.check` on residuals and violations.
CHECK_TOL = 1e-8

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
        H, g, C, l, u: the reduced QP in y.
        eq_gap: ‖A x0 − b‖_∞; > 0 means the equalities cannot hold.
    """

    x0: np.ndarray
    Z: np.ndarray
    H: np.ndarray
    g: np.ndarray
    C: np.ndarray
    l: np.ndarray
    u: np.ndarray
    eq_gap: float


def reduce_equalities(qp: GraspForceQP) -> ReducedQP:
    """Eliminate the equalities of ``qp`` with one SVD of A."""
    A, b = qp.A, qp.b
    U, s, Vt = np.linalg.svd(A)
    r = int(np.sum(s > 1e-10 * max(1.0, s[0]))) if s.size else 0
    x0 = Vt[:r].T @ ((U[:, :r].T @ b) / s[:r])
    Z = Vt[r:].T
    eq_gap = float(np.max(np.abs(A @ x0 - b))) if b.size else 0.0
    Hx0 = qp.H @ x0
    shift = qp.C @ x0
    return ReducedQP(
        x0=x0, Z=Z, H=Z.T @ qp.H @ Z, g=Z.T @ (Hx0 + qp.g), C=qp.C @ Z,
        l=qp.l - shift, u=qp.u - shift, eq_gap=eq_gap,
    )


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


def make_result(qp: GraspForceQP, x, status: str, reason: str, iterations: int,
                solve_time: float, tol: float = CHECK_TOL) -> GraspForceResult:
    """Assemble a :class:`GraspForceResult` from a candidate ``x`` (or None)."""
    m, d = len(qp.contacts), qp.contacts[0].dim
    if x is None:
        nan = np.full(qp.n, np.nan)
        return GraspForceResult(status, reason, nan, np.full((m, d), np.nan), np.full(m, np.nan),
                                np.full(m, np.nan), float("nan"), float("nan"), float("nan"),
                                float("nan"), iterations, solve_time, qp)
    x = np.asarray(x, dtype=float)
    forces = np.array([x[sl][:d] for sl in qp.slices])
    torsion = np.array([x[sl][d] if sl.stop - sl.start > d else 0.0 for sl in qp.slices])
    normal = qp.normals @ x
    res = GraspForceResult(
        status, reason, x, forces, torsion, normal, float(normal.sum()),
        qp.equilibrium_residual(x), qp.cone_margin(x), qp.objective_value(x),
        iterations, solve_time, qp,
    )
    if status == "solved" and not res.check(tol):
        worst = max(qp.equality_residual(x), qp.inequality_violation(x))
        return GraspForceResult(
            "inaccurate", f"solver reported success but a constraint is off by {worst:.2e}",
            *[getattr(res, f) for f in ("x", "forces", "torsion", "normal_forces",
                                        "total_normal_force", "equilibrium_residual",
                                        "cone_margin", "objective", "iterations",
                                        "solve_time", "qp")],
        )
    return res


INFEASIBLE_REASON = (
    "no contact forces inside the friction pyramids and normal-force"
    "{torque} bounds balance the external wrench"
)


def _reason(qp: GraspForceQP) -> str:
    has_tau = qp.blocks["torque"].stop > qp.blocks["torque"].start
    return INFEASIBLE_REASON.format(torque=" and joint-torque" if has_tau else "")


def setup_reduced(red: ReducedQP, eps_abs: float, max_iter: int):
    """A ProxQP dense solver object initialised on a reduced QP."""
    n, n_in = red.H.shape[0], red.C.shape[0]
    solver = proxsuite.proxqp.dense.QP(n, 0, n_in)
    configure(solver.settings, eps_abs, max_iter)
    solver.init(red.H, red.g, None, None, red.C, red.l, red.u)
    return solver


def configure(settings, eps_abs: float = EPS_ABS, max_iter: int = 1000) -> None:
    """The ProxQP settings used throughout: tight absolute, no relative tolerance."""
    settings.eps_abs = eps_abs
    settings.eps_rel = 0.0
    settings.max_iter = max_iter
    # ProxQP's default infeasibility test (1e-4) fires falsely on the nearly-linear
    # "normal" objective; infeasibility is confirmed by an exact LP instead.
    settings.eps_primal_inf = 1e-12
    settings.eps_dual_inf = 1e-12
    # A small dual residual alone can leave the objective 1e-5 off on these problems;
    # also require the duality gap to close.
    settings.check_duality_gap = True
    settings.eps_duality_gap_abs = 1e-9
    settings.eps_duality_gap_rel = 0.0
    settings.verbose = False


def solve_grasp_force_qp(qp: GraspForceQP, *, eps_abs: float = EPS_ABS,
                         max_iter: int = 1000) -> GraspForceResult:
    """Solve ``qp`` with ProxQP after eliminating its equalities.

    Never raises for an infeasible problem: the result's status says so.
    """
    eps_abs = positive_number("eps_abs", eps_abs)
    t0 = time.perf_counter()
    red = reduce_equalities(qp)
    if red.eq_gap > CHECK_TOL:
        return make_result(
            qp, None, "infeasible",
            "the contact forces cannot balance the external wrench at all: it is outside "
            f"the span of the grasp matrix (gap {red.eq_gap:.2e})", 0,
            time.perf_counter() - t0,
        )
    if red.Z.shape[1] == 0:
        return _finish(qp, red, np.zeros(0), "solved", 0, t0)
    solver = setup_reduced(red, eps_abs, max_iter)
    solver.solve()
    status = _STATUS.get(solver.results.info.status, "not_run")

    def retry() -> GraspForceResult:
        again = setup_reduced(red, eps_abs, 50 * max_iter)
        again.settings.default_mu_eq = again.settings.default_mu_in = 1e-2
        again.init(red.H, red.g, None, None, red.C, red.l, red.u)
        again.solve()
        st2 = _STATUS.get(again.results.info.status, "not_run")
        return _finish(qp, red, again.results.x, st2,
                       int(solver.results.info.iter + again.results.info.iter), t0)

    return _finish(qp, red, solver.results.x, status, int(solver.results.info.iter), t0, retry)


def lp_feasible(red: ReducedQP) -> bool:
    """Exact check (HiGHS LP) that some y satisfies l <= C y <= u."""
    from scipy.optimize import linprog

    n = red.C.shape[1]
    fu, fl = np.isfinite(red.u), np.isfinite(red.l)
    A_ub = np.vstack([red.C[fu], -red.C[fl]])
    b_ub = np.r_[red.u[fu], -red.l[fl]]
    r = linprog(np.zeros(n), A_ub=A_ub, b_ub=b_ub, bounds=[(None, None)] * n, method="highs")
    return r.status == 0


def _finish(qp, red, y, status, iters, t0, retry=None) -> GraspForceResult:
    """Turn ProxQP's answer into a result; confirm infeasibility before reporting it."""
    x = red.x0 + red.Z @ y
    if status == "solved":
        return make_result(qp, x, status, "", iters, time.perf_counter() - t0)
    if not lp_feasible(red):
        return make_result(qp, None, "infeasible", _reason(qp), iters, time.perf_counter() - t0)
    if retry is not None:  # feasible after all: solve again, longer and from scratch
        return retry()
    elapsed = time.perf_counter() - t0
    return make_result(qp, x, status, f"ProxQP stopped with status {status}", iters, elapsed)


def solve_batch(qps: Sequence[GraspForceQP], num_threads: int = 1, *,
                eps_abs: float = EPS_ABS, max_iter: int = 1000) -> list[GraspForceResult]:
    """Solve many QPs with ``proxsuite.proxqp.dense.BatchQP`` and ``solve_in_parallel``."""
    t0 = time.perf_counter()
    reds = [reduce_equalities(qp) for qp in qps]
    batch = proxsuite.proxqp.dense.BatchQP()
    for red in reds:
        solver = batch.init_qp_in_place(red.H.shape[0], 0, red.C.shape[0])
        configure(solver.settings, eps_abs, max_iter)
        solver.init(red.H, red.g, None, None, red.C, red.l, red.u)
    proxsuite.proxqp.dense.solve_in_parallel(batch, num_threads=int(num_threads))
    out = []
    for i, (qp, red) in enumerate(zip(qps, reds)):
        res = batch.get(i).results
        out.append(_finish(qp, red, res.x, _STATUS.get(res.info.status, "not_run"),
                           int(res.info.iter), t0))
    return out

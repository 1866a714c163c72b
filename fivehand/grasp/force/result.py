"""The answer of a grasp-force solve: :class:`GraspForceResult`, assembled by :func:`make_result`.

Statuses: ``"solved"``, ``"infeasible"`` (with a reason), ``"max_iter"`` (stopped at a budget,
:mod:`.proxqp`), ``"inaccurate"`` (the solver said solved but the re-check failed). A result
reports forces, normal forces, residuals and the solver statistics, and can re-check itself
against the QP it came from (:meth:`GraspForceResult.check`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .problem import MAX_FORCE, GraspForceQP, uniform_slices

#: Tolerance of :meth:`GraspForceResult.check` on residuals and violations.
CHECK_TOL = 1e-8


@dataclass(frozen=True)
class GraspForceResult:
    """Contact forces found for a :class:`~fivehand.grasp.force.problem.GraspForceQP`.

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
        return self.qp.equality_residual(self.x) <= tol and self.qp.inequality_violation(self.x) <= tol


def _split(qp: GraspForceQP, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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


def make_result(
    qp: GraspForceQP,
    x: np.ndarray | None,
    status: str,
    reason: str,
    iterations: int,
    solve_time: float,
    tol: float = CHECK_TOL,
    duals: np.ndarray | None = None,
) -> GraspForceResult:
    """Assemble a :class:`GraspForceResult` from a candidate ``x`` (or None).

    One product each with A, G, C and N gives every reported residual and the
    self-check (the same values as the :class:`GraspForceQP` methods).
    """
    if x is None:
        m, d = len(qp.contacts), qp.contacts[0].dim
        nan = np.full(qp.n, np.nan)
        return GraspForceResult(
            status,
            reason,
            nan,
            np.full((m, d), np.nan),
            np.full(m, np.nan),
            np.full(m, np.nan),
            float("nan"),
            float("nan"),
            float("nan"),
            float("nan"),
            iterations,
            solve_time,
            qp,
            duals,
        )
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
    return GraspForceResult(
        status,
        reason,
        x,
        forces,
        torsion,
        normal,
        float(np.add.reduce(normal)),
        equilibrium,
        margin,
        objective,
        iterations,
        solve_time,
        qp,
        duals,
    )


INFEASIBLE_REASON = (
    "no contact forces within ±{cap:g} N inside the friction pyramids and normal-force"
    "{torque} bounds balance the external wrench"
)


def infeasible_reason(qp: GraspForceQP) -> str:
    """The reason of an ``"infeasible"`` status: no force within the cap balances the load."""
    has_tau = qp.blocks["torque"].stop > qp.blocks["torque"].start
    return INFEASIBLE_REASON.format(cap=MAX_FORCE, torque=" and joint-torque" if has_tau else "")


def with_time(r: GraspForceResult, t: float) -> GraspForceResult:
    """``r`` with its ``solve_time`` set to ``t`` [s]."""
    return replace(r, solve_time=t)

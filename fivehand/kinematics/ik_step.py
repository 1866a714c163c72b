"""One step of damped differential IK, as an inspectable box-constrained QP.

For stacked position errors e = x* - x(q) (3k,) [m] of k target points,
stacked point Jacobian J (3k, 25) [m/rad] and per-row weights w (3k,), the
step dq (25,) [rad] solves

    min  1/2 (J dq - e)^T W (J dq - e) + 1/2 dq^T diag(lam) dq
    s.t. max(lower - q, -max_step) <= dq <= min(upper - q, max_step)

i.e. ``H = J^T W J + diag(lam)``, ``g = -J^T W e``. The damping follows
Sugihara (2011), ``lam = damping * E + lam_min`` with E = 1/2 e^T W e [m^2],
applied per joint: ``lam_j`` sums E_i over the targets i that joint j moves,
so steps are Gauss-Newton near a solution and cautious far from one, and a
target out of reach does not slow the fingers it does not share joints with.
:func:`build_ik_step` builds the QP; :func:`solve_ik_step` solves it with
ProxSuite's dense ProxQP and checks the solver status.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from proxsuite import proxqp

from .._util.errors import FivehandError

#: Floor of the damping [m^2/rad^2], keeps H positive definite at singular poses.
LAMBDA_MIN = 1e-10


class IKSolverError(FivehandError):
    """The IK step QP could not be solved (carries the ProxQP status)."""


@dataclass(frozen=True, eq=False)
class IKStepQP:
    """The QP of one IK step: ``min 1/2 dq^T H dq + g^T dq`` s.t. ``lower <= dq <= upper``.

    Attributes:
        H: shape (n, n), symmetric positive definite.
        g: shape (n,).
        lower, upper: shape (n,) [rad], the step box (joint limits and trust region).
        damping: shape (n,), the per-joint lam used [m^2/rad^2].
    """

    H: np.ndarray
    g: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    damping: np.ndarray

    def objective(self, dq: np.ndarray) -> float:
        """QP objective at ``dq``."""
        return float(0.5 * dq @ self.H @ dq + self.g @ dq)

    def kkt_residual(self, dq: np.ndarray) -> float:
        """Projected-gradient residual: 0 exactly at the box-QP optimum (inf-norm)."""
        grad = self.H @ dq + self.g
        projected = np.clip(dq - grad, self.lower, self.upper) - dq
        return float(np.max(np.abs(projected)))


def build_ik_step(
    J: np.ndarray,
    e: np.ndarray,
    w: np.ndarray,
    q: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    damping: float = 1.0,
    max_step: float = 0.3,
) -> IKStepQP:
    """Assemble :class:`IKStepQP` (see the module docstring for the formulas)."""
    JW = J.T * w
    k = len(e) // 3
    energy = 0.5 * (w * e * e).reshape(k, 3).sum(axis=1)  # (k,) [m^2]
    moves = np.abs(J).reshape(k, 3, -1).max(axis=1) > 0.0  # (k, n): target i moved by joint j
    lam = damping * (energy @ moves) + LAMBDA_MIN
    H = JW @ J + np.diag(lam)
    g = -JW @ e
    lo = np.maximum(lower - q, -max_step)
    hi = np.minimum(upper - q, max_step)
    hi = np.maximum(hi, lo)  # q exactly on a limit: an empty box would be infeasible
    return IKStepQP(H, g, lo, hi, lam)


def solve_ik_step(qp: IKStepQP, eps: float = 1e-12) -> np.ndarray:
    """Solve ``qp`` with ProxQP (dense, box constraints); the step dq (n,) [rad]."""
    n = len(qp.g)
    solver = proxqp.dense.QP(n, 0, 0, True)
    solver.settings.eps_abs = eps
    solver.settings.eps_rel = 0.0
    solver.settings.verbose = False
    solver.init(qp.H, qp.g, None, None, None, None, None, qp.lower, qp.upper)
    solver.solve()
    status = solver.results.info.status
    if status != proxqp.QPSolverOutput.PROXQP_SOLVED:
        raise IKSolverError(f"ProxQP did not solve the IK step: {status}")
    return np.clip(solver.results.x, qp.lower, qp.upper)

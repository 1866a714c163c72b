"""ProxQP set-up and the budget of one solve.

ProxQP dense runs with the PrimalDualLDLT backend (``Automatic`` picks PrimalLDLT for these
shapes, which is slower) and without Ruiz equilibration on the first attempt (these problems
are already well scaled); ProxQP sparse takes the full problem when it is too large for the
dense reduction.

Budget (every solve is bounded): a first attempt of at most ``max_iter`` (default 1000) ProxQP
iterations, each with at most ``MAX_INNER`` inner Newton steps. If it has not converged after
``PROBE_ITER`` iterations, an exact LP (HiGHS, :func:`feasible_within_cap`) decides whether any
force vector with every coordinate within ±``MAX_FORCE`` satisfies the constraints: if none
does, the status is ``"infeasible"`` at once; otherwise the attempt continues, and if it fails,
one preconditioned retry of at most ``RETRY_FACTOR`` × ``max_iter`` iterations follows. The
whole solve also stops at ``time_limit`` seconds (default ``TIME_LIMIT``), checked every
``CHUNK`` iterations. A solve stopped by either budget has status ``"max_iter"`` and a reason
saying which budget and how much was used.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import proxsuite

from ..._util.validation import number_in_range, positive_number
from .problem import MAX_FORCE, GraspForceQP
from .reduce import ReducedQP
from .starts import LDP_MU, ProjectedStart

#: Default absolute tolerance handed to ProxQP.
EPS_ABS = 1e-10


#: ProxQP iterations per call; the time budget is checked between calls.
CHUNK = 200


#: Inner (semismooth Newton) steps per ProxQP iteration (ProxQP's default, 1500, lets a
#: hostile problem run for minutes).
MAX_INNER = 100


#: Default wall-clock budget of one solve [s].
TIME_LIMIT = 10.0


#: ``eps_abs`` is absolute for problems asking for forces up to this [N] and relative
#: beyond (double precision resolves 1e-10 N next to 1e3 N, not next to 1e6 N).
ABSOLUTE_UP_TO = 1e3


#: The retry gets this many times ``max_iter``.
RETRY_FACTOR = 10


#: Iterations after which an unsolved problem is checked by the LP first: feasible problems
#: need far fewer, while ProxQP (with its infeasibility test off, see :func:`configure`)
#: would spend all ``max_iter`` on an infeasible one.
PROBE_ITER = 50


#: Dense factorisation used for every solve (see the module docstring).
DENSE_BACKEND = proxsuite.proxqp.dense.DenseBackend.PrimalDualLDLT


# looked up once: proxsuite's module attributes go through a Python __getattr__
_DENSE_QP, _DENSE = proxsuite.proxqp.dense.QP, proxsuite.proxqp.dense.Dense


WARM_START = proxsuite.proxqp.InitialGuess.WARM_START


STATUS = {
    proxsuite.proxqp.PROXQP_SOLVED: "solved",
    proxsuite.proxqp.PROXQP_PRIMAL_INFEASIBLE: "infeasible",
    proxsuite.proxqp.PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE: "infeasible",
    proxsuite.proxqp.PROXQP_DUAL_INFEASIBLE: "unbounded",
    proxsuite.proxqp.PROXQP_MAX_ITER_REACHED: "max_iter",
    proxsuite.proxqp.PROXQP_NOT_RUN: "not_run",
}


def configure(settings: proxsuite.proxqp.Settings, eps_abs: float = EPS_ABS, max_iter: int = 1000) -> None:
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


def setup_reduced(
    red: ReducedQP, eps_abs: float, max_iter: int, *, precondition: bool = False, mu: float | None = None
) -> proxsuite.proxqp.dense.QP:
    """A ProxQP dense solver object (PrimalDualLDLT) initialised on a reduced QP."""
    n, n_in = red.H.shape[0], red.C.shape[0]
    solver = _DENSE_QP(n, 0, n_in, False, _DENSE, DENSE_BACKEND)
    configure(solver.settings, eps_abs, max_iter)
    solver.init(red.H, red.g, None, None, red.C, red.l, red.u, compute_preconditioner=precondition, mu_eq=mu, mu_in=mu)
    return solver


def setup_sparse(
    qp: GraspForceQP, eps_abs: float, max_iter: int, *, precondition: bool = False, mu: float | None = None
) -> proxsuite.proxqp.sparse.QP:
    """A ProxQP sparse solver object on the full problem (equalities kept)."""
    import scipy.sparse as sp

    solver = proxsuite.proxqp.sparse.QP(qp.n, qp.A.shape[0], qp.C.shape[0])
    configure(solver.settings, eps_abs, max_iter)
    solver.init(
        sp.csc_matrix(qp.H),
        qp.g,
        sp.csc_matrix(qp.A),
        qp.b,
        sp.csc_matrix(qp.C),
        qp.l,
        qp.u,
        compute_preconditioner=precondition,
        mu_eq=mu,
        mu_in=mu,
    )
    return solver


def setup_full(qp: GraspForceQP, start: ProjectedStart, eps_abs: float, max_iter: int) -> proxsuite.proxqp.dense.QP:
    """A ProxQP dense solver (PrimalDualLDLT) on the full problem with its equalities.

    Its inequality rows are those of ``start``, and it is set to start at ``start`` with μ = ``LDP_MU``.
    """
    n, d, k = qp.n, qp.A.shape[0], start.C.shape[0]
    solver = _DENSE_QP(n, d, k, False, _DENSE, DENSE_BACKEND)
    configure(solver.settings, eps_abs, max_iter)
    solver.settings.initial_guess = WARM_START
    solver.init(
        qp.H, qp.g, qp.A, qp.b, start.C, start.l, start.u, compute_preconditioner=False, mu_eq=LDP_MU, mu_in=LDP_MU
    )
    return solver


def batch_solvers(
    reds: Sequence[ReducedQP], eps_abs: float = EPS_ABS, max_iter: int = 1000
) -> proxsuite.proxqp.dense.VectorQP:
    """A ``proxsuite.proxqp.dense.VectorQP`` of initialised solvers, one per reduced QP.

    A VectorQP, not a BatchQP: ``BatchQP.init_qp_in_place`` takes no backend (it gets
    PrimalLDLT), and ``solve_in_parallel`` leaves QPs added by ``BatchQP.insert`` unsolved.
    The VectorQP copies each solver when it is filled.
    """
    return proxsuite.proxqp.dense.VectorQP([setup_reduced(r, eps_abs, max_iter) for r in reds])


@dataclass
class Run:
    """What a budgeted ProxQP run did: status, inner steps, outer iterations."""

    status: str
    inner: int
    outer: int


def run_of(results: proxsuite.proxqp.Results) -> Run:
    """What one ProxQP solve did, from its ``results``."""
    info = results.info
    return Run(STATUS.get(info.status, "not_run"), int(info.iter), int(info.iter_ext))


def run_chunked(
    solver: proxsuite.proxqp.dense.QP | proxsuite.proxqp.sparse.QP,
    max_iter: int,
    deadline: float,
    start: tuple[np.ndarray, np.ndarray] | None = None,
    continued: bool = False,
) -> Run:
    """Run ``solver`` for at most ``max_iter`` iterations, in chunks of ``CHUNK``.

    It stops between chunks once ``deadline`` (perf_counter) has passed. ``start``: the (x, z)
    to start from. ``continued``: go on from the solver's previous result instead of starting.
    """
    st = solver.settings
    st.max_iter = min(CHUNK, max_iter)
    if continued:
        st.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        solver.solve()
    elif start is None:
        solver.solve()
    else:
        solver.solve(start[0], None, start[1])
    run = run_of(solver.results)
    while run.status == "max_iter" and run.outer < max_iter and time.perf_counter() < deadline:
        # continue from where it stopped (WARM_START_WITH_PREVIOUS_RESULT is set only after a
        # first solve: before it there is no previous result, and ProxQP crashes)
        st.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        st.max_iter = min(CHUNK, max_iter - run.outer)
        solver.solve()
        info = solver.results.info
        run = Run(STATUS.get(info.status, "not_run"), run.inner + int(info.iter), run.outer + int(info.iter_ext))
    return run


@dataclass(frozen=True)
class Budget:
    """The limits of one solve (module docs, "Budget")."""

    eps_abs: float
    max_iter: int
    time_limit: float
    t0: float
    #: polish a solved answer (:func:`~.reduce.polish`) so that it repeats bit for bit
    repeatable: bool = False

    @property
    def deadline(self) -> float:
        """The perf_counter time [s] at which the solve stops."""
        return self.t0 + self.time_limit


def make_budget(
    qp: GraspForceQP, eps_abs: float, max_iter: int, time_limit: float, t0: float, repeatable: bool = False
) -> Budget:
    """The :class:`Budget` of one solve of ``qp`` started at ``t0`` (perf_counter), its limits checked.

    ``eps_abs`` is scaled up for problems asking for more than ``ABSOLUTE_UP_TO`` [N] (:func:`force_scale`).
    """
    if not (type(eps_abs) is float and 0.0 < eps_abs < np.inf):
        eps_abs = positive_number("eps_abs", eps_abs)
    if not (type(max_iter) is int and 1 <= max_iter <= 10**7):
        max_iter = int(number_in_range("max_iter", max_iter, 1, 10**7))
    if not (type(time_limit) is float and 0.0 < time_limit < np.inf):
        time_limit = positive_number("time_limit", time_limit, "s")
    return Budget(eps_abs * max(1.0, force_scale(qp) / ABSOLUTE_UP_TO), max_iter, time_limit, t0, bool(repeatable))


def force_scale(qp: GraspForceQP) -> float:
    """The size of the forces the problem asks for [N]: max(1, ``|b|``, finite ``|l|``, ``|u|``).

    ProxQP's absolute tolerances are taken relative to it.
    """
    if qp.force_scale is not None:  # found by the builder
        return qp.force_scale
    v = np.abs(np.concatenate([qp.b, qp.l, qp.u]))
    v = v[v < np.inf]
    return max(1.0, float(np.maximum.reduce(v))) if v.size else 1.0


def feasible_within_cap(qp: GraspForceQP, cap: float = MAX_FORCE) -> bool:
    """Exact check (HiGHS LP) that some x with ``|x_i| <= cap`` satisfies A x = b and l <= C x <= u."""
    from scipy.optimize import linprog

    fu, fl = np.isfinite(qp.u), np.isfinite(qp.l)
    A_ub = np.vstack([qp.C[fu], -qp.C[fl]])
    b_ub = np.r_[qp.u[fu], -qp.l[fl]]
    r = linprog(
        np.zeros(qp.n),
        A_ub=A_ub if len(A_ub) else None,
        b_ub=b_ub if len(b_ub) else None,
        A_eq=qp.A if qp.A.size else None,
        b_eq=qp.b if qp.b.size else None,
        bounds=[(-cap, cap)] * qp.n,
        method="highs",
    )
    return r.status == 0

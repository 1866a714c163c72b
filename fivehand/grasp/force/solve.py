"""Solve the grasp-force QP of :mod:`fivehand.grasp.force.problem` with ProxSuite (ProxQP).

One problem, a sequence of problems of one shape, or a batch.

:func:`route` decides, once for all three entry points, how a problem is solved:

* more than ``DENSE_MAX_VARS`` force coordinates: ProxQP sparse on the full problem (the
  reduced problem would be dense and cost O(n³) per iteration);
* otherwise the dense reduction of :mod:`.reduce`. If b is not in the range of A (e.g. an
  external torque about the line through collinear contacts), the problem is infeasible before
  any solve; when the equality optimum already satisfies every inequality (e.g. no load and
  f_min = 0), it is the answer and ProxQP does not run; inconsistent inequality rows go to the
  exact LP at once; else ProxQP iterates from the least-distance start of :mod:`.starts`.

A cold single solve first tries the full problem from its projected least-distance optimum
(:func:`~.starts.projected_ldp_start`); when that start does not apply or ProxQP does not
certify it within ``PROBE_ITER`` iterations, the elimination path solves from scratch. Either
way ProxQP's test decides the answer. A previous result can warm-start the next solve
(``warm_start=``); a :class:`GraspForceSolver` keeps one ProxQP object for a sequence of QPs of
one shape and updates it in place. Every solve is bounded (:mod:`.proxqp`, "Budget").
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import proxsuite

from ..._util.validation import number_in_range, positive_number
from . import proxqp, starts
from .problem import GraspForceQP
from .proxqp import (
    EPS_ABS,
    RETRY_FACTOR,
    STATUS,
    TIME_LIMIT,
    WARM_START,
    Budget,
    Run,
    feasible_within_cap,
    make_budget,
    run_chunked,
    run_of,
    setup_full,
    setup_reduced,
    setup_sparse,
)
from .reduce import ReducedQP, full_duals, polish, reduce_equalities
from .result import CHECK_TOL, GraspForceResult, infeasible_reason, make_result, with_time
from .starts import INCONSISTENT, LDP_MU, WARM_MU, free_optimum, warm_point

#: Problems with more force coordinates go to ProxQP sparse without elimination.
DENSE_MAX_VARS = 45


@dataclass(frozen=True)
class Route:
    """How a problem is solved (:func:`route`).

    Attributes:
        path: ``"sparse"`` (too large for the dense reduction), ``"outside_span"`` (b is not
            in the range of A: infeasible), ``"free"`` (the equality optimum ``y`` satisfies
            every inequality), ``"fixed"`` (no freedom left and a bound violated: infeasible),
            ``"inconsistent"`` (the inequality rows are, by the least-distance problem: the LP
            decides) or ``"iterate"`` (ProxQP iterates on ``reduced`` from ``start``).
        reduced: the reduced QP (None on the sparse path).
        y: the free optimum in the reduced coordinates (path ``"free"``).
        start: the least-distance start (path ``"iterate"``; None when it does not apply, or
            when no start was asked for).
    """

    path: str
    reduced: ReducedQP | None = None
    y: np.ndarray | None = None
    start: tuple[np.ndarray, np.ndarray] | None = None


def route(qp: GraspForceQP, ldp: bool = True) -> Route:
    """The one decision of how ``qp`` is solved (module docs).

    Shared by :func:`solve_grasp_force_qp`, :class:`GraspForceSolver` and :func:`solve_batch`.
    ``ldp``: compute the least-distance start (a warm-started solve brings its own).
    """
    if qp.n > DENSE_MAX_VARS:
        return Route("sparse")
    red = reduce_equalities(qp)
    if red.eq_gap > CHECK_TOL:
        return Route("outside_span", red)
    y = free_optimum(qp, red)
    if y is not None:
        return Route("free", red, y=y)
    if red.Z.shape[1] == 0:
        return Route("fixed", red)
    if not ldp:
        return Route("iterate", red)
    start = starts.ldp_start(red)
    if start is INCONSISTENT:
        return Route("inconsistent", red)
    return Route("iterate", red, start=start)


def solve_grasp_force_qp(
    qp: GraspForceQP,
    *,
    eps_abs: float = EPS_ABS,
    max_iter: int = 1000,
    warm_start: GraspForceResult | None = None,
    time_limit: float = TIME_LIMIT,
    repeatable: bool = False,
) -> GraspForceResult:
    """Solve ``qp`` with ProxQP, within the budget of the module docs.

    Args:
        qp: The problem (:func:`~.problem.build_grasp_force_qp`).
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
    bud = make_budget(qp, eps_abs, max_iter, time_limit, t0, repeatable)
    if qp.n > DENSE_MAX_VARS:
        return _solve_sparse(qp, bud)
    if warm_start is None and not repeatable:
        res = _solve_from_projected_ldp(qp, bud)
        if res is not None:
            return res
    way = route(qp, ldp=warm_start is None)
    red = way.reduced
    assert red is not None  # every dense route reduces (the sparse one returned above)
    if way.path == "outside_span":
        return make_result(
            qp,
            None,
            "infeasible",
            "the contact forces cannot balance the external wrench at all: it is outside "
            f"the span of the grasp matrix (gap {red.eq_gap:.2e})",
            0,
            time.perf_counter() - t0,
        )
    if way.path == "free":  # no inequality binds: the equality optimum is the answer
        assert way.y is not None  # the "free" route carries its optimum
        return _finish(qp, red, way.y, "solved", Run("solved", 0, 0), bud, duals=np.zeros(qp.C.shape[0]))
    if way.path == "fixed":  # the equalities fix the forces, and they violate a bound
        return make_result(qp, None, "infeasible", infeasible_reason(qp), 0, time.perf_counter() - t0)
    if warm_start is not None:
        warm, mu = warm_point(qp, red, warm_start), WARM_MU
    else:
        warm, mu = way.start, LDP_MU
        if way.path == "inconsistent":  # an exact LP decides at once, before any ProxQP iteration
            if not feasible_within_cap(qp):
                return make_result(qp, None, "infeasible", infeasible_reason(qp), 0, time.perf_counter() - t0)
            warm = None
    solver = setup_reduced(red, bud.eps_abs, bud.max_iter, mu=None if warm is None else mu)
    if warm is not None:
        solver.settings.initial_guess = WARM_START
    return _probe_and_finish(qp, red, solver, bud, warm)


def _solve_from_projected_ldp(qp: GraspForceQP, bud: Budget) -> GraspForceResult | None:
    """A cold dense solve on the full problem (equalities kept), started at its exact optimum.

    The optimum is :func:`projected_ldp_start`'s; None when that does not apply or ProxQP does not
    certify the point within ``PROBE_ITER`` iterations (the elimination path then solves from
    scratch, so the answer never depends on this path). ProxQP's own convergence test
    (primal and dual residuals and the duality gap, to ``eps_abs``) decides the answer; from
    this start it usually passes at once (0 iterations).
    """
    start = starts.projected_ldp_start(qp)
    if start is None:
        return None
    solver = setup_full(qp, start, bud.eps_abs, min(proxqp.PROBE_ITER, bud.max_iter))
    solver.solve(start.x, start.y, start.z)
    r = solver.results
    info = r.info
    if STATUS.get(info.status) != "solved":
        return None
    duals = full_duals(r.z, start.rows, qp.C.shape[0])
    res = make_result(qp, np.array(r.x), "solved", "", int(info.iter), time.perf_counter() - bud.t0, duals=duals)
    return res if res.status == "solved" else None


def _probe_and_finish(
    qp: GraspForceQP,
    red: ReducedQP | None,
    solver: proxsuite.proxqp.dense.QP | proxsuite.proxqp.sparse.QP,
    bud: Budget,
    start: tuple[np.ndarray, np.ndarray] | None = None,
) -> GraspForceResult:
    """Run the first attempt with the LP probe of the module docs, then finish."""
    n_in = qp.C.shape[0]
    run = run_chunked(solver, min(proxqp.PROBE_ITER, bud.max_iter), bud.deadline, start)
    known = None
    if run.status != "solved" and run.outer < bud.max_iter:
        known = feasible_within_cap(qp)
        if not known:
            return make_result(qp, None, "infeasible", infeasible_reason(qp), run.inner, time.perf_counter() - bud.t0)
        more = run_chunked(solver, bud.max_iter - run.outer, bud.deadline, continued=True)
        run = Run(more.status, run.inner + more.inner, run.outer + more.outer)
    y, z = np.array(solver.results.x), np.array(solver.results.z)
    retry = _retry(qp, red, run, bud)
    duals = z if red is None else red.full_duals(z, n_in)
    return _finish(qp, red, y, run.status, run, bud, retry, duals=duals, feasible=known)


def _retry(qp: GraspForceQP, red: ReducedQP | None, first: Run, bud: Budget) -> Callable[[], GraspForceResult]:
    """The second attempt after a failed solve of a feasible QP, to be called.

    Preconditioned, ``RETRY_FACTOR`` times the iterations, larger starting penalties, from scratch
    (``red`` None: on the sparse path).
    """

    def retry() -> GraspForceResult:
        if red is None:
            again = setup_sparse(qp, bud.eps_abs, bud.max_iter, precondition=True, mu=1e-2)
        else:
            again = setup_reduced(red, bud.eps_abs, bud.max_iter, precondition=True, mu=1e-2)
        run = run_chunked(again, RETRY_FACTOR * bud.max_iter, bud.deadline)
        both = Run(run.status, first.inner + run.inner, first.outer + run.outer)
        z = again.results.z
        return _finish(
            qp,
            red,
            np.array(again.results.x),
            run.status,
            both,
            bud,
            duals=np.array(z) if red is None else red.full_duals(z, qp.C.shape[0]),
            feasible=True,
        )

    return retry


def _stopped_reason(run: Run, bud: Budget, elapsed: float) -> str:
    which = "time" if elapsed >= bud.time_limit else "iteration"
    return (
        f"ProxQP stopped at its {which} budget ({run.outer} iterations, {run.inner} inner "
        f"steps, {elapsed:.2f} s; budget {bud.max_iter} + {RETRY_FACTOR * bud.max_iter} "
        f"iterations, {bud.time_limit:g} s) before reaching its tolerance {bud.eps_abs:.1e}"
    )


def _finish(
    qp: GraspForceQP,
    red: ReducedQP | None,
    y: np.ndarray,
    status: str,
    run: Run,
    bud: Budget,
    retry: Callable[[], GraspForceResult] | None = None,
    duals: np.ndarray | None = None,
    feasible: bool | None = None,
) -> GraspForceResult:
    """Turn ProxQP's answer into a result; confirm infeasibility before reporting it.

    ``feasible``: already known from the LP.
    """
    if status == "solved" and bud.repeatable and red is not None:
        y = polish(red, y)
    x = y if red is None else red.x0 + red.Z @ y  # red is None on the sparse path
    if status == "solved":
        return make_result(qp, x, status, "", run.inner, time.perf_counter() - bud.t0, duals=duals)
    if not feasible and not feasible_within_cap(qp):
        return make_result(qp, None, "infeasible", infeasible_reason(qp), run.inner, time.perf_counter() - bud.t0)
    if retry is not None and time.perf_counter() < bud.deadline:  # feasible after all
        return retry()
    elapsed = time.perf_counter() - bud.t0
    reason = _stopped_reason(run, bud, elapsed) if status == "max_iter" else f"ProxQP stopped with status {status}"
    return make_result(qp, x, status if status != "not_run" else "max_iter", reason, run.inner, elapsed, duals=duals)


def _finish_reduced(
    qp: GraspForceQP, red: ReducedQP, results: proxsuite.proxqp.Results, bud: Budget
) -> tuple[GraspForceResult, Run]:
    """The result of a dense solve that ran on ``red`` (ProxQP's ``results``), and what that solve did.

    A failed solve is retried.
    """
    run = run_of(results)
    res = _finish(
        qp,
        red,
        results.x,
        run.status,
        run,
        bud,
        _retry(qp, red, run, bud),
        duals=red.full_duals(results.z, qp.C.shape[0]),
    )
    return res, run


def _solve_sparse(qp: GraspForceQP, bud: Budget) -> GraspForceResult:
    """ProxQP sparse on the full problem, for grasps too large for the dense reduction."""
    return _probe_and_finish(qp, None, setup_sparse(qp, bud.eps_abs, bud.max_iter), bud)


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

    def __init__(self, *, eps_abs: float = EPS_ABS, max_iter: int = 1000, time_limit: float = TIME_LIMIT) -> None:
        self.eps_abs = positive_number("eps_abs", eps_abs)
        self.max_iter = int(number_in_range("max_iter", max_iter, 1, 10**7))
        self.time_limit = positive_number("time_limit", time_limit, "s")
        self._solver = None
        self._shape: tuple[int, int] | None = None

    def solve(self, qp: GraspForceQP) -> GraspForceResult:
        """Solve ``qp``; never raises for an infeasible problem (see the status)."""
        t0 = time.perf_counter()
        way = route(qp)
        if way.path != "iterate":  # too large, or decided without ProxQP's iterations
            self._solver = None
            return solve_grasp_force_qp(qp, eps_abs=self.eps_abs, max_iter=self.max_iter, time_limit=self.time_limit)
        red, start = way.reduced, way.start
        assert red is not None  # the "iterate" route always has its reduced QP
        bud = make_budget(qp, self.eps_abs, self.max_iter, self.time_limit, t0)
        shape = (red.H.shape[0], red.C.shape[0])
        s = self._solver
        if s is None or shape != self._shape:
            s = setup_reduced(red, bud.eps_abs, bud.max_iter, mu=None if start is None else LDP_MU)
        else:
            s.settings.eps_abs = bud.eps_abs
            s.settings.eps_duality_gap_abs = 1e1 * bud.eps_abs
            s.update(
                H=red.H,
                g=red.g,
                C=red.C,
                l=red.l,
                u=red.u,
                update_preconditioner=False,
                mu_in=None if start is None else LDP_MU,
            )
        if start is not None:  # the least-distance optimum, as in solve_grasp_force_qp
            s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START
            s.solve(start[0], None, start[1])
        else:
            s.solve()
            # only after a first solve: WARM_START_WITH_PREVIOUS_RESULT before any result
            # crashes ProxQP
            s.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        res, run = _finish_reduced(qp, red, s.results, bud)
        kept = res.solved and run.inner == res.iterations
        self._solver, self._shape = (s, shape) if kept else (None, None)
        return res


def solve_batch(
    qps: Sequence[GraspForceQP],
    num_threads: int = 1,
    *,
    eps_abs: float = EPS_ABS,
    max_iter: int = 1000,
    time_limit: float = TIME_LIMIT,
) -> list[GraspForceResult]:
    """Solve many QPs at once with ``proxsuite.proxqp.dense.solve_in_parallel``.

    Each solver starts at its least-distance point as in :func:`solve_grasp_force_qp`
    (written into its results, since ``solve_in_parallel`` passes no start). Each result equals
    :func:`solve_grasp_force_qp` on the same QP (same settings;
    a failed solve is retried the same way, and ``time_limit`` applies to each retry);
    ``solve_time`` is the wall time from the start of the batch to that result.
    """
    eps_abs = positive_number("eps_abs", eps_abs)
    num_threads = int(number_in_range("num_threads", num_threads, 1, 1024))
    max_iter = int(number_in_range("max_iter", max_iter, 1, 10**7))
    time_limit = positive_number("time_limit", time_limit, "s")
    t0 = time.perf_counter()
    buds: list[Budget] = []
    reds: list[ReducedQP | None] = []
    live: list[int] = []
    begins: list[tuple[np.ndarray, np.ndarray] | None] = []
    for i, qp in enumerate(qps):
        buds.append(make_budget(qp, eps_abs, max_iter, time_limit, t0))
        way = route(qp)
        reds.append(way.reduced)
        if way.path == "iterate":  # the others: the single-problem path decides
            live.append(i)
            begins.append(way.start)
    solvers = []
    for i, start in zip(live, begins, strict=False):
        red_i = reds[i]
        assert red_i is not None  # an "iterate" route
        s = setup_reduced(red_i, buds[i].eps_abs, max_iter, mu=None if start is None else LDP_MU)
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
    for i, (qp, red) in enumerate(zip(qps, reds, strict=False)):
        if i not in slot:  # nothing for ProxQP to do here: the single-problem path decides
            out.append(solve_grasp_force_qp(qp, eps_abs=eps_abs, max_iter=max_iter, time_limit=time_limit))
            continue
        assert red is not None  # an "iterate" route
        bud = Budget(buds[i].eps_abs, max_iter, time_limit, time.perf_counter())
        r, _ = _finish_reduced(qp, red, vec[slot[i]].results, bud)
        out.append(with_time(r, time.perf_counter() - t0))
    return out

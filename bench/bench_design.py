"""Design-study benchmark: the Kapandji search with analytic Jacobians vs scipy's finite differences.

The Kapandji score (fivehand.design.opposition) runs bounded least squares per target; fivehand gives
scipy the residuals' Jacobian from Pinocchio's joint Jacobians. The peer is the same solver with
``jac="2-point"`` (scipy's forward differences), on the same targets, starts and settings, interleaved
in one process. Both must reach the same targets.

Run: .venv/bin/python bench/bench_design.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from scipy.optimize import least_squares

import fivehand
from fivehand.design import opposition as op

REPEAT = 5


def score(hand, jac: str) -> tuple[str, float]:
    """The reached pattern and the wall time [s] of one Kapandji score with ``jac`` ("analytic" | "2-point")."""
    t0 = time.perf_counter()
    problem = op._Problem(hand)
    reached = []
    for target in op.kapandji_targets(hand):
        idx = problem.variables(target)
        lo, hi = hand.lower[idx], hand.upper[idx]
        rng = np.random.default_rng([20260, target.stage])
        q = hand.q_neutral()
        ok = False
        for k in range(op.STARTS):
            x0 = 0.5 * (lo + hi) if k == 0 else rng.uniform(lo, hi)

            def fun(x, q=q, idx=idx, target=target):
                q[idx] = x
                return problem.residuals(target, q, idx)

            if jac == "analytic":
                sol = least_squares(
                    lambda x: fun(x)[0],
                    x0,
                    jac=lambda x: fun(x)[1],
                    bounds=(lo, hi),
                    method="trf",
                    xtol=1e-10,
                    ftol=1e-12,
                    gtol=1e-10,
                    max_nfev=100,
                )
            else:
                sol = least_squares(
                    lambda x: fun(x)[0],
                    x0,
                    jac="2-point",
                    bounds=(lo, hi),
                    method="trf",
                    xtol=1e-10,
                    ftol=1e-12,
                    gtol=1e-10,
                    max_nfev=100,
                )
            q[idx] = np.clip(sol.x, lo, hi)
            err, cone = problem.measure(target, q)
            if err <= op.REACH_TOL and cone <= np.cos(op.PAD_CONE) - np.cos(op.PAD_CONE + op.CONE_TOL):
                ok = True
                break
        reached.append("+" if ok else "-")
    return "".join(reached), time.perf_counter() - t0


def main() -> None:
    hands = {
        "default": fivehand.load_hand(),
        "female-p5": fivehand.load_hand(hl=0.165, hb=0.072),
        "male-p95": fivehand.load_hand(hl=0.21, hb=0.096),
    }
    print(f"Kapandji score, {REPEAT} interleaved repeats per hand, median wall time [s]")
    print(f"{'hand':<10} {'analytic':>9} {'2-point':>9} {'ratio':>6}  patterns")
    for name, hand in hands.items():
        times = {"analytic": [], "2-point": []}
        patterns = {}
        for _ in range(REPEAT):
            for jac in times:
                patterns[jac], t = score(hand, jac)
                times[jac].append(t)
        a, f = statistics.median(times["analytic"]), statistics.median(times["2-point"])
        print(f"{name:<10} {a:9.3f} {f:9.3f} {f / a:6.2f}  {patterns['analytic']} {patterns['2-point']}")
        assert patterns["analytic"] == op.kapandji_score(hand).pattern


if __name__ == "__main__":
    main()

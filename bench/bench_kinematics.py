"""Kinematics benchmarks, fivehand vs Pinocchio, same samples, one process, one core.

(a) workspace fingertip FK: the vectorised FingerChain (uniform samples with
    trigonometry, and the paper's grid with tabulated trigonometry) vs a plain
    Python loop over ``pinocchio.framesForwardKinematics`` on the same samples;
(b) one FK call returning all 5 tip positions to Python: TipKinematics vs
    ``Hand.tip_positions`` (new Data, every frame, dict);
(c) IK for all five tips (informative: median solve time, iterations).

Run: .venv/bin/python bench/bench_kinematics.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np
import pinocchio as pin

import fivehand
from fivehand import FINGERS
from fivehand.kinematics import TipKinematics, WorkspaceSampling, fingertip_cloud, hand_chains, solve_ik, tip_positions

N_PER_FINGER = 400_000  # vectorised samples per finger
N_LOOP = 4_000  # of those, per finger, through the Pinocchio loop
REPEAT = 5


def median_time(f, repeat=REPEAT):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def pinocchio_loop(hand, finger, Q):
    model, data = hand.model, hand.model.createData()
    idx = list(hand.finger_q_indices(finger))
    fid = hand.tip_frame_ids[finger]
    q = hand.q_neutral()
    out = np.empty((len(Q), 3))
    for k, qf in enumerate(Q):
        q[idx] = qf
        pin.framesForwardKinematics(model, data, q)
        out[k] = data.oMf[fid].translation
    return out


def bench_workspace(hand, rng):
    print("(a) fingertip positions per second, per finger and over the hand")
    chains = hand_chains(hand)
    Qs = {f: rng.uniform(c.lower, c.upper, (N_PER_FINGER, c.dof)) for f, c in chains.items()}
    grid = WorkspaceSampling("grid", 8)
    tot = {"vec": 0.0, "grid": 0.0, "loop": 0.0}
    n_grid = 0
    print(
        f"    {'finger':7s} {'vectorised':>12s} {'grid n=8':>12s} {'pin loop':>12s} {'ratio':>7s} {'max |diff| m':>13s}"
    )
    for f, c in chains.items():
        Q = Qs[f]
        t_vec = median_time(lambda c=c, Q=Q: c.tip_positions(Q))
        t_grid = median_time(lambda c=c: fingertip_cloud(c, grid))
        sub = Q[:N_LOOP]
        t_loop = median_time(lambda f=f, sub=sub: pinocchio_loop(hand, f, sub), repeat=3)
        diff = np.max(np.abs(c.tip_positions(sub) - pinocchio_loop(hand, f, sub)))
        m = grid.count(c.dof)
        tot["vec"] += t_vec
        tot["grid"] += t_grid
        tot["loop"] += t_loop * N_PER_FINGER / N_LOOP
        n_grid += m
        r_vec, r_grid, r_loop = N_PER_FINGER / t_vec, m / t_grid, N_LOOP / t_loop
        print(
            f"    {f:7s} {r_vec / 1e6:10.2f} M {r_grid / 1e6:10.2f} M {r_loop / 1e6:10.3f} M "
            f"{r_vec / r_loop:6.0f}x {diff:13.1e}"
        )
    n = N_PER_FINGER * len(chains)
    vec, loop = n / tot["vec"], n / tot["loop"]
    print(
        f"    {'hand':7s} {vec / 1e6:10.2f} M {n_grid / tot['grid'] / 1e6:10.2f} M {loop / 1e6:10.3f} M "
        f"{vec / loop:6.0f}x"
    )
    print(f"    target: >= 4 M/s and >= 20x the loop -> vectorised {vec / 1e6:.1f} M/s, {vec / loop:.0f}x")


def bench_single_fk(hand, rng):
    print("(b) one FK call, all 5 tip positions returned to Python")
    fk = TipKinematics(hand)
    qs = rng.uniform(hand.lower, hand.upper, (2000, hand.nq))
    assert np.allclose(fk(qs[0]), tip_positions(hand, qs[0]), atol=1e-15)

    def run_fast():
        for q in qs:
            fk(q)

    def run_dict():
        for q in qs:
            hand.tip_positions(q)

    t_fast = median_time(run_fast, 7) / len(qs)
    t_dict = median_time(run_dict, 7) / len(qs)
    print(f"    TipKinematics          {t_fast * 1e6:6.2f} us  (target <= 10 us)")
    print(f"    Hand.tip_positions     {t_dict * 1e6:6.2f} us  ({t_dict / t_fast:.1f}x slower)")


def bench_ik(hand, rng):
    print("(c) IK, all five tips, targets from FK at random configurations")
    times, iters, errs = [], [], []
    for _ in range(40):
        P = tip_positions(hand, rng.uniform(hand.lower, hand.upper))
        t = time.perf_counter()
        r = solve_ik(hand, [(f"{f}_tip", P[k]) for k, f in enumerate(FINGERS)])
        times.append(time.perf_counter() - t)
        iters.append(r.iterations)
        errs.append(r.max_error if r.converged else np.inf)
    print(
        f"    median {statistics.median(times) * 1e3:.2f} ms, median {statistics.median(iters):.0f} QP steps, "
        f"{sum(np.isfinite(errs))}/40 converged, worst error {max(errs) * 1e3:.3f} mm"
    )


def main():
    hand = fivehand.load_hand()
    rng = np.random.default_rng(2026)
    print(f"fivehand kinematics bench, pinocchio {pin.__version__}, numpy {np.__version__}")
    bench_workspace(hand, rng)
    bench_single_fk(hand, rng)
    bench_ik(hand, rng)


if __name__ == "__main__":
    main()

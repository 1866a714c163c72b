"""MuJoCo hold rates of synthesised grasps, per object and grasp kind (fivehand.sim.hold_test).

Synthesises a job file (default ``bench/jobs/physical.yaml``: a cube, a ball, a thin
rod, a flat slab, the paper's pyramid, a prism, a torus and an open-top cup, x 2
hands (one left) x mu in {0.5, 1}, 3 grasps each) with ``run_jobs`` on
``--workers`` processes, then runs the hold test on every grasp and prints, per
object and per grasp kind:

* **gravity**: grasps held along the job's gravity (the target: >= 95 %);
* **6 dir**: axis directions held, of all 6 x grasps (target: >= 80 %);
* **all 6**: grasps held in all six directions (DexGraspBench's success);
* **normals**: loaded contacts whose document normal is within 15 deg of the
  normal MuJoCo computes at that contact from the real geometry (the object's
  primitives or surface pieces and the hand's capsules, spheres, boxes), with a
  2 mm detection margin (target: 100 %).

``--worst-axis`` sets ``worst_axis: true`` on every job (such grasps are
expected to hold in all six directions); ``--simulate`` sets ``simulate: true``
(the hold test inside the synthesiser, rejecting grasps that do not hold).
The synthesis time and the hold tests' time are printed too.

Run: .venv/bin/python bench/bench_sim.py [--jobs FILE] [--out DIR] [--workers N] [--worst-axis] [--simulate]
"""

from __future__ import annotations

import argparse
import collections
import csv
import math
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from fivehand import Grasp
from fivehand.sim import build_scene, hold_test
from fivehand.synthesis.batch import load_job_file
from fivehand.synthesis.batch.runner import run_jobs

ROOT = Path(__file__).resolve().parents[1]
#: Largest angle between a document normal and MuJoCo's at a loaded contact.
NORMAL_ANGLE = 15.0
#: Contact detection margin for the normal check [m].
MARGIN = 0.002


def mujoco_normal_angles(scene) -> list[float]:
    """For each loaded contact of the scene's grasp, the angle [deg] between its normal and the nearest
    normal MuJoCo reports between that link and the object (within MARGIN); 180 when MuJoCo sees no
    contact of that link."""
    import mujoco

    m, d = scene.model, scene.new_data()
    obj = m.geom_bodyid == scene.object_body
    saved = m.geom_margin.copy()
    m.geom_margin[obj] = MARGIN
    try:
        mujoco.mj_forward(m, d)
        found = []
        for i in range(d.ncon):
            c = d.contact[i]
            b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
            if scene.object_body not in (b1, b2):
                continue
            sign = 1.0 if b2 == scene.object_body else -1.0  # frame[:3] points from geom1 to geom2
            found.append((m.body(b1 if sign > 0 else b2).name, c.pos.copy(), sign * c.frame[:3].copy()))
    finally:
        m.geom_margin[:] = saved
    out = []
    for contact in scene.grasp.contacts:
        if contact.loaded is False:
            continue
        near = [(np.linalg.norm(p - contact.position), n) for link, p, n in found if link == contact.link]
        if not near:
            out.append(180.0)
            continue
        closest = min(dist for dist, _ in near)
        out.append(
            min(
                math.degrees(math.acos(np.clip(n @ contact.normal, -1.0, 1.0)))
                for dist, n in near
                if dist <= closest + 1e-3
            )
        )
    return out


#: Bins of the grip ratio in the table that compares it with the hold.
GRIP_BINS = ((0.0, 0.25), (0.25, 0.5), (0.5, 1.0), (1.0, math.inf))


def grip_ratio(scene) -> float:
    """Total normal force of the grasp's minimal-force solution over that of its squeeze forces
    ``f*`` (the plan's, ``scene.plan.forces``); above 1 the squeeze grips less than the weight needs."""
    contacts = scene.grasp.contacts
    normals = np.array([c.normal for c in contacts])
    need = sum(float(np.dot(c.force, c.normal)) for c in contacts if c.force is not None)
    have = float(np.einsum("ij,ij->", scene.plan.forces, normals))
    return need / have if have > 0 else math.inf


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", default=str(ROOT / "bench" / "jobs" / "physical.yaml"))
    ap.add_argument("--out", default=None, help="results folder (reused when it holds this job file's results)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--worst-axis", action="store_true", help="worst_axis: true on every job")
    ap.add_argument("--simulate", action="store_true", help="simulate: true on every job")
    args = ap.parse_args()

    job_list = load_job_file(args.jobs)
    if args.worst_axis:
        jobs = tuple(replace(j, worst_axis=True) for j in job_list.jobs)
        job_list = replace(
            job_list,
            jobs=jobs,
            names={new.job_id: job_list.names[old.job_id] for old, new in zip(job_list.jobs, jobs, strict=False)},
        )
    if args.simulate:
        job_list = job_list.with_simulate()
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="bench_sim_"))
    t = time.perf_counter()
    summary = run_jobs(job_list, out, workers=args.workers, resume=out.exists() and any(out.iterdir()), progress=False)
    synth = time.perf_counter() - t
    print(
        f"{len(job_list)} jobs, {summary.grasps} grasps in {out} ({summary.done} synthesised in {synth:.1f} s on "
        f"{args.workers} processes; load average {os.getloadavg()[0]:.2f})",
        flush=True,
    )

    rows = list(csv.DictReader(open(out / "results.csv", newline="")))
    stats: dict = collections.defaultdict(lambda: collections.Counter())
    t = time.perf_counter()
    failures = []
    grips = []  # (grip ratio, held along gravity, directions held)
    for r in rows:
        grasp = Grasp.load(out / r["grasp_file"])
        scene = build_scene(grasp)
        result = hold_test(scene)
        angles = mujoco_normal_angles(scene)
        grips.append((grip_ratio(scene), bool(result.held_gravity), result.hold_count))
        good_normals = sum(a <= NORMAL_ANGLE for a in angles)
        for key in ((r["object"], r["kind"]), (r["object"], "all"), ("all", r["kind"]), ("all", "all")):
            s = stats[key]
            s["n"] += 1
            s["gravity"] += bool(result.held_gravity)
            s["dirs"] += result.hold_count
            s["all6"] += result.held_all
            s["loaded"] += len(angles)
            s["normals"] += good_normals
            s["normals_ok_grasps"] += good_normals == len(angles)
            s["gravity_ok_normals"] += bool(result.held_gravity) and good_normals == len(angles)
        if not result.held_gravity:
            failures.append(
                (
                    r["object"],
                    r["kind"],
                    r["grasp_file"],
                    good_normals == len(angles),
                    max(angles, default=0.0),
                    result.gravity.translation if result.gravity else math.nan,
                )
            )
    sim = time.perf_counter() - t
    print(f"hold tests: {len(rows)} grasps in {sim:.1f} s ({sim / max(len(rows), 1):.2f} s per grasp, 1 process)\n")

    objects = list(dict.fromkeys(r["object"] for r in rows)) + ["all"]
    kinds = ("precision", "power", "all")
    print(
        f"| object | kind | grasps | gravity | 6 dir | all 6 | normals ≤ {NORMAL_ANGLE:.0f}° | "
        "gravity, grasps with all normals right |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for obj in objects:
        for kind in kinds:
            s = stats.get((obj, kind))
            if not s or not s["n"]:
                continue
            n = s["n"]
            right = s["normals_ok_grasps"]
            print(
                f"| {obj} | {kind} | {n} | {s['gravity'] / n:.0%} | {s['dirs'] / (6 * n):.0%} | "
                f"{s['all6'] / n:.0%} | "
                f"{s['normals'] / max(s['loaded'], 1):.0%} ({s['normals']}/{s['loaded']}) | "
                f"{s['gravity_ok_normals'] / max(right, 1):.0%} of {right} |"
            )
    print("\ngrip ratio (normal force the grasp needs / normal force of its squeeze f*) against the hold:")
    print("| grip ratio | grasps | held along gravity | directions held |\n|---|---|---|---|")
    for lo, hi in GRIP_BINS:
        sel = [g for g in grips if lo < g[0] <= hi]
        if sel:
            held = sum(g[1] for g in sel)
            print(
                f"| {lo:g}–{hi:g} | {len(sel)} | {held} ({held / len(sel):.0%}) | "
                f"{sum(g[2] for g in sel) / (6 * len(sel)):.0%} |"
            )
    if failures:
        print("\nnot held along gravity: (object, kind, file, all normals right, worst normal [deg], moved [mm])")
        for f in failures:
            print(f"  {f[0]:8s} {f[1]:9s} {f[2]:28s} {str(f[3]):5s} {f[4]:6.1f} {1000 * f[5]:7.1f}")


if __name__ == "__main__":
    sys.exit(main())

"""Cost and verdicts of the hold test: a run that ends once the object is at rest, against the full pull.

Synthesises a job file (default ``bench/jobs/physical.yaml``, with ``plan_check: false`` so that
grasps that do not hold are among them), then, on one process, runs ``fivehand.sim.hold_test`` on
every grasp twice on the same scene, side by side:

* **full**: every held run pulls for the whole ``pull_time`` (``HoldProtocol(rest_speed=None)``,
  the protocol before the early end at rest);
* **at rest**: the default protocol, a held run ends once the object has come to rest.

Prints the median CPU time per hold test for primitives and for meshes (the torus and the cup),
the ratio, and the agreement of the verdicts per direction with the disagreements listed; with
``--preset dexgraspbench`` the same under DexGraspBench's settings.

Run: .venv/bin/python bench/bench_hold_cost.py [--jobs FILE] [--plan-check] [--preset NAME] [--limit N]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from fivehand import Grasp
from fivehand.batch import load_job_file
from fivehand.sim import HoldProtocol, PhysicsSettings, build_scene, hold_test
from fivehand.synthesis.batch.runner import run_jobs

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", default=str(ROOT / "bench" / "jobs" / "physical.yaml"))
    ap.add_argument("--plan-check", action="store_true", help="keep the job file's plan check (default: off)")
    ap.add_argument("--preset", choices=("fivehand", "dexgraspbench"), default="fivehand")
    ap.add_argument("--limit", type=int, default=None, help="test at most this many grasps")
    ap.add_argument("--workers", type=int, default=2, help="processes of the synthesis (the tests run on one)")
    args = ap.parse_args(argv)

    job_list = load_job_file(args.jobs)
    jobs = list(job_list.jobs) if args.plan_check else [replace(j, plan_check=False) for j in job_list.jobs]
    with tempfile.TemporaryDirectory() as tmp:
        run_jobs(jobs, Path(tmp) / "out", workers=args.workers, progress=False)
        grasps = [Grasp.load(p) for p in sorted((Path(tmp) / "out" / "grasps").glob("*.json"))]
    grasps = grasps[: args.limit]
    rows, disagreements = [], []
    for g in grasps:
        if args.preset == "dexgraspbench":
            early = HoldProtocol.dexgraspbench(float(np.linalg.norm(g.gravity)))
            physics = PhysicsSettings.dexgraspbench()
        else:
            early, physics = HoldProtocol(), PhysicsSettings()
        full = replace(early, rest_speed=None)
        scene = build_scene(g, physics)
        t0 = time.process_time()
        a = hold_test(scene, full)
        t1 = time.process_time()
        b = hold_test(scene, early)
        t2 = time.process_time()
        mesh = g.object.get("type") == "mesh"
        same = [x.held == y.held for x, y in zip(a.axes, b.axes, strict=False)]
        rows.append(
            (
                mesh,
                t1 - t0,
                t2 - t1,
                sum(same),
                sum(x.held for x in a.axes),
                sum(y.seconds for y in b.axes) / sum(x.seconds for x in a.axes),
            )
        )
        disagreements += [
            (g.object.get("name", g.object.get("type")), g.kind, x.label, x.held, y.held)
            for x, y in zip(a.axes, b.axes, strict=False)
            if x.held != y.held
        ]
    print(
        f"{len(grasps)} grasps of {args.jobs} (plan check {'on' if args.plan_check else 'off'}), "
        f"preset {args.preset}, one process, CPU time per hold test"
    )
    print(f"{'objects':<11} {'grasps':>6} {'full [ms]':>10} {'at rest [ms]':>13} {'ratio':>6} {'pulled':>7}")
    for name, sel in (
        ("primitives", [r for r in rows if not r[0]]),
        ("meshes", [r for r in rows if r[0]]),
        ("all", rows),
    ):
        if not sel:
            continue
        full_ms, rest_ms = np.median([r[1] for r in sel]) * 1e3, np.median([r[2] for r in sel]) * 1e3
        print(
            f"{name:<11} {len(sel):>6} {full_ms:>10.0f} {rest_ms:>13.0f} {full_ms / rest_ms:>5.1f}x "
            f"{np.median([r[5] for r in sel]):>6.0%}"
        )
    n = 6 * len(rows)
    agree = sum(r[3] for r in rows)
    print(
        f"verdicts per direction: {agree} / {n} agree ({agree / max(n, 1):.1%}); "
        f"held with the full pull: {sum(r[4] for r in rows)} / {n}"
    )
    for obj, kind, label, x, y in disagreements:
        print(f"  differs: {obj} {kind} {label}: full {'held' if x else 'failed'}, at rest {'held' if y else 'failed'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

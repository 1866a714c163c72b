"""Grasps that hold as executed: synthesis with the execution plan, checked against MuJoCo.

For each job file (default ``bench/jobs/physical.yaml`` and ``bench/jobs/plan_second.yaml``, a
second object set the plan was not tuned on) the jobs are synthesised twice, in this process's
interpreter through the CLI (``fivehand synthesize``, all local cores):

* **checked**: the default, ``plan_check: true``: only grasps whose plan the compliant check
  predicts to hold are returned;
* **unchecked**: ``plan_check: false``: every verified grasp, each with its plan and the
  prediction, for the confusion matrix of the check against the simulation.

Every returned document is then hold-tested in MuJoCo executing its own plan (pregrasp ->
grasp -> squeeze), under fivehand's protocol (pull m|g| for 2 s, 2 cm / 15 deg, condim 3) and
under DexGraspBench's settings (pull 10 m/s^2 x m for 2 s, 5 cm / 15 deg, condim 4 with torsional
friction), on a pool of processes. Printed: hold rates (along gravity, all six directions,
precision grasps along gravity, directions; and those of the grasps whose squeeze was planned
again for fewer contacts, ``plan_contacts`` < their contacts), the confusion matrix (predicted:
every load case holds; simulated: held in all six directions), valid grasps per second of
synthesis and grasps found per attempt. Run::

    .venv/bin/python bench/bench_plan.py                      # both job sets, ~5 min on 2 cores
    .venv/bin/python bench/bench_plan.py --jobs bench/jobs/physical.yaml --out /tmp/plan
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_JOBS = (ROOT / "bench/jobs/physical.yaml", ROOT / "bench/jobs/plan_second.yaml")


def synthesize(job_file: Path, out: Path, plan_check: bool) -> dict:
    """Run ``fivehand synthesize`` on ``job_file`` (with ``plan_check``) into ``out``; wall time,
    grasps and attempts."""
    spec = yaml.safe_load(job_file.read_text())
    spec["plan_check"] = plan_check
    for o in spec["objects"]:  # mesh paths relative to the job file
        if "path" in o:
            o["path"] = str((job_file.parent / o["path"]).resolve())
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        yaml.safe_dump(spec, f)
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "fivehand", "synthesize", f.name, "--out", str(out), "--quiet"], check=True)
    wall = time.perf_counter() - t
    os.unlink(f.name)
    rows = list(csv.DictReader((out / "jobs.csv").open()))
    return {
        "wall": wall,
        "grasps": sum(int(r["n_found"]) for r in rows),
        "attempts": sum(int(r["attempts"]) for r in rows),
        "jobs": len(rows),
    }


def hold(path: str) -> dict:
    """Both hold tests of one document, executing its plan."""
    import fivehand
    from fivehand.sim import HoldProtocol, PhysicsSettings, build_scene, hold_test

    g = fivehand.Grasp.load(path)
    r = hold_test(build_scene(g))
    gn = float(np.linalg.norm(g.gravity))
    d = hold_test(build_scene(g, PhysicsSettings.dexgraspbench()), HoldProtocol.dexgraspbench(gn))
    return {
        "kind": g.kind,
        "replanned": int(g.metrics.get("plan_contacts", len(g.contacts))) < len(g.contacts),
        "predicted": bool(g.metrics["plan_holds"]),
        "n": sum(a.held for a in r.axes),
        "g": bool(r.held_gravity),
        "dn": sum(a.held for a in d.axes),
        "dg": bool(d.held_gravity),
    }


def rates(rs: list[dict], n: str = "n", g: str = "g") -> str:
    if not rs:
        return "-"
    prec = [r for r in rs if r["kind"] == "precision"]
    p = f"{100 * np.mean([r[g] for r in prec]):.0f} % of {len(prec)}" if prec else "-"
    return (
        f"gravity {100 * np.mean([r[g] for r in rs]):.0f} %, all 6 {100 * np.mean([r[n] == 6 for r in rs]):.0f} %, "
        f"precision along gravity {p}, directions {100 * np.mean([r[n] for r in rs]) / 6:.0f} %  (N = {len(rs)})"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=Path, action="append", help="job file (repeatable; default both sets)")
    ap.add_argument("--out", type=Path, default=Path(tempfile.mkdtemp(prefix="bench_plan_")))
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    args = ap.parse_args()
    for job_file in args.jobs or DEFAULT_JOBS:
        print(f"\n## {job_file.relative_to(ROOT) if job_file.is_relative_to(ROOT) else job_file}")
        runs = {}
        for check in (True, False):
            out = args.out / f"{job_file.stem}-{'checked' if check else 'unchecked'}"
            s = synthesize(job_file, out, check)
            with Pool(args.workers) as pool:
                s["holds"] = pool.map(hold, sorted(map(str, (out / "grasps").glob("*.json"))), chunksize=2)
            runs[check] = s
        for check, s in runs.items():
            label = "synthesis (plan_check: true)" if check else "synthesis, every verified grasp (plan_check: false)"
            print(
                f"{label}: {s['grasps']} grasps in {s['attempts']} attempts ({s['grasps'] / s['attempts']:.3f} "
                f"per attempt), {s['wall']:.1f} s wall ({s['grasps'] / s['wall']:.1f} valid grasps/s incl. start-up)"
            )
            print(f"  fivehand protocol:  {rates(s['holds'])}")
            print(f"  DexGraspBench:      {rates(s['holds'], 'dn', 'dg')}")
            again = [r for r in s["holds"] if r["replanned"]]
            print(f"  squeezes planned again for fewer contacts: {rates(again)}")
        hs = runs[False]["holds"]
        tp = sum(r["predicted"] and r["n"] == 6 for r in hs)
        fp = sum(r["predicted"] and r["n"] < 6 for r in hs)
        fn = sum(not r["predicted"] and r["n"] == 6 for r in hs)
        tn = sum(not r["predicted"] and r["n"] < 6 for r in hs)
        print("confusion, every verified grasp (predicted: every load case holds; MuJoCo: held in all 6):")
        print("| | MuJoCo held all 6 | MuJoCo did not |\n|---|---|---|")
        print(f"| predicted to hold | {tp} | {fp} |\n| predicted not to | {fn} | {tn} |")
        print(f"agreement {(tp + tn) / len(hs):.0%}; of those predicted to hold, {tp / max(tp + fp, 1):.0%} held all 6")
        (args.out / f"{job_file.stem}.json").write_text(json.dumps({str(k): v for k, v in runs.items()}))


if __name__ == "__main__":
    main()

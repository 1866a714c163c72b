"""Grasp types: which types the default hand synthesises on a mixed object set, at what rate and cost.

For every object of ``bench/jobs/types.yaml`` (cylinders of 2 and 6 cm diameter, a 6 cm ball, a
disk 7 cm across and 1.5 cm thick, a 5 cm cube, a pen-sized rod, the cup mesh) and every grasp
type that applies to it (``type: all``), runs ``synthesize`` for ``count`` grasps, and prints per
type: the objects tried, grasps found of wanted, grasps per attempt, seconds per grasp found, the
share of grasps that meet the type's definition re-checked from the saved document's JSON
(``tests/type_recheck.py``: link names, ``q`` by joint name, normals, yourdfpy's FK; not fivehand's
checker), and with ``--simulate`` the
share held along gravity in the MuJoCo hold test (``fivehand[sim]``). Then the types achieved.

Run: .venv/bin/python bench/bench_types.py [--count N] [--attempts N] [--simulate]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from collections import defaultdict
from dataclasses import replace
from pathlib import Path

from fivehand.batch import load_job_file
from fivehand.grasp_types import grasp_type
from fivehand.synthesis import synthesize
from fivehand.synthesis.object_model import object_model
from fivehand.synthesis.synthesize import job_grasp_types

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from type_recheck import meets_definition  # noqa: E402  (the independent re-check the tests use)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", default=str(ROOT / "bench" / "jobs" / "types.yaml"))
    ap.add_argument("--count", type=int, default=3)
    ap.add_argument("--attempts", type=int, default=150)
    ap.add_argument("--simulate", action="store_true", help="also the MuJoCo hold test along gravity")
    args = ap.parse_args(argv)
    listed = load_job_file(args.jobs)
    jobs, names = listed.jobs, listed.names
    stats: dict[str, dict] = defaultdict(lambda: defaultdict(float))
    tmp = Path(tempfile.mkdtemp())
    t_all = time.perf_counter()
    for job in jobs:
        obj = names.get(job.job_id, job.object_spec["type"])
        job = replace(job, count=args.count, max_attempts=args.attempts)
        for t in job_grasp_types(job, object_model(job.object_spec)):
            typed = replace(job, grasp_type=t.name)
            t0 = time.perf_counter()
            r = synthesize(typed)
            s = stats[t.name]
            s["seconds"] += time.perf_counter() - t0
            s["attempts"] += r.attempts
            s["wanted"] += args.count
            s["found"] += len(r.grasps)
            s.setdefault("objects", []).append(obj)
            for k, g in enumerate(r.grasps):
                path = tmp / f"{t.name}-{obj}-{k}.json"
                g.save(path)
                s["meets"] += meets_definition(json.loads(path.read_text()), t.name)
                if args.simulate:
                    from fivehand.sim import build_scene, hold_along_gravity

                    s["held"] += bool(hold_along_gravity(build_scene(g)).held)
    total = time.perf_counter() - t_all
    print(f"{'type':<20} {'feix':>4} {'objects':<34} {'found':>8} {'per attempt':>11} {'s/grasp':>8} {'meets':>6}"
          + ("  held" if args.simulate else ""))  # fmt: skip
    achieved = []
    for name, s in sorted(stats.items(), key=lambda e: grasp_type(e[0]).feix):
        found = int(s["found"])
        if found:
            achieved.append(name)
        per = s["seconds"] / found if found else float("nan")
        meets_share = f"{100 * s['meets'] / found:.0f} %" if found else "-"
        line = (
            f"{name:<20} {grasp_type(name).feix:>4} {','.join(s['objects']):<34} {found:>3}/{int(s['wanted']):<4} "
            f"{found / s['attempts']:>11.3f} {per:>8.2f} {meets_share:>6}"
        )
        if args.simulate:
            line += f"  {100 * s['held'] / found:.0f} %" if found else "  -"
        print(line)
    print(f"types achieved: {len(achieved)} of {len(stats)} tried ({', '.join(achieved)}); {total:.1f} s in all")
    return 0


if __name__ == "__main__":
    sys.exit(main())

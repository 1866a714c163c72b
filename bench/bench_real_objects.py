"""Third-party meshes nobody here made: intake, synthesis, an independent re-check, hold rates, cost.

The meshes ship with pybullet (``pybullet_data``): its ``toys/`` (a cube, a cylinder, a prism,
a concave box, a shape sorter), ``objects/mug.obj`` and a seeded sample of
``random_urdfs/*/*.obj`` (procedural objects stored as V-HACD-style sets of 2-8 convex bodies).
They are fetched at run time, ``pip download pybullet==3.2.7 --no-deps`` into ``--cache``
(default ``$XDG_CACHE_HOME/fivehand/bench`` or ``~/.cache/fivehand/bench``), never committed.
Three lumpy blobs of about 1k, 10k and 100k faces (made here from trimesh's UV sphere, seeded)
measure the cost against the face count.

Each mesh is scaled to a largest extent of 8 cm, 0.1 kg. A mesh refused at intake is retried
with ``repair: true`` when the message suggests it; a refusal is reported with its reason.
Jobs: every object x mu {0.5, 1} x {precision, power}, 2 grasps each (``max_attempts`` 100),
the default right hand, seed 0, synthesised by ``fivehand.synthesis.batch.runner.run_jobs`` on ``--workers``.

Per object it reports: faces, bodies, convexity, the intake (ok / repaired / refused), the
hold test's model (method, pieces) and the seconds to build it (once per mesh, then cached),
jobs with >= 1 grasp per kind, the independent re-check of ``bench/recheck_grasps.py``
(yourdfpy, trimesh, scipy; the object's surface from trimesh on the intake's mesh), the hold
rates (along gravity; axes of 6) and the cost of one hold test (seconds, median and max; the peak
resident memory of the process that ran them, VmHWM).
Hold tests run in a fresh (spawned) process per object, one at a time by default, the model built
afresh there; the first grasp is tested once untimed (the process's one-time set-up, reported
apart), then every grasp is timed.

Run: .venv/bin/python bench/bench_real_objects.py [--out DIR] [--cache DIR] [--workers N] [--count N]
     [--hold-workers N] [--json FILE] [--simulate] [--no-recheck]; --table FILE prints the table of a
     --json file again. --simulate synthesises with simulate: true (the hold test as the last check);
     --no-recheck skips the re-check (about 15 min on 2 cores, most of it the 100k-face blob); a
     folder's re-check is kept in its recheck.json and synthesis resumes in --out.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import resource
import subprocess
import sys
import tempfile
import time
import zipfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import recheck_grasps as rc  # noqa: E402

PYBULLET = "pybullet==3.2.7"
EXTENT = 0.08
MASS = 0.1
MU = (0.5, 1.0)
KINDS = ("precision", "power")
COUNT = 2
ATTEMPTS = 100


def cache_root(arg: str | None) -> Path:
    if arg:
        return Path(arg)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "fivehand" / "bench"


def fetch(cache: Path) -> Path:
    """The pybullet wheel in ``cache`` (downloaded once with pip)."""
    cache.mkdir(parents=True, exist_ok=True)
    wheels = sorted(cache.glob("pybullet-*.whl"))
    if not wheels:
        subprocess.run(
            [sys.executable, "-m", "pip", "download", PYBULLET, "--no-deps", "-d", str(cache), "-q"], check=True
        )
        wheels = sorted(cache.glob("pybullet-*.whl"))
    return wheels[-1]


def select(wheel: Path, cache: Path, count: int) -> list[tuple[str, Path]]:
    """(name, extracted path) of the toys, the mug and ``count`` seeded random_urdfs meshes."""
    out_dir = cache / "meshes"
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        toys = sorted(n for n in names if n.startswith("pybullet_data/toys/") and n.endswith(".obj"))
        mug = ["pybullet_data/objects/mug.obj"]
        random = sorted(n for n in names if n.startswith("pybullet_data/random_urdfs/") and n.endswith(".obj"))
        pick = sorted(np.random.default_rng(21).choice(len(random), size=count, replace=False))
        members = toys + mug + [random[i] for i in pick]
        chosen = []
        for m in members:
            target = out_dir / m
            if not target.exists():
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(z.read(m))
            chosen.append((m.split("pybullet_data/")[1].rsplit(".", 1)[0], target))
    return chosen


def blobs(folder: Path) -> list[tuple[str, Path]]:
    """Lumpy blobs of about 1k, 10k and 100k faces: a UV sphere (trimesh) with a seeded, smooth
    radius and 0.1 mm of vertex noise, 3 x 2.4 x 1.9 cm half-axes; closed and non-convex."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for faces, count in ((1_000, (16, 17)), (10_000, (50, 51)), (100_000, (158, 159))):
        path = folder / f"blob_{faces // 1000}k.stl"
        if not path.exists():
            base = trimesh.creation.uv_sphere(radius=1.0, count=list(count))
            base = trimesh.Trimesh(base.vertices, base.faces, process=True)  # the seam welded first
            d = base.vertices / np.linalg.norm(base.vertices, axis=1, keepdims=True)
            rng = np.random.default_rng(faces)
            r = 0.03 * (1 + 0.25 * np.sin(3 * d[:, 0] + 0.5) * np.cos(2 * d[:, 1]) + 0.12 * np.sin(5 * d[:, 2] + 1))
            v = d * r[:, None] * [1.2, 1.0, 0.8] + rng.normal(0, 1e-4, size=d.shape)
            trimesh.Trimesh(v, base.faces, process=False).export(path)
        out.append((f"blob {faces // 1000}k", path))
    return out


def intake(name: str, path: Path) -> dict:
    """The object spec for ``path`` (scale to EXTENT, repair when suggested), or the refusal."""
    from fivehand._util.errors import ObjectError
    from fivehand.objects import load_mesh

    raw = trimesh.load(str(path), force="mesh", process=False)
    scale = float(f"{EXTENT / float(np.max(np.ptp(raw.vertices, axis=0))):.6g}")
    spec = {"name": name, "type": "mesh", "path": str(path), "scale": scale, "mass": MASS}
    row = {"name": name, "faces": len(raw.faces), "spec": spec, "intake": "ok"}
    try:
        obj = load_mesh(path, scale=scale, mass=MASS)
    except ObjectError as exc:
        if "repair: true" not in exc.reason:
            row.update(intake="refused", reason=exc.reason)
            return row
        try:
            obj = load_mesh(path, scale=scale, mass=MASS, repair=True)
        except ObjectError as exc2:
            row.update(intake="refused", reason=exc2.reason)
            return row
        spec["repair"] = True
        row.update(intake="repaired", repairs=list(obj.repairs))
    row.update(bodies=len(obj.bodies), convex=bool(obj.is_convex))
    return row


def synthesize(rows: list[dict], out: Path, workers: int, simulate: bool = False) -> dict:
    """Run the jobs; returns {object name: [(kind, mu, job dict, [grasp dicts])]} and the seconds."""
    import yaml

    from fivehand.synthesis.batch import load_job_file
    from fivehand.synthesis.batch.runner import run_jobs

    objects = [r["spec"] for r in rows if r["intake"] != "refused"]
    jobfile = out / ("real_objects_simulate.yaml" if simulate else "real_objects.yaml")
    jobfile.write_text(
        yaml.safe_dump(
            {
                "objects": objects,
                "mu": list(MU),
                "seed": 0,
                "simulate": simulate,
                "grasps": [{"kind": k, "count": COUNT, "max_attempts": ATTEMPTS} for k in KINDS],
            },
            sort_keys=False,
        )
    )
    folder = out / ("synthesis_simulate" if simulate else "synthesis")
    t0 = time.perf_counter()
    jobs = load_job_file(jobfile)
    run_jobs(jobs, folder, workers=workers, progress=False, resume=folder.exists())
    return {"seconds": time.perf_counter() - t0, "folder": folder}


def peak_mb() -> float:
    """This process's peak resident memory [MB]: VmHWM (its own address space: after a spawn's exec
    it starts afresh, unlike ru_maxrss, which Linux carries over fork and exec from the parent)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def hold_object(args) -> dict:
    """In a fresh process: build the object's hold-test model, then hold-test its grasps."""
    paths, cache = args
    os.environ["FIVEHAND_CACHE_DIR"] = cache
    from fivehand import Grasp
    from fivehand.sim import hold_test
    from fivehand.sim.pieces import sim_model

    grasps = [Grasp.load(p) for p in paths]
    base = peak_mb()
    out = {"base_mb": base, "tests": []}
    if not grasps:
        return out
    t0 = time.perf_counter()
    model = sim_model(grasps[0].rigid_object)
    out.update(
        model_s=time.perf_counter() - t0,
        method=model.method,
        pieces=len(model.pieces),
        slivers=model.slivers_merged + model.slivers_dropped,
    )
    out["base_mb"] = peak_mb()
    t0 = time.perf_counter()
    hold_test(grasps[0])  # once untimed: the process's one-time set-up (the hand's model, MuJoCo)
    out["first_s"] = time.perf_counter() - t0
    for g in grasps:
        t0 = time.perf_counter()
        try:
            r = hold_test(g)
            rec = {"kind": g.kind, "gravity": bool(r.held_gravity), "axes": int(r.hold_count)}
        except Exception as exc:  # noqa: BLE001 - a crash is what this bench counts
            rec = {"kind": g.kind, "crash": f"{type(exc).__name__}: {exc}"}
        rec["seconds"] = time.perf_counter() - t0
        rec["rss_mb"] = peak_mb()
        out["tests"].append(rec)
    return out


def recheck_all(folder: Path, specs: dict) -> dict:
    """{object name: (grasps passing every re-check row, grasps)} by bench/recheck_grasps.py."""
    from fivehand.objects import make_object

    names = rc.names_of(folder)
    hand, objs, out = None, {}, {}
    for job, grasp, q, _rank, job_id in rc.load_results(folder):
        name = names.get(job_id)
        if hand is None:
            hand = rc.hand_model(job["hand"])
        if name not in objs:
            o = make_object(specs[name])  # the intake's surface (a union of bodies, a repair), by trimesh
            mesh = trimesh.Trimesh(o.vertices, o.faces, process=False)
            objs[name] = rc.PolyObj(mesh.vertices, mesh.center_mass) if mesh.is_convex else rc.MeshObj(mesh)
        r = rc.recheck(hand, objs[name], grasp, q, job)
        ok = all(bool(r[key]) for key, _ in rc.ROWS)
        passed, total = out.get(name, (0, 0))
        out[name] = (passed + ok, total + 1)
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="results folder (default: a temporary one)")
    ap.add_argument("--cache", help="where the pybullet wheel and its meshes are kept")
    ap.add_argument("--workers", type=int, default=2, help="synthesis processes")
    ap.add_argument(
        "--hold-workers", type=int, default=1, help="hold-test processes (default 1: the cost is per test on one core)"
    )
    ap.add_argument("--count", type=int, default=10, help="random_urdfs meshes sampled")
    ap.add_argument("--json", help="write the per-object records here")
    ap.add_argument(
        "--simulate",
        action="store_true",
        help="synthesise with simulate: true (the hold test as the last check) instead",
    )
    ap.add_argument("--no-recheck", action="store_true", help="skip the independent re-check (slow)")
    ap.add_argument("--table", help="print the table of a --json file written before, and run nothing")
    args = ap.parse_args(argv)
    if args.table:
        saved = json.loads(Path(args.table).read_text())
        if isinstance(saved, list):  # the first layout: the records alone
            saved = {"objects": saved, "synthesis_seconds": float("nan")}
        table(saved["objects"], saved["synthesis_seconds"])
        return
    out = Path(args.out or tempfile.mkdtemp(prefix="real_objects_"))
    out.mkdir(parents=True, exist_ok=True)
    cache = cache_root(args.cache)
    wheel = fetch(cache)
    meshes = select(wheel, cache, args.count) + blobs(out / "blobs")
    rows = [intake(name, path) for name, path in meshes]
    run = synthesize(rows, out, args.workers, args.simulate)
    folder = run["folder"]
    by_object: dict[str, dict] = {r["name"]: r for r in rows}
    names = rc.names_of(folder)
    docs: dict[str, list[str]] = {}
    for path in sorted((folder / "jobs").glob("*.json")):
        result = json.loads(path.read_text())
        name = names[result["job_id"]]
        kind = result["job"]["kind"]
        found = len(result["grasps"])
        rec = by_object[name].setdefault("found", {k: [0, 0] for k in KINDS})
        rec[kind][0] += found > 0
        rec[kind][1] += 1
        docs.setdefault(name, []).extend(
            str(folder / "grasps" / f"{result['job_id']}-{k}.json") for k in range(1, found + 1)
        )
    model_cache = str(out / "sim_cache")
    names_with = [n for n in by_object if by_object[n]["intake"] != "refused"]
    # spawned, not forked: a fresh address space, whose peak (VmHWM) is its own
    with ProcessPoolExecutor(
        max_workers=args.hold_workers, max_tasks_per_child=1, mp_context=multiprocessing.get_context("spawn")
    ) as pool:
        holds = dict(
            zip(names_with, pool.map(hold_object, [(docs.get(n, []), model_cache) for n in names_with]), strict=False)
        )
    saved = folder / "recheck.json"  # the re-check is the slow part (trimesh on every hand point): kept
    if args.no_recheck:
        checks = {}
    elif saved.exists():
        checks = {k: tuple(v) for k, v in json.loads(saved.read_text()).items()}
    else:
        checks = recheck_all(
            folder,
            {r["name"]: {k: v for k, v in r["spec"].items() if k != "name"} for r in rows if r["intake"] != "refused"},
        )
        saved.write_text(json.dumps(checks))
    for n, h in holds.items():
        by_object[n]["hold"] = h
        by_object[n]["recheck"] = checks.get(n, (0, 0))
    table(list(by_object.values()), run["seconds"])
    if args.json:
        Path(args.json).write_text(
            json.dumps(
                {"synthesis_seconds": run["seconds"], "objects": list(by_object.values())}, indent=1, default=str
            )
        )


def table(rows: list[dict], seconds: float) -> None:
    print(f"\nsynthesis: {seconds:.0f} s\n")
    print(
        "| object | faces | bodies | convex | intake | model (pieces, s) | precision jobs | power jobs | "
        "re-check | held along gravity | axes held | hold test s (median, max) | process peak RSS MB |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    all_s, all_rss, all_model, all_first = [], [], [], []
    tot = {"jobs": 0, "jobs_ok": 0, "chk": 0, "chk_n": 0, "g": 0, "a": 0, "n": 0, "crash": 0}
    for r in rows:
        if r["intake"] == "refused":
            print(f"| {r['name']} | {r['faces']} | | | refused: {r['reason']} | | | | | | | | |")
            continue
        h = r.get("hold", {})
        tests = [t for t in h.get("tests", []) if "crash" not in t]
        crashes = sum("crash" in t for t in h.get("tests", []))
        f = r.get("found", {k: [0, 0] for k in KINDS})
        chk = r.get("recheck", (0, 0))
        g = sum(t["gravity"] for t in tests)
        a = sum(t["axes"] for t in tests)
        secs = [t["seconds"] for t in h.get("tests", [])]
        sec = max(secs, default=0.0)
        med = float(np.median(secs)) if secs else 0.0
        rss = max((t["rss_mb"] for t in h.get("tests", [])), default=0.0)
        intake = r["intake"] + (f" ({'; '.join(r['repairs'])})" if r.get("repairs") else "")
        model = f"{h.get('method', '-')} {h.get('pieces', '-')}, {h.get('model_s', 0):.1f}"
        print(
            f"| {r['name']} | {r['faces']} | {r.get('bodies')} | {'yes' if r.get('convex') else 'no'} | {intake} | "
            f"{model} | {f['precision'][0]}/{f['precision'][1]} | {f['power'][0]}/{f['power'][1]} | "
            f"{chk[0]}/{chk[1]} | {g}/{len(tests)} | {a}/{6 * len(tests)} | {med:.2f}, {sec:.2f} | "
            f"{rss:.0f}" + (f" {crashes} crashed" if crashes else "") + " |"
        )
        tot["jobs"] += f["precision"][1] + f["power"][1]
        tot["jobs_ok"] += f["precision"][0] + f["power"][0]
        tot["chk"] += chk[0]
        tot["chk_n"] += chk[1]
        tot["g"] += g
        tot["a"] += a
        tot["n"] += len(tests)
        tot["crash"] += crashes
        all_s += secs
        if secs:
            all_rss.append(rss)
        if "model_s" in h:
            all_model.append(h["model_s"])
        if "first_s" in h:
            all_first.append(h["first_s"])
    n = max(tot["n"], 1)
    print(
        f"\njobs with >= 1 grasp: {tot['jobs_ok']}/{tot['jobs']}; re-check: {tot['chk']}/{tot['chk_n']} grasps pass "
        f"every row; held along gravity {tot['g']}/{tot['n']} ({100 * tot['g'] / n:.0f} %), axes "
        f"{tot['a']}/{6 * tot['n']} ({100 * tot['a'] / (6 * n):.0f} %); hold tests crashed: {tot['crash']}"
    )
    if all_s:
        print(
            f"hold test: median {np.median(all_s):.2f} s, max {max(all_s):.2f} s over {len(all_s)} tests; "
            f"peak RSS of the process (Python, fivehand, MuJoCo, the model's build, every test): median "
            f"{np.median(all_rss):.0f} MB, max {max(all_rss):.0f} MB; "
            f"model built once per mesh: median {np.median(all_model):.1f} s, "
            f"max {max(all_model):.1f} s"
            + (
                f"; a process's first test (its one-time set-up): median "
                f"{np.median(all_first):.2f} s, max {max(all_first):.2f} s"
                if all_first
                else ""
            )
        )


if __name__ == "__main__":
    main()

"""`fivehand design` end to end on a tiny sweep (2 percentile hands x 1 object x 3 seeds): its rows against
single `synthesize` runs with the same seeds, design.csv against pandas over seeds.csv, a kill with SIGKILL and
--resume, the same rows from a Dask cluster, a per-grasp metric hook, and the optimiser against a known optimum."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import design_fakes
import numpy as np
import pandas as pd
import pytest
import yaml
from processes import group_gone

from fivehand.cli import main
from fivehand.design import load_sweep
from fivehand.design.grasp_metrics import RESULT_METRICS, GraspMetric, run_values
from fivehand.design.optimize import optimize_design
from fivehand.design.table import pareto_front
from fivehand.synthesis import synthesize

SWEEP = {
    "hands": {"percentiles": {"sex": ["female", "male"], "p": [50]}},
    "objects": [{"name": "rectangle", "type": "box", "size": [0.10, 0.05, 0.03], "mass": 0.1}],
    "mu": 0.5,
    "grasps": {"kind": "any", "count": 2, "max_attempts": 15},
    "kinematics": {"grid": 3},
}
#: Force-QP digits vary between processes (tests/test_batch_e2e.py); everything else must match exactly.
RTOL, ATOL = 1e-9, 1e-9
VOLATILE = ("seconds",)


def write(path: Path, data) -> Path:
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    root = tmp_path_factory.mktemp("design")
    sweep = write(root / "sweep.yaml", SWEEP)
    out = root / "out"
    assert main(["design", str(sweep), "--out", str(out), "--workers", "2", "--quiet"]) == 0
    return sweep, out


def numeric_equal(a: pd.DataFrame, b: pd.DataFrame) -> None:
    assert list(a.columns) == list(b.columns) and len(a) == len(b)
    for name in a.columns:
        if name in VOLATILE:
            continue
        # (a column such as `reason` is all-NaN, hence float, in a table whose other rows were dropped)
        if pd.api.types.is_numeric_dtype(a[name]) and pd.api.types.is_numeric_dtype(b[name]):
            np.testing.assert_allclose(a[name], b[name], rtol=RTOL, atol=ATOL, err_msg=name)
        else:
            assert (
                a[name]
                .astype(object)
                .where(a[name].notna(), "")
                .astype(str)
                .equals(b[name].astype(object).where(b[name].notna(), "").astype(str))
            ), name


def test_rows_equal_single_synthesize_runs_with_the_same_seed(run):
    path, out = run
    sweep = load_sweep(path)
    seeds = pd.read_csv(out / "seeds.csv")
    assert len(seeds) == 2 * 1 * 1 * 3 and sorted(seeds["seed"].unique()) == [0, 1, 2]  # 3 seeds by default
    for hand, _name, _, _mu, seed, job in sweep.cells():
        row = seeds[(seeds.label == hand.label) & (seeds.seed == seed)].iloc[0]
        alone = synthesize(job)  # the function itself, here, with the same seed
        assert row["job_id"] == job.job_id and row["attempts"] == alone.attempts
        assert row["found"] == len(alone.grasps)
        for metric, value in run_values(alone).items():
            if math.isnan(value):
                assert math.isnan(row[metric]), metric
            else:
                assert row[metric] == pytest.approx(value, rel=RTOL, abs=ATOL), metric
        stored = json.loads((out / "synthesis" / "jobs" / f"{job.job_id}.json").read_text())
        assert [g["q"] for g in stored["grasps"]] == [g.to_dict()["q"] for g in alone.grasps]


def test_design_table_is_the_spread_over_seeds(run):
    path, out = run
    design, seeds = pd.read_csv(out / "design.csv"), pd.read_csv(out / "seeds.csv")
    assert len(design) == 2 and set(design.label) == {"female-p50", "male-p50"} and (design.n_seeds == 3).all()
    by = seeds.groupby("label")
    for metric in RESULT_METRICS:
        for label, row in design.set_index("label").iterrows():
            x = by.get_group(label)[metric].dropna()
            assert row[f"{metric}_n"] == len(x)
            if len(x):
                assert row[f"{metric}_mean"] == pytest.approx(x.mean(), rel=1e-12)
                assert row[f"{metric}_min"] == x.min() and row[f"{metric}_max"] == x.max()
            if len(x) > 1:
                assert row[f"{metric}_std"] == pytest.approx(x.std(ddof=1), rel=1e-9, abs=1e-15)
    for _, row in design.iterrows():  # the kinematic columns are the hand's file
        kin = json.loads((out / "hands" / f"{row['hand_id']}.json").read_text())
        assert row["mass_kg"] == pytest.approx(kin["mass_kg"]) and row["kapandji_score"] == kin["kapandji_score"]
        assert row["kapandji_pattern"] == kin["kapandji_pattern"] and len(row["kapandji_pattern"]) == 10  # a string
        assert row["hl"] == kin["hand"]["hl"] and row["ratio"] == pytest.approx(kin["hand"]["hb"] / kin["hand"]["hl"])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["complete"] and summary["pareto"]["metrics"] == ["mass_kg", "success_rate"]
    points = {r.label: (r.mass_kg, by.get_group(r.label)["success_rate"].mean()) for r in design.itertuples()}
    assert summary["pareto"]["front"] == pareto_front(points, ("min", "max"))
    lightest = design.loc[design.mass_kg.idxmin(), "label"]
    assert summary["best"]["mass_kg"]["label"] == lightest == "female-p50"
    figures = sorted(p.name for p in (out / "figures").glob("*.png"))
    assert "pareto.png" in figures and "heatmap-success_rate.png" in figures and "heatmap-kapandji_score.png" in figures
    assert not list(out.rglob("*.tmp"))


def test_a_folder_is_refused_without_resume_and_for_another_sweep(run, tmp_path, capsys):
    path, out = run
    assert main(["design", str(path), "--out", str(out), "--quiet"]) == 2
    assert "already holds a design study: pass --resume" in capsys.readouterr().err
    other = write(tmp_path / "other.yaml", {**SWEEP, "seeds": 2})
    assert main(["design", str(other), "--out", str(out), "--resume", "--quiet"]) == 2
    assert "holds the results of another sweep" in capsys.readouterr().err


def _finished(out: Path) -> dict[str, bytes]:
    files = list((out / "hands").glob("*.json")) + list((out / "synthesis" / "jobs").glob("*.json"))
    return {str(p.relative_to(out)): p.read_bytes() for p in files}


def test_a_killed_sweep_loses_no_finished_hand_and_resumes_to_the_same_rows(run, tmp_path):
    path, clean = run
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "fivehand",
        "design",
        str(path),
        "--out",
        str(out),
        "--workers",
        "2",
        "--quiet",
        "--no-figures",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while len(_finished(out)) < 2:
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.02)
        os.kill(proc.pid, signal.SIGKILL)  # the main process only: its workers must die with it
        proc.wait(timeout=10)
        assert group_gone(proc.pid), "worker processes outlived the killed sweep"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    before = _finished(out)
    assert 2 <= len(before) < 8, sorted(before)  # 2 hands + 6 runs
    loud = [c for c in cmd if c != "--quiet"]  # --quiet leaves the 'wrote DIR/: ...' summary out
    done = subprocess.run([*loud, "--resume"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "finished before" in done.stderr
    after = _finished(out)
    assert len(after) == 8 and all(after[k] == v for k, v in before.items())  # none lost, none rewritten
    numeric_equal(pd.read_csv(out / "seeds.csv"), pd.read_csv(clean / "seeds.csv"))
    numeric_equal(pd.read_csv(out / "design.csv"), pd.read_csv(clean / "design.csv"))


def test_a_dask_cluster_gives_the_local_rows(run, tmp_path):
    import distributed

    path, clean = run
    male = write(tmp_path / "male.yaml", {**SWEEP, "hands": {"percentiles": {"sex": ["male"], "p": [50]}}})
    out = tmp_path / "dask"
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        assert (
            main(
                [
                    "design",
                    str(male),
                    "--out",
                    str(out),
                    "--scheduler",
                    cluster.scheduler_address,
                    "--no-figures",
                    "--quiet",
                ]
            )
            == 0
        )
    local = pd.read_csv(clean / "seeds.csv")
    numeric_equal(pd.read_csv(out / "seeds.csv"), local[local.label == "male-p50"].reset_index(drop=True))


def test_a_per_grasp_metric_runs_in_the_workers_and_fills_its_column(tmp_path, monkeypatch, capsys):
    from fivehand.design import grasp_metrics

    metric = GraspMetric("contacts", "", "max", "contacts of each grasp", "design_fakes:contact_count", reduce="mean")
    monkeypatch.setitem(grasp_metrics.GRASP_METRICS, "contacts", metric)
    path = write(
        tmp_path / "hook.yaml",
        {
            **SWEEP,
            "hands": {"explicit": [{"hl": 0.19, "hb": 0.09}]},
            "seeds": [0],  # a seed whose 15 attempts find grasps (the hook needs at least one)
            "kinematics": {"grid": 2},
            "grasp_metrics": ["contacts"],
        },
    )
    out = tmp_path / "out"
    assert main(["design", str(path), "--out", str(out), "--workers", "1", "--no-figures", "--quiet"]) == 0
    grasps = pd.read_csv(out / "synthesis" / "results.csv")
    assert len(grasps) >= 1 and (grasps["contacts"] == grasps["n_contacts"]).all()
    seeds = pd.read_csv(out / "seeds.csv")
    assert seeds["contacts"].iloc[0] == pytest.approx(grasps["n_contacts"].mean())
    assert "contacts_mean" in pd.read_csv(out / "design.csv").columns
    # a hook whose code has not landed (as hold_rate until issue 9) says so, before any work
    monkeypatch.setitem(
        grasp_metrics.GRASP_METRICS,
        "future",
        GraspMetric("future", "", "max", "not yet", None, source="issue 99, fivehand.future"),
    )
    waiting = write(tmp_path / "wait.yaml", {**SWEEP, "grasp_metrics": ["future"]})
    assert main(["design", str(waiting), "--out", str(tmp_path / "w"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "grasp_metrics[0]" in err and "not available yet (issue 99" in err and not (tmp_path / "w").exists()
    # a hook that names a module that does not import
    monkeypatch.setitem(
        grasp_metrics.GRASP_METRICS,
        "future",
        GraspMetric("future", "", "max", "not yet", "fivehand.nowhere:fn", source="issue 99"),
    )
    assert main(["design", str(waiting), "--out", str(tmp_path / "w"), "--quiet"]) == 2
    assert "needs fivehand.nowhere:fn (issue 99), which cannot be imported" in capsys.readouterr().err


def _optimizer_sweep(tmp_path, rounds=1):
    return load_sweep(
        write(
            tmp_path / "opt.yaml",
            {**SWEEP, "optimize": {"hl": [0.17, 0.21], "ratio": [0.42, 0.48], "rounds": rounds, "points": 3}},
        )
    )


def test_the_optimiser_finds_a_known_optimum_beyond_the_noise(tmp_path):
    """epsilon = 0.1 - 10 (HL - 0.19)^2 - (HB/HL - 0.45)^2 for every seed: the first grid holds the peak, so
    it is the best design; it beats the 50th-percentile man (0.193, 0.456) by exactly the difference of the
    formula, with no noise."""
    sweep = _optimizer_sweep(tmp_path)
    r = optimize_design(
        sweep, "best_epsilon", tmp_path / "out", workers=2, progress=False, synthesize_fn=design_fakes.peaked
    )
    assert (r.best.hl, r.best.ratio) == design_fakes.PEAK
    ref = design_fakes.peak_value(0.193, 0.088 / 0.193)
    assert r.comparison.difference == pytest.approx(design_fakes.peak_value(*design_fakes.PEAK) - ref, rel=1e-9)
    assert r.comparison.seeds == (1000, 1001, 1002) and not r.comparison.within_noise
    assert "beyond the seed noise" in r.verdict
    assert len(r.evaluations) == 9 + 8  # a 3 x 3 grid, then one around the peak sharing its centre
    saved = json.loads((tmp_path / "out" / "optimize.json").read_text())
    assert saved["best"]["hl"] == 0.19 and saved["comparison"]["within_noise"] is False
    assert (tmp_path / "out" / "optimize.png").stat().st_size > 0


def test_the_optimiser_says_when_the_difference_is_within_the_noise(tmp_path):
    """The same formula plus noise of std 0.05 per (seed, hand): the 1e-4 difference drowns."""
    from dataclasses import replace

    sweep = _optimizer_sweep(tmp_path)
    sweep = replace(sweep, optimize=replace(sweep.optimize, rounds=0))
    r = optimize_design(
        sweep, "best_epsilon", tmp_path / "out", workers=2, progress=False, synthesize_fn=design_fakes.noisy
    )
    c = r.comparison
    d = [b - a for a, b in zip(c.reference, c.best, strict=False)]
    from scipy import stats

    half = stats.t.ppf(0.975, 2) * np.std(d, ddof=1) / np.sqrt(3)
    assert c.difference == pytest.approx(np.mean(d)) and c.ci == pytest.approx((np.mean(d) - half, np.mean(d) + half))
    assert c.within_noise and "within the seed noise" in r.verdict


def test_the_report_has_a_design_section(run, tmp_path, capsys):
    _, out = run
    report = tmp_path / "report"
    assert main(["report", "--out", str(report), "--no-figures", "--design", str(out)]) == 0
    page = (report / "index.html").read_text()
    summary = json.loads((out / "summary.json").read_text())
    assert "<h2>Design study</h2>" in page
    for hand in summary["hands"]:
        star = " ★" if hand["label"] in summary["pareto"]["front"] else ""
        assert f"<td>{hand['label']}{star}</td>" in page
    for name in ("pareto.png", "heatmap-success_rate.png"):
        assert (
            f"src='design/{name}'" in page
            and (report / "design" / name).read_bytes() == (out / "figures" / name).read_bytes()
        )
    assert main(["report", "--out", str(tmp_path / "bad"), "--no-figures", "--design", str(tmp_path)]) == 2
    assert "is not a finished fivehand design folder" in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()

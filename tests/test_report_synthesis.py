"""The demo report summarises a synthesis run: best grasp per job, 3-D view of the best one."""

import csv
import html
import subprocess
import sys

import pytest

import fivehand
from fivehand._util.atomic import OutputError
from fivehand.report import best_grasps, job_rows, write_report
from fivehand.synthesis import SynthesisJob
from fivehand.synthesis.batch.runner import run_jobs


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    out = tmp_path_factory.mktemp("synthesis")
    hand = fivehand.HandParameters()
    jobs = [
        SynthesisJob(
            hand,
            {"type": "sphere", "radius": 0.03, "mass": 0.1},
            mu=0.8,
            kind=kind,
            n_grasps=2,
            seed=3,
            max_attempts=60,
        )
        for kind in ("precision", "power")
    ]
    jobs.append(SynthesisJob(hand, {"type": "box", "size": [0.3, 0.3, 0.3], "mass": 0.5}, mu=0.8))  # no grasp
    run_jobs(jobs, out, workers=1, progress=False)
    return out


def test_best_grasps_are_the_rank_one_rows_best_first(results):
    with open(results / "results.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    best = best_grasps(results)
    assert best and all(r["rank"] == "1" for r in best)
    assert len(best) == len({r["job_id"] for r in rows})
    scores = [float(r["score"]) for r in best]
    assert scores == sorted(scores, reverse=True)


def test_report_shows_the_table_and_the_best_grasp(results, tmp_path):
    index = write_report(tmp_path / "rep", figures=False, synthesis=results)
    page = index.read_text()
    assert "<h2>Grasp synthesis</h2>" in page
    best = best_grasps(results)[0]
    assert f"{float(best['epsilon']):.3f}" in page and html.escape(best["object"]) in page
    view = (tmp_path / "rep" / "best_grasp.html").read_text()
    assert "<script" in view and 'src="http' not in view  # self-contained
    assert "best_grasp.html" in page


def test_report_lists_every_job_with_the_reason_when_it_has_no_grasp(results, tmp_path):
    with open(results / "jobs.csv", newline="") as fh:
        jobs = list(csv.DictReader(fh))
    rows = job_rows(results)
    assert [r["job_id"] for r in rows if "rank" in r] == [r["job_id"] for r in best_grasps(results)]
    assert sorted(r["job_id"] for r in rows) == sorted(j["job_id"] for j in jobs) and len(rows) == 3
    (crate,) = [r for r in rows if "rank" not in r]
    assert crate["object_type"] == "box" and "pad gap" in crate["reason"]
    page = write_report(tmp_path / "rep", figures=False, synthesis=results).read_text()
    section = page[page.index("<h2>Grasp synthesis</h2>") :]
    section = section[: section.index("</table>")]
    assert section.count("<tr") == 1 + 3  # header and one row per job
    assert f"no grasp: {html.escape(crate['reason'])}" in page and "1 of 3 jobs found none" in page


def test_missing_results_is_a_clear_error(tmp_path):
    with pytest.raises(OutputError, match="results.csv"):
        best_grasps(tmp_path)
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "fivehand",
            "report",
            "--out",
            str(tmp_path / "r"),
            "--no-figures",
            "--synthesis",
            str(tmp_path / "none"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()

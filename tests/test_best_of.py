"""``best_of``: the best ``count`` grasps of a larger search (issue 25's example: power grasps of a
3 cm ball, mu 0.8, seed 0; stopping at 2 gives best epsilon 0.329, the best of 10 gives 0.617,
with the power generator's thumb pre-shaped abducted; 0.568 before)."""

from __future__ import annotations

import pytest

import fivehand
from fivehand._util.errors import InvalidParameter
from fivehand.design.grasp_metrics import success_rate
from fivehand.synthesis.batch.jobfile import JobFileError, expand_jobs

BALL = {"type": "sphere", "radius": 0.03, "mass": 0.1}


def _run(**kw):
    # the numbers are those of the verified grasps: without the execution plan's check
    job = fivehand.SynthesisJob(
        fivehand.HandParameters(), BALL, mu=0.8, kind="power", seed=0, max_attempts=200, plan_check=False, **kw
    )
    return fivehand.synthesize(job)


@pytest.fixture(scope="module")
def runs():
    return _run(n_grasps=2), _run(n_grasps=10), _run(n_grasps=2, best_of=10)


def test_count_alone_stops_at_count(runs):
    stop, _, _ = runs
    assert stop.attempts == 3 and len(stop.grasps) == 2
    assert stop.grasps[0].metrics["epsilon"] == pytest.approx(0.329, abs=5e-4)


def test_best_of_returns_the_best_count_of_the_larger_search(runs):
    _, ten, best = runs
    assert best.attempts == ten.attempts == 12
    assert len(best.grasps) == 2 and best.n_verified == 10
    assert best.grasps[0].metrics["epsilon"] == pytest.approx(0.617, abs=5e-4)
    # the same candidates (attempt k draws from default_rng([seed, k])): the first two of the ten, by score
    assert [(g.provenance["attempt"], g.metrics) for g in best.grasps] == [
        (g.provenance["attempt"], g.metrics) for g in ten.grasps[:2]
    ]
    assert best.reason is None


def test_success_rate_means_the_same_with_or_without_best_of(runs):
    _, ten, best = runs
    assert success_rate(best) == success_rate(ten) == pytest.approx(10 / 12)


def test_best_of_leaves_the_ids_of_jobs_without_it_alone():
    job = fivehand.SynthesisJob(fivehand.HandParameters(), BALL, mu=0.8)
    assert "best_of" not in job.to_dict()
    with_it = fivehand.SynthesisJob(fivehand.HandParameters(), BALL, mu=0.8, best_of=50)
    assert with_it.job_id != job.job_id
    assert fivehand.SynthesisJob.from_dict(with_it.to_dict()) == with_it


def test_best_of_below_count_is_refused():
    with pytest.raises(InvalidParameter, match=r"best_of=3 is invalid: allowed an integer in \[5, 10000000\]"):
        fivehand.SynthesisJob(fivehand.HandParameters(), BALL, mu=0.8, n_grasps=5, best_of=3)
    with pytest.raises(JobFileError, match=r"best_of >= count \(5\)"):
        expand_jobs({"objects": [BALL], "mu": 0.5, "grasps": {"count": 5, "best_of": 3}}, "jobs.yaml")


def test_job_files_pass_best_of_to_the_jobs():
    jobs = expand_jobs(
        {"objects": [BALL], "mu": 0.5, "grasps": [{"count": 2, "best_of": 20, "max_attempts": 40}, {"count": 2}]},
        "jobs.yaml",
    ).jobs
    assert [j.best_of for j in jobs] == [20, None]

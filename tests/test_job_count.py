"""``SynthesisJob.count`` (a job file's ``grasps.count``) and ``n_grasps``, its former name."""

import pickle
from dataclasses import replace

import pytest

from fivehand import HandParameters, SynthesisJob

BALL = {"type": "sphere", "radius": 0.03, "mass": 0.1}


def test_count_and_its_former_name_make_the_same_job():
    new = SynthesisJob(HandParameters(), BALL, mu=0.5, count=3)
    old = SynthesisJob(HandParameters(), BALL, mu=0.5, n_grasps=3)
    assert new == old and new.job_id == old.job_id
    assert new.count == new.n_grasps == 3
    assert SynthesisJob(HandParameters(), BALL, 0.5, "any", 3) == new
    assert replace(new, count=4).n_grasps == 4
    assert pickle.loads(pickle.dumps(new)) == new


def test_the_job_dict_keeps_n_grasps_so_job_ids_stay():
    job = SynthesisJob(HandParameters(), BALL, mu=0.5, count=2)
    d = job.to_dict()
    assert d["n_grasps"] == 2 and "count" not in d
    assert SynthesisJob.from_dict(d) == job


def test_count_is_given_once():
    with pytest.raises(TypeError, match="not both"):
        SynthesisJob(HandParameters(), BALL, mu=0.5, count=2, n_grasps=3)

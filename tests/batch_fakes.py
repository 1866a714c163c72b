"""A stand-in synthesiser for testing the batch runner's mechanics only (kill, resume, atomicity).

``fake_synthesize(job)`` returns ``min(job.n_grasps, 3)`` grasps at the open
hand (q = 0 is within every joint limit) with metrics made from the job's
fields, after sleeping ``job.max_attempts`` milliseconds (the delay knob of
these tests), and, with :data:`GATE_ENV` set, after the gate opens. A job with ``mu == 0``
raises, to test failed jobs.
"""

from __future__ import annotations

import os
import time

import numpy as np

from fivehand.document.grasp import Grasp, GraspContact
from fivehand.synthesis.job import SynthesisJob, SynthesisResult

#: With this environment variable naming a folder, the first job to start finishes at once and
#: every other one waits until the file ``open`` appears in that folder (at most GATE_TIMEOUT s):
#: a test can interrupt a run while jobs are certainly left, whatever the machine's load.
GATE_ENV = "FIVEHAND_FAKE_GATE"
GATE_TIMEOUT = 120.0


def _wait_at_gate() -> None:
    gate = os.environ.get(GATE_ENV)
    if not gate:
        return
    try:
        os.close(os.open(os.path.join(gate, "first"), os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        return  # the first job through
    except FileExistsError:
        pass
    deadline = time.monotonic() + GATE_TIMEOUT
    while not os.path.exists(os.path.join(gate, "open")) and time.monotonic() < deadline:
        time.sleep(0.01)


def fake_synthesize(job: SynthesisJob) -> SynthesisResult:
    _wait_at_gate()
    time.sleep(job.max_attempts / 1000)
    if job.mu == 0:
        raise RuntimeError("fake failure for mu = 0")
    r = float(job.object_spec.get("radius", 0.03))
    centre = np.array([0.12, 0.0, -0.05])
    grasps = []
    for k in range(min(job.n_grasps, 3)):
        contacts = tuple(
            GraspContact(link, centre + r * np.array([0.0, s, 0.0]), np.array([0.0, -s, 0.0]), np.array([0.0, -s, 1.0]))
            for link, s in (("thumb_tip", 1.0), ("index_tip", -1.0))
        )
        pose = np.eye(4)
        pose[:3, 3] = centre
        metrics = {
            "score": job.mu / (k + 1),
            "epsilon": 0.1 * job.mu / (k + 1),
            "force_closure": 1,
            "total_normal_force": 2.0 + k,
            "equilibrium_residual": 1e-12,
            "max_gap": 1e-4,
            "max_penetration": 2e-4,
            "max_torque_ratio": 0.5,
            "n_contacts": 2,
            "fake_rank": k,
        }
        grasps.append(
            Grasp(
                contacts=contacts,
                hand=job.hand,
                q=np.zeros(25),
                object=job.object_spec,
                object_pose=pose,
                mu=job.mu,
                kind="precision",
                metrics=metrics,
            )
        )
    reason = None if len(grasps) == job.n_grasps else "the fake makes at most 3 grasps"
    return SynthesisResult(
        job, tuple(grasps), attempts=10 * (len(grasps) + 1), seconds=job.max_attempts / 1000, reason=reason
    )


def wrong_result(job: SynthesisJob):
    """Returns something that is not this job's result."""
    return {"job": job.job_id}


def fake_hold_test(task) -> dict:
    """A stand-in for ``fivehand.synthesis.batch.simulate.simulate_task`` (the runner's mechanics only): a real
    :class:`fivehand.sim.HoldResult` whose verdicts come from the grasp's mu (the first ``round(10 mu) % 7``
    axis directions held; gravity is -z), with ``wall_seconds`` the moment it ran, so a result computed
    twice is told apart. A grasp with ``mu == 0.2`` raises, to test failed grasps."""
    from fivehand.sim import AXES, DirectionHold, HoldResult

    if task.grasp.mu == 0.2:
        raise RuntimeError("fake hold-test failure for mu = 0.2")
    n = round(10 * task.grasp.mu) % 7
    runs = tuple(
        DirectionHold(label, AXES[label], 1.0, i < n, 0.001 if i < n else 0.05, 0.0, 0.0, 0.0, 2.0)
        for i, label in enumerate(AXES)
    )
    return HoldResult(runs, runs[5], wall_seconds=time.time()).to_dict()


def fake_counts(mu: float) -> dict:
    """The results.csv hold-test columns :func:`fake_hold_test` gives a grasp of this mu, worked out here."""
    n = round(10 * mu) % 7
    held = [int(i < n) for i in range(6)]
    return {
        "sim_hold_gravity": held[5],
        "sim_hold_6": n,
        **dict(
            zip(
                ("sim_held_px", "sim_held_mx", "sim_held_py", "sim_held_my", "sim_held_pz", "sim_held_mz"),
                held,
                strict=False,
            )
        ),
    }


def slow_fake_hold_test(task) -> dict:
    """:func:`fake_hold_test` after 0.25 s (the kill tests)."""
    time.sleep(0.25)
    return fake_hold_test(task)


def passing_fake_hold_test(task) -> dict:
    """:func:`fake_hold_test` that never raises (mu = 0.2 gives 2 directions, as its formula says)."""
    from dataclasses import replace

    if task.grasp.mu == 0.2:
        task = replace(task, grasp=replace(task.grasp, mu=0.2000001))
    return fake_hold_test(task)

"""Stand-ins for the design tests: a per-grasp metric, and synthesisers whose epsilon is a known function
of the hand (for testing the optimiser against a known optimum, with and without seed noise)."""

from __future__ import annotations

import numpy as np

from fivehand.document.grasp import Grasp, GraspContact
from fivehand.synthesis.job import SynthesisJob, SynthesisResult

#: The peak of the fake objective: HL [m], HB/HL.
PEAK = (0.19, 0.45)


def contact_count(grasp, job) -> float:
    """A per-grasp metric: how many contacts the grasp has."""
    return float(len(grasp.contacts))


def peak_value(hl: float, ratio: float) -> float:
    return 0.1 - 10.0 * (hl - PEAK[0]) ** 2 - (ratio - PEAK[1]) ** 2


def _result(job: SynthesisJob, epsilon: float) -> SynthesisResult:
    centre, r = np.array([0.12, 0.0, -0.05]), 0.03
    contacts = tuple(
        GraspContact(link, centre + r * np.array([0.0, s, 0.0]), np.array([0.0, -s, 0.0]), np.array([0.0, -s, 1.0]))
        for link, s in (("thumb_tip", 1.0), ("index_tip", -1.0))
    )
    pose = np.eye(4)
    pose[:3, 3] = centre
    metrics = {
        "score": epsilon,
        "epsilon": epsilon,
        "force_closure": 1,
        "total_normal_force": 2.0,
        "equilibrium_residual": 0.0,
        "max_gap": 0.0,
        "max_penetration": 0.0,
        "max_torque_ratio": 0.5,
        "n_contacts": 2,
        "weight": 1.0,
    }
    grasp = Grasp(
        contacts=contacts,
        hand=job.hand,
        q=np.zeros(25),
        object=job.object_spec,
        object_pose=pose,
        mu=job.mu,
        kind="precision",
        metrics=metrics,
    )
    return SynthesisResult(job, (grasp,), attempts=4, seconds=0.0, reason=None)


def peaked(job: SynthesisJob) -> SynthesisResult:
    """epsilon = peak_value(HL, HB/HL), the same for every seed."""
    return _result(job, peak_value(job.hand.hl, job.hand.hb / job.hand.hl))


def noisy(job: SynthesisJob) -> SynthesisResult:
    """peak_value plus normal noise of std 0.05, drawn from (seed, HL, HB)."""
    key = [job.seed, int(round(job.hand.hl * 1e7)), int(round(job.hand.hb * 1e7))]
    noise = 0.05 * np.random.default_rng(key).standard_normal()
    return _result(job, peak_value(job.hand.hl, job.hand.hb / job.hand.hl) + noise)

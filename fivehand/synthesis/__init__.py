"""Grasp synthesis: from a hand and an object to verified, ranked grasps.

``synthesize(SynthesisJob(...)) -> SynthesisResult``; the job/result contract
is in :mod:`.job`, candidates in :mod:`.candidates`, contact points and normals
from closest-point pairs in :mod:`.distances` (``docs/contact-geometry.md``), the
from-scratch check in :mod:`.verify`, the ranking score in :mod:`.score`. Grasps are
:class:`fivehand.Grasp` documents (:mod:`fivehand.document.grasp`). :mod:`.batch` runs many
jobs from a job file into a results folder (``fivehand synthesize``).
"""

from ..document.grasp import Grasp, GraspContact
from .job import GRASP_KINDS, SynthesisJob, SynthesisResult
from .score import FORCE_WEIGHT, grasp_score
from .synthesize import synthesize
from .verify import CONTACT_TOL, REASONS, Verification, verify_grasp

__all__ = [
    "CONTACT_TOL",
    "FORCE_WEIGHT",
    "GRASP_KINDS",
    "Grasp",
    "GraspContact",
    "REASONS",
    "SynthesisJob",
    "SynthesisResult",
    "Verification",
    "grasp_score",
    "synthesize",
    "verify_grasp",
]

"""Compliant grasp analysis: grasp stiffness, quasi-static response, subspaces, manipulability.

The analysis of SynGrasp (Prattichizzo, Malvezzi et al.) on fivehand's hand
and Pinocchio's Jacobians. One call does a grasp::

    from fivehand.compliance import analyze_compliance
    a = analyze_compliance(hand, q, [("index_tip", p1, n1), ("thumb_tip", p2, n2)])
    a.stiffness.matrix          # K (6, 6) about the contacts' centroid
    a.summary()["stiffness_min"]

Modules, one concept each: :mod:`.contacts` (hand contacts), :mod:`.stiffness`
(contact and joint springs), :mod:`.synergies` (S, Kz, eigengrasps),
:mod:`.problem` (the linear model), :mod:`.grasp_stiffness` (K),
:mod:`.quasistatic` (response maps), :mod:`.subspaces` (internal forces,
rigid-body and internal motions, structural forces), :mod:`.manipulability`
(ellipsoids), :mod:`.indices` (σ_min(G), isotropy, volume), :mod:`.analysis`
(all of them), :mod:`.vectorised` (many grasps on arrays), :mod:`.document` (a grasp
document: ``fivehand stiffness``, the synthesis metrics).
"""

from .analysis import ComplianceAnalysis, analyze_compliance
from .contacts import HAND_CONTACT_MODELS, HandContact, as_hand_contacts
from .document import compliance_metrics, compliance_report, grasp_compliance
from .errors import SingularGrasp
from .grasp_stiffness import GraspStiffness, grasp_stiffness
from .indices import GraspIndices, grasp_indices, sigma_min_G
from .manipulability import (
    ContactManipulability,
    Ellipsoid,
    GraspManipulability,
    grasp_manipulability,
    image_ellipsoid,
    preimage_ellipsoid,
)
from .problem import ComplianceProblem, build_compliance_problem, contact_jacobians, problem_from_jacobians
from .quasistatic import QuasistaticMaps, QuasistaticResponse, quasistatic_maps
from .report_table import compliance_table
from .stiffness import (
    ContactStiffness,
    PadModel,
    contact_stiffness,
    default_joint_stiffness,
    joint_stiffness,
    pad_radius,
)
from .subspaces import GraspSubspaces, RigidBodyMotions, grasp_subspaces
from .synergies import Synergies, synergies_from
from .vectorised import StiffnessBatch, stiffness_batch

__all__ = [
    "ComplianceAnalysis",
    "ComplianceProblem",
    "ContactManipulability",
    "ContactStiffness",
    "Ellipsoid",
    "GraspIndices",
    "GraspManipulability",
    "GraspStiffness",
    "GraspSubspaces",
    "HAND_CONTACT_MODELS",
    "HandContact",
    "PadModel",
    "QuasistaticMaps",
    "QuasistaticResponse",
    "RigidBodyMotions",
    "SingularGrasp",
    "StiffnessBatch",
    "Synergies",
    "analyze_compliance",
    "as_hand_contacts",
    "build_compliance_problem",
    "compliance_metrics",
    "compliance_report",
    "compliance_table",
    "contact_jacobians",
    "contact_stiffness",
    "default_joint_stiffness",
    "grasp_compliance",
    "grasp_indices",
    "grasp_manipulability",
    "grasp_stiffness",
    "grasp_subspaces",
    "image_ellipsoid",
    "joint_stiffness",
    "pad_radius",
    "preimage_ellipsoid",
    "problem_from_jacobians",
    "quasistatic_maps",
    "sigma_min_G",
    "stiffness_batch",
    "synergies_from",
]

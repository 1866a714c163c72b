"""Analysis of a grasp document: what ``fivehand analyze DOC`` prints.

Force closure, rank, Ferrari-Canny ε (L1), grasp-wrench-space volume and the
grasp-force QP of :func:`fivehand.grasp.analysis.analyze_grasp`, on the
document's contacts and load (:meth:`~fivehand.Grasp.analysis_wrench`, about
:meth:`~fivehand.Grasp.analysis_center`). When the document has a hand, a
configuration and a link on every contact, the contact Jacobian
J (3m x 25, wrist frame, :func:`fivehand.kinematics.hand_jacobian`) adds the
joint torques tau = Jᵀ f of the solved forces f (the torque each joint must
apply to push with f), checked against ``tau_max``: the QP then also bounds
``|tau| <= tau_max`` (for ``pcwf`` contacts, as the synthesiser does), so that on a
synthesised document the analysis reproduces its metrics
(:meth:`DocumentAnalysis.metrics`), including the compliance metrics
``stiffness_min`` and ``sigma_min_G`` (:mod:`fivehand.compliance.document`). Torsional moments of ``sfc`` contacts are
not part of tau.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ..grasp.analysis import GraspAnalysis, analyze_grasp
from ..grasp.spec import GraspSpec
from ..hand.names import JOINTS
from .grasp import Grasp

if TYPE_CHECKING:
    from ..hand import Hand

#: A torque within ``tau_max * (1 + TAU_RTOL)`` is within the bound (the QP's tolerance).
TAU_RTOL = 1e-6


@dataclass(frozen=True, eq=False)
class DocumentAnalysis:
    """The analysis of one grasp document.

    Attributes:
        grasp: The document analysed.
        analysis: Force closure, quality and the force QP's result.
        jacobian: The contact Jacobian (3m, 25), or None without hand, q and links.
        torques: Joint torques tau = Jᵀ f [N m], (25,) Pinocchio order, or None
            (no Jacobian, or no force solution).
        compliance: ``stiffness_min`` [N/m] and ``sigma_min_G`` of
            :func:`fivehand.compliance.document.compliance_metrics` (``{}`` without
            hand, q and links, or for ``fpc`` contacts).
    """

    grasp: Grasp
    analysis: GraspAnalysis
    jacobian: np.ndarray | None
    torques: np.ndarray | None
    compliance: dict[str, float] = field(default_factory=dict)

    @property
    def max_torque(self) -> float | None:
        """``max |tau|`` [N m], or None."""
        return None if self.torques is None else float(np.max(np.abs(self.torques)))

    @property
    def within_tau_max(self) -> bool | None:
        """``max |tau| <= tau_max`` (relative tolerance :data:`TAU_RTOL`), or None when either is unknown."""
        if self.max_torque is None or self.grasp.tau_max is None:
            return None
        return self.max_torque <= self.grasp.tau_max * (1.0 + TAU_RTOL)

    def metrics(self) -> dict[str, bool | int | float]:
        """The document metrics this analysis recomputes (same names and types as the synthesiser's)."""
        a, f, g = self.analysis, self.analysis.forces, self.grasp
        out: dict[str, bool | int | float] = {
            "force_closure": bool(a.force_closure),
            "epsilon": float(a.epsilon),
            "n_contacts": len(g.contacts),
        }
        if f.solved:
            out["total_normal_force"] = float(f.total_normal_force)
            out["equilibrium_residual"] = float(f.equilibrium_residual)
        if self.max_torque is not None and g.tau_max is not None:
            out["max_torque_ratio"] = self.max_torque / g.tau_max
        if g.mass is not None and g.gravity is not None:
            out["weight"] = float(g.mass * np.linalg.norm(g.gravity))
        out.update(self.compliance)
        return out

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: the analysis fields, then the joint torques by name [N m] and their check."""
        d = self.analysis.as_dict()
        hand = cast("Hand", self.grasp.load_hand())  # used only with torques, which need the hand
        d["joint_torques"] = None if self.torques is None else {j: float(self.torques[hand.q_index[j]]) for j in JOINTS}
        d["max_abs_torque"] = self.max_torque
        d["tau_max"] = self.grasp.tau_max
        d["within_tau_max"] = self.within_tau_max
        d["metrics"] = self.metrics()
        return d


def analysis_spec(grasp: Grasp, jacobian: np.ndarray | None = None) -> GraspSpec:
    """The analysis problem of ``grasp`` (see module doc); ``jacobian`` bounds the torques."""
    bound = jacobian is not None and grasp.tau_max is not None and grasp.contact_model == "pcwf"
    return GraspSpec(
        grasp.analysis_contacts(),
        grasp.planar,
        grasp.friction_edges,
        grasp.analysis_center(),
        grasp.analysis_torque_length(),
        grasp.analysis_wrench(),
        grasp.min_normal_force,
        grasp.max_normal_force,
        grasp.objective,
        jacobian if bound else None,
        grasp.tau_max if bound else None,
    )


def contact_jacobian(grasp: Grasp) -> np.ndarray | None:
    """J (3m, 25) of the contact points on their links (wrist frame), or None (no hand, or a contact without link)."""
    if grasp.hand is None or any(c.link is None for c in grasp.contacts):
        return None
    from ..kinematics import hand_jacobian

    return hand_jacobian(
        cast("Hand", grasp.load_hand()),
        cast(np.ndarray, grasp.q),  # q comes with hand (checked)
        [(cast(str, c.link), c.position) for c in grasp.contacts],  # every contact has a link (checked)
        point_frame="wrist",
    )


def analyze_document(grasp: Grasp) -> DocumentAnalysis:
    """Analyse ``grasp`` (see module doc)."""
    J = contact_jacobian(grasp)
    result = analyze_grasp(analysis_spec(grasp, J))
    torques = None
    if J is not None and result.forces.solved:
        torques = J.T @ np.asarray(result.forces.forces, dtype=float).ravel()
    from ..compliance.document import compliance_metrics

    return DocumentAnalysis(grasp, result, J, torques, compliance_metrics(grasp))

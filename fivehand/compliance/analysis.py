"""One call for the whole compliance analysis of a grasp: :func:`analyze_compliance`.

A :class:`ComplianceAnalysis` holds the grasp's :class:`ComplianceProblem`
and computes each part on first use: the grasp stiffness, the quasi-static
maps, the subspaces, the manipulability ellipsoids and the quality indices.
:meth:`ComplianceAnalysis.summary` flattens the headline numbers into a
JSON-able dict, e.g. for a results table (``stiffness_min``, ``sigma_min_G``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .._util.validation import positive_number
from .errors import SingularGrasp
from .grasp_stiffness import GraspStiffness, grasp_stiffness
from .indices import GraspIndices, grasp_indices, grasp_singular_values
from .manipulability import GraspManipulability, grasp_manipulability
from .problem import ComplianceProblem, build_compliance_problem
from .quasistatic import QuasistaticMaps, QuasistaticResponse, quasistatic_maps
from .stiffness import ContactStiffness, PadModel
from .subspaces import GraspSubspaces, grasp_subspaces

if TYPE_CHECKING:
    from ..hand import Hand


@dataclass(frozen=True, eq=False)
class ComplianceAnalysis:
    """The compliance analysis of one grasp; each part is computed on first use.

    Attributes:
        problem: the grasp's linear model.
        torque_length: ρ [m] of the grasp-matrix indices (1 m: physical units).
    """

    problem: ComplianceProblem
    torque_length: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "torque_length", positive_number("torque_length", self.torque_length, "m"))

    @cached_property
    def stiffness(self) -> GraspStiffness:
        """The grasp stiffness K about the centre and its eigen-decomposition."""
        return grasp_stiffness(self.problem)

    @cached_property
    def maps(self) -> QuasistaticMaps:
        """The quasi-static maps from a reference change and a wrench."""
        return quasistatic_maps(self.stiffness)

    @cached_property
    def subspaces(self) -> GraspSubspaces:
        """Internal forces, rigid-body and internal motions, structural forces."""
        return grasp_subspaces(self.maps)

    @cached_property
    def manipulability(self) -> GraspManipulability:
        """Kinematic and force ellipsoids of the grasp and of each contact."""
        return grasp_manipulability(self.maps, self.subspaces)

    @cached_property
    def indices(self) -> GraspIndices:
        """σ_min(G), isotropy, manipulability volume."""
        return grasp_indices(self.problem, self.torque_length)

    @property
    def stiffness_min(self) -> float:
        """The smallest principal translational stiffness [N/m]."""
        return self.stiffness.stiffness_min

    @property
    def sigma_min_G(self) -> float:
        """The smallest singular value of G (torque rows / ``torque_length``)."""
        return self.indices.sigma_min_G

    def columns(self) -> dict[str, float]:
        """``{"stiffness_min": [N/m], "sigma_min_G": ...}``, computing only K and σ(G).

        The two numbers a results table records per grasp (e.g. synthesis).
        """
        s = grasp_singular_values(self.problem, self.torque_length)
        return {"stiffness_min": self.stiffness_min, "sigma_min_G": float(s[5]) if s.size >= 6 else 0.0}

    def respond(
        self, reference: npt.ArrayLike | None = None, wrench: npt.ArrayLike | None = None
    ) -> QuasistaticResponse:
        """The quasi-static response to a reference change (nr,) [rad] and a wrench (6,) [N; N m]."""
        return self.maps.respond(reference, wrench)

    def compute(self) -> ComplianceAnalysis:
        """Compute every part now (returns self)."""
        self.stiffness, self.maps, self.subspaces, self.manipulability, self.indices  # noqa: B018
        return self

    def residuals(self) -> dict[str, float]:
        """Every part's residuals, prefixed by the part's name."""
        out = {}
        for part in ("stiffness", "subspaces", "manipulability"):
            for k, v in getattr(self, part).residuals().items():
                out[f"{part}: {k}"] = v
        return out

    def check(self, tol: float = 1e-9) -> bool:
        """True when every residual of every part is below ``tol``."""
        return max(self.residuals().values()) <= tol

    def summary(self) -> dict[str, Any]:
        """The headline numbers as a flat JSON-able dict (units in the keys' docs).

        ``stiffness_min``/``stiffness_max``/``translational_stiffness`` [N/m]
        (pure translation), ``rotational_stiffness`` [N m/rad] (about the
        centre), ``compliance_max`` [m/N] (the largest displacement of the centre
        per newton through it, ``None`` if a force there is not resisted),
        ``rank_K``, the indices of :class:`GraspIndices`, and the dimensions
        of the subspaces. Non-finite numbers become ``None``.
        """
        p, st, ix, sub = self.problem, self.stiffness, self.indices, self.subspaces
        try:
            cmax = float(np.max(np.linalg.eigvalsh(st.translational_compliance())))
        except SingularGrasp:
            cmax = None
        out = {
            "n_contacts": p.n_contacts,
            "contact_models": list(p.models),
            "center": p.center.tolist(),
            "length": p.length,
            "stiffness_min": st.stiffness_min,
            "stiffness_max": float(st.translational_stiffness[-1]),
            "translational_stiffness": st.translational_stiffness.tolist(),
            "rotational_stiffness": st.rotational_stiffness.tolist(),
            "rank_K": st.rank,
            "compliance_max": cmax,
            "sigma_min_G": ix.sigma_min_G,
            "sigma_max_G": ix.sigma_max_G,
            "isotropy_G": ix.isotropy,
            "manipulability_volume": ix.manipulability_volume,
            "rank_G": ix.rank_G,
            "torque_length": ix.torque_length,
            "internal_forces": int(sub.internal_forces.shape[1]),
            "controllable_internal_forces": int(sub.controllable_internal_forces.shape[1]),
            "rigid_body_motions": sub.rigid_body_motions.count,
            "internal_motions": int(sub.internal_motions.shape[1]),
            "structural_forces": int(sub.structural_forces.shape[1]),
        }
        return {k: _clean(v) for k, v in out.items()}


def _clean(v: object) -> object:
    if isinstance(v, float):
        return v if np.isfinite(v) else None
    if isinstance(v, list):
        return [_clean(x) for x in v]
    return v


def analyze_compliance(
    hand: Hand,
    q: Any,
    contacts: Sequence[Any],
    *,
    contact_model: str | Sequence[str] | None = None,
    ks: ContactStiffness | PadModel | None = None,
    kq: Any = None,
    center: Any = None,
    synergies: Any = None,
    torque_length: float = 1.0,
) -> ComplianceAnalysis:
    """The compliance analysis of ``hand`` at ``q`` (25,) holding an object at ``contacts``.

    Arguments as :func:`~fivehand.compliance.problem.build_compliance_problem`
    (contacts: link, point and inward normal in the wrist frame; ks default the
    pad model, kq default the servo gains of :func:`fivehand.hand.actuators.joint_gains`,
    centre default the contacts' centroid), plus ``torque_length`` ρ [m] for
    the grasp-matrix indices.

    Examples:
        >>> a = analyze_compliance(hand, q, [("index_tip", p1, n1), ("thumb_tip", p2, n2)])  # doctest: +SKIP
        >>> a.stiffness.matrix.shape, a.summary()["stiffness_min"]  # doctest: +SKIP
    """
    problem = build_compliance_problem(
        hand, q, contacts, contact_model=contact_model, ks=ks, kq=kq, center=center, synergies=synergies
    )
    return ComplianceAnalysis(problem, torque_length)

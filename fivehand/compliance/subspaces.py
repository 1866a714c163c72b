"""The subspaces of a compliant grasp: internal forces, rigid-body and internal motions.

Following SynGrasp's ``SGgraspAnalysis`` and ``SGrbMotions`` (Prattichizzo,
Malvezzi, Bicchi, RSS 2010; Bicchi 1995 for the rigid case), with the maps
V_r, P_r, Q_r of :mod:`.quasistatic` from a reference change Δr:

* **internal forces** null(G) (nc, ·): contact forces with no net wrench;
* **controllable internal forces** E = range(P_r) (nc, ·): the internal
  forces the joint (or synergy) references can produce. E ⊆ null(G); with
  every joint an input and J of full row rank, E = null(G);
* **rigid-body motions** ker(P_r) (nr, ·): reference changes that move the
  object (V_r Δr) and the hand (Q_r Δr) without changing any contact force
  (J Δq = Gᵀ Δu exactly);
* **internal motions** null(J) (nv, ·): joint motions that move no contact point;
* **structural forces** null(Jᵀ) (nc, ·): contact forces that load no joint
  (the hand's structure carries them).

Bases are orthonormal in SI coordinates, from SVDs with the relative rank
tolerance :data:`~fivehand.compliance._linalg.RANK_RTOL`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._util.linalg import full_row_rank_qr
from ._linalg import range_and_null, rank_of, relative, svd
from .problem import ComplianceProblem
from .quasistatic import QuasistaticMaps


@dataclass(frozen=True, eq=False)
class RigidBodyMotions:
    """Reference changes that move the grasp rigidly, and what they do.

    Attributes:
        reference: shape (nr, k), orthonormal basis of ker(P_r) [rad].
        object_motion: shape (6, k), the object's twists V_r Δr [m; rad].
        joint_motion: shape (nv, k), the joints' motions Q_r Δr [rad].
        contact_forces: shape (nc, k), P_r Δr, zero up to rounding (a check).
        joint_torques: shape (nv, k), T_r Δr, zero up to rounding (a check).
        problem: the model.
    """

    reference: np.ndarray
    object_motion: np.ndarray
    joint_motion: np.ndarray
    contact_forces: np.ndarray
    joint_torques: np.ndarray
    problem: ComplianceProblem

    @property
    def count(self) -> int:
        """k, the dimension of the rigid-body motions (internal motions included)."""
        return int(self.reference.shape[1])

    def object_motions(self) -> np.ndarray:
        """Orthonormal basis (6, j) of the object twists the hand imposes rigidly."""
        u, s, _ = svd(self.object_motion, full=False)
        return u[:, : rank_of(s)]

    def residuals(self, maps: QuasistaticMaps) -> dict[str, float]:
        """Relative residuals: no force or torque change, contacts moving with the object."""
        p = self.problem
        n = np.linalg.norm
        scale_f = maps.force_scale  # the size of the terms P_r is the difference of
        scale_t = n(p.J, 2) * scale_f
        return {
            "Δλ = 0": relative(n(self.contact_forces), scale_f),
            "Δτ = 0": relative(n(self.joint_torques), scale_t),
            "J Δq = Gᵀ Δu": relative(
                n(p.J @ self.joint_motion - p.G.T @ self.object_motion),
                n(p.J, 2) * n(self.joint_motion),
                n(p.G, 2) * n(self.object_motion),
            ),
        }


@dataclass(frozen=True, eq=False)
class GraspSubspaces:
    """The grasp's subspaces (module docstring); each an orthonormal basis as columns.

    Attributes:
        internal_forces: null(G), shape (nc, a) [N; N m].
        controllable_internal_forces: E = range(P_r), shape (nc, e).
        internal_motions: null(J), shape (nv, i) [rad].
        structural_forces: null(Jᵀ), shape (nc, s).
        rigid_body_motions: the :class:`RigidBodyMotions`.
        maps: the quasi-static maps they come from.
    """

    internal_forces: np.ndarray
    controllable_internal_forces: np.ndarray
    internal_motions: np.ndarray
    structural_forces: np.ndarray
    rigid_body_motions: RigidBodyMotions
    maps: QuasistaticMaps

    @property
    def problem(self) -> ComplianceProblem:
        """The model."""
        return self.maps.problem

    def residuals(self) -> dict[str, float]:
        """Relative residuals of the subspaces' defining identities (~1e-15)."""
        p = self.problem
        n = np.linalg.norm
        A, E = self.internal_forces, self.controllable_internal_forces
        nG, nJ = n(p.G, 2), n(p.J, 2) if p.J.size else 1.0
        out = {
            "G null(G) = 0": relative(n(p.G @ A), nG),
            "G E = 0": relative(n(p.G @ E), nG),
            "E ⊆ null(G)": float(n(E - A @ (A.T @ E))),
            "J null(J) = 0": relative(n(p.J @ self.internal_motions), nJ),
            "Jᵀ null(Jᵀ) = 0": relative(n(p.J.T @ self.structural_forces), nJ),
        }
        for name, B in (
            ("E", E),
            ("null(G)", A),
            ("null(J)", self.internal_motions),
            ("null(Jᵀ)", self.structural_forces),
        ):
            out[f"{name} orthonormal"] = float(n(B.T @ B - np.eye(B.shape[1])))
        out.update(self.rigid_body_motions.residuals(self.maps))
        return out

    def check(self, tol: float = 1e-9) -> bool:
        """True when every residual is below ``tol``."""
        return max(self.residuals().values()) <= tol


def grasp_subspaces(maps: QuasistaticMaps) -> GraspSubspaces:
    """The :class:`GraspSubspaces` of the grasp whose quasi-static maps are ``maps``."""
    p = maps.problem
    _, sG, vtG = p.G_svd
    nullG = vtG[rank_of(sG) :].T.copy()
    Pr = maps.contact_forces[0]
    qr = full_row_rank_qr(p.J) if p.synergies is None and nullG.shape[1] + 6 == p.nc else None
    if qr is not None:
        # J of full row rank (Jᵀ = Q₁ R): P_r = M J has range(M) = null(G) and kernel
        # null(J) ⊕ J⁺ range(Gᵀ) (the joint motions that move the contacts rigidly), with
        # null(J) = range(Q₂) and J⁺ = Q₁ R⁻ᵀ; no structural forces
        Q, Rinv = qr
        nc = p.nc
        nullJ, nullJt = Q[:, nc:].copy(), np.zeros((nc, 0))
        uh, sh, _ = svd(Rinv.T @ p.G.T, full=False)  # R⁻ᵀ Gᵀ, (nc, 6)
        ker = np.hstack([nullJ, Q[:, :nc] @ uh[:, : rank_of(sh)]])
        E = nullG
        rb = RigidBodyMotions(
            ker, maps.object_motion[0] @ ker, maps.joint_motion[0] @ ker, Pr @ ker, maps.joint_torques[0] @ ker, p
        )
        return GraspSubspaces(nullG, E, nullJ, nullJt, rb, maps)
    uJ, sJ, vtJ = svd(p.J, full=True)
    rJ = rank_of(sJ)
    nullJ, nullJt = vtJ[rJ:].T.copy(), uJ[:, rJ:].copy()
    if p.synergies is None and rJ == p.nc and nullG.shape[1] + 6 == p.nc:
        # the same, when only the SVD finds J of full row rank
        E = nullG
        uh, sh, _ = svd((uJ.T @ p.G.T) / sJ[:, None], full=False)  # Σ⁻¹ Uᵀ Gᵀ, (nc, 6)
        ker = np.hstack([nullJ, vtJ[:rJ].T @ uh[:, : rank_of(sh)]])
    elif p.synergies is None:
        # P_r = M J vanishes on null(J): its SVD is that of B = P_r V_r (nc, rank J), smaller.
        # P_r can cancel to rounding (e.g. one contact): its rank is against its terms' size
        Vr = vtJ[:rJ].T
        ub, sb, wbt = svd(Pr @ Vr, full=True)
        rP = rank_of(sb, scale=maps.force_scale)
        E = ub[:, :rP].copy()
        ker = np.hstack([nullJ, Vr @ wbt[rP:].T])
    else:
        E, ker, _, _ = range_and_null(Pr, scale=maps.force_scale)
    rb = RigidBodyMotions(
        ker, maps.object_motion[0] @ ker, maps.joint_motion[0] @ ker, Pr @ ker, maps.joint_torques[0] @ ker, p
    )
    return GraspSubspaces(nullG, E, nullJ, nullJt, rb, maps)

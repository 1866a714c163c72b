"""Quasi-static response of a compliant grasp to a reference change and an external wrench.

Solving the model of :mod:`fivehand.compliance.problem` for a reference change Δr (the joint
references Δq_r, or the synergy references Δz_r) and an external wrench Δw on
the object (SynGrasp's ``SGquasistatic`` / ``SGquasistaticMaps``; Prattichizzo,
Malvezzi and Bicchi, RSS 2010)::

    Δλ = Kc (J S Δr − Gᵀ Δu)           (the springs in series, references moved)
    K Δu = G Kc J S Δr + Δw            (object equilibrium)
    Δτ = Jᵀ Δλ,   Δσ = Sᵀ Δτ,   Δz = Δr − Kz⁻¹ Δσ,   Δq = S Δz − Kq⁻¹ Δτ

which are linear maps of (Δr, Δw): V, P, T, Q, Z, Σ below. This is SynGrasp's
solution rewritten with compliances, so rigid joints (Kq = ∞) and rigid
synergies are exact; the two agree wherever both are defined (tested).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from ._linalg import relative
from .grasp_stiffness import GraspStiffness, wrench_vector
from .problem import ComplianceProblem


@dataclass(frozen=True, eq=False)
class QuasistaticMaps:
    """Linear maps from a reference change Δr (nr,) and an external wrench Δw (6,).

    Each response is ``X_r @ Δr + X_w @ Δw``:

    Attributes:
        object_motion: (V_r (6, nr), V_w (6, 6)): Δu [m; rad].
        contact_forces: (P_r (nc, nr), P_w (nc, 6)): Δλ [N; N m].
        joint_torques: (T_r (nv, nr), T_w (nv, 6)): Δτ [N m].
        joint_motion: (Q_r (nv, nr), Q_w (nv, 6)): Δq [rad].
        synergy_motion: (Z_r (nr, nr), Z_w (nr, 6)): Δz (= Δr without synergies).
        synergy_forces: (Σ_r (nr, nr), Σ_w (nr, 6)): Δσ = Sᵀ Δτ.
        stiffness: the :class:`GraspStiffness` the maps were solved with.
        force_scale: ‖Kc J S‖ (Frobenius), the size of the terms of P_r; rank
            decisions on P_r are relative to it.
        motion_scale: ‖V_r‖ (Frobenius), likewise for the object motions.
    """

    object_motion: tuple[np.ndarray, np.ndarray]
    contact_forces: tuple[np.ndarray, np.ndarray]
    joint_torques: tuple[np.ndarray, np.ndarray]
    joint_motion: tuple[np.ndarray, np.ndarray]
    synergy_motion: tuple[np.ndarray, np.ndarray]
    synergy_forces: tuple[np.ndarray, np.ndarray]
    stiffness: GraspStiffness
    force_scale: float
    motion_scale: float

    @property
    def problem(self) -> ComplianceProblem:
        """The model the maps describe."""
        return self.stiffness.problem

    def respond(
        self, reference: npt.ArrayLike | None = None, wrench: npt.ArrayLike | None = None
    ) -> QuasistaticResponse:
        """The response to the reference change Δr (nr,) [rad] and the wrench Δw (6,) [N; N m].

        Either may be omitted (zero). A wrench the grasp cannot resist (rank
        deficient K) raises :class:`~fivehand.compliance.SingularGrasp`; a load
        whose response overflows (a motion, force or torque that is not a finite
        number) raises :class:`~fivehand.InvalidParameter`.
        """
        p = self.problem
        r = np.zeros(p.nr) if reference is None else _vector("reference", reference, p.nr)
        w = np.zeros(6) if wrench is None else wrench_vector("wrench", wrench)
        if w.any():
            self.stiffness.displacement(w)  # raises if w is not resisted

        def apply(maps: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
            return maps[0] @ r + maps[1] @ w

        syn = p.synergies is not None
        with np.errstate(over="ignore", invalid="ignore"):  # a norm that overflows is refused too
            parts = [apply(m) for m in (self.object_motion, self.contact_forces, self.joint_torques, self.joint_motion)]
            finite = all(np.isfinite(np.linalg.norm(x)) and np.all(np.isfinite(x)) for x in parts)
        if not finite:
            name, value = ("wrench", w) if w.any() else ("reference", r)
            raise InvalidParameter(
                name,
                value.tolist(),
                "a load whose response is finite (the motion, forces and torques it gives overflow)",
                hint="give the load in N and N m, a small change",
            )
        return QuasistaticResponse(
            reference=r,
            wrench=w,
            object_motion=apply(self.object_motion),
            contact_forces=apply(self.contact_forces),
            joint_torques=apply(self.joint_torques),
            joint_motion=apply(self.joint_motion),
            synergy_motion=apply(self.synergy_motion) if syn else None,
            synergy_forces=apply(self.synergy_forces) if syn else None,
            problem=p,
        )


@dataclass(frozen=True, eq=False)
class QuasistaticResponse:
    """The grasp's small changes for one reference change and external wrench.

    Attributes:
        reference: Δr (nr,), the joint (or synergy) reference change [rad].
        wrench: Δw (6,), the external wrench change on the object [N; N m].
        object_motion: Δu (6,), translation of the centre [m] and rotation [rad].
        contact_forces: Δλ (nc,), stacked as in :mod:`fivehand.compliance.problem` [N; N m].
        joint_torques: Δτ (nv,) [N m].
        joint_motion: Δq (nv,) [rad].
        synergy_motion: Δz (s,) [rad], or None without synergies.
        synergy_forces: Δσ (s,) [N m], or None without synergies.
        problem: the model.
    """

    reference: np.ndarray
    wrench: np.ndarray
    object_motion: np.ndarray
    contact_forces: np.ndarray
    joint_torques: np.ndarray
    joint_motion: np.ndarray
    synergy_motion: np.ndarray | None
    synergy_forces: np.ndarray | None
    problem: ComplianceProblem

    def contact_force(self, i: int) -> np.ndarray:
        """Contact ``i`` 's force change (3,) [N] (without its torsional moment)."""
        return self.problem.contact_part(self.contact_forces, i)[:3]

    def residuals(self) -> dict[str, float]:
        """Relative residuals of the model's equations at this response (~1e-15)."""
        p = self.problem
        lam, u, tau, dq = self.contact_forces, self.object_motion, self.joint_torques, self.joint_motion
        dz = self.reference if self.synergy_motion is None else self.synergy_motion
        sigma = p.S.T @ tau
        n = np.linalg.norm
        stretch = p.J @ dq - p.G.T @ u
        out = {
            "equilibrium G Δλ = −Δw": relative(n(p.G @ lam + self.wrench), n(p.G, 2) * n(lam), n(self.wrench)),
            "contacts Ks⁻¹ Δλ = J Δq − Gᵀ Δu": relative(n(p.Cs @ lam - stretch), n(p.Cs @ lam), n(stretch)),
            "torques Δτ = Jᵀ Δλ": relative(n(tau - p.J.T @ lam), n(tau)),
            "joints Kq⁻¹ Δτ = S Δz − Δq": relative(n(p.cq * tau - (p.S @ dz - dq)), n(p.cq * tau), n(p.S @ dz), n(dq)),
        }
        if self.synergy_motion is not None:
            out["synergies Kz⁻¹ Δσ = Δz_r − Δz"] = relative(
                n(p.cz * sigma - (self.reference - dz)), n(p.cz * sigma), n(self.reference)
            )
            out["synergy forces Δσ = Sᵀ Δτ"] = relative(n(self.synergy_forces - sigma), n(sigma))
        return out

    def check(self, tol: float = 1e-9) -> bool:
        """True when every residual is below ``tol``."""
        return max(self.residuals().values()) <= tol


def _vector(name: str, value: object, n: int) -> np.ndarray:
    try:
        v = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter(name, value, f"{n} finite numbers") from None
    if v.shape != (n,) or not np.isfinite(v).all():
        raise InvalidParameter(name, value, f"{n} finite numbers [rad]")
    return v


def quasistatic_maps(stiffness: GraspStiffness) -> QuasistaticMaps:
    """The :class:`QuasistaticMaps` of the grasp whose stiffness is ``stiffness``."""
    p = stiffness.problem
    Kc = stiffness.contact_stiffness
    G, J, S = p.G, p.J, p.S
    JS = J if p.synergies is None else J @ S
    KcJS = Kc @ JS
    # object motion: K Δu = G Kc J S Δr + Δw
    Vw = stiffness.pseudo_inverse  # K⁺; respond() refuses unresisted wrenches
    Vr = Vw @ (G @ KcJS)  # G Kc J S Δr lies in range(G) = range(K)
    KcGt = Kc @ G.T
    Pr = KcJS - KcGt @ Vr
    Pw = -KcGt @ Vw
    Tr, Tw = J.T @ Pr, J.T @ Pw
    if p.synergies is None:
        Sr, Sw = Tr, Tw
        Zr, Zw = np.eye(p.nr), np.zeros((p.nr, 6))
        cq = p.cq[:, None]
        Qr = cq * Tr
        np.negative(Qr, out=Qr)
        Qr.flat[:: p.nv + 1] += 1.0  # I − Kq⁻¹ T_r
        Qw = cq * Tw
        np.negative(Qw, out=Qw)
    else:
        Sr, Sw = S.T @ Tr, S.T @ Tw
        Zr = np.eye(p.nr) - p.cz[:, None] * Sr
        Zw = -p.cz[:, None] * Sw
        Qr = S @ Zr - p.cq[:, None] * Tr
        Qw = S @ Zw - p.cq[:, None] * Tw
    return QuasistaticMaps(
        (Vr, Vw), (Pr, Pw), (Tr, Tw), (Qr, Qw), (Zr, Zw), (Sr, Sw), stiffness, frobenius(KcJS), frobenius(Vr)
    )


def frobenius(A: np.ndarray) -> float:
    """‖A‖_F (what ``np.linalg.norm(A)`` gives, without its argument handling)."""
    return math.sqrt(float(np.vdot(A, A)))

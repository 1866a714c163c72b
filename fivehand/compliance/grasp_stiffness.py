"""The grasp stiffness K: the wrench that holds the object displaced by a small twist.

With the joint (and synergy) references held, the springs in series at each
contact -- pad, joints, synergy actuators -- give the equivalent contact
stiffness Kc, and the contacts in parallel the grasp stiffness (SynGrasp's
``SGgraspStiffness``; Malvezzi and Prattichizzo, ICRA 2013)::

    Kc = (Ks⁻¹ + J Kq⁻¹ Jᵀ + J S Kz⁻¹ Sᵀ Jᵀ)⁻¹        (nc, nc)
    K  = G Kc Gᵀ                                       (6, 6)

An external wrench Δw on the object displaces it by Δu with K Δu = Δw (the
contacts push back with −Δw). K is about the centre c: blocks [N/m, N; N,
N m/rad]. Moving the centre to c' = c + d changes it by the adjoint:
K' = T⁻ᵀ K T⁻¹ with T = [[I, −[d]ₓ], [0, I]].

Because K mixes units, its eigen-decomposition and rank are taken on
K̃ = D K D, D = diag(1, 1, 1, 1/L, 1/L, 1/L), which measures rotations by the
arc length they give at the grasp's size L (all entries in N/m). The principal
*translational* stiffnesses are the eigenvalues of the 3 x 3 translation block
(the stiffness against a pure translation, the same for every centre);
``stiffness_min`` is the smallest.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter
from ._linalg import RANK_RTOL, cholesky_inverse_factor, relative, sym_eig, sym_eigvals
from .errors import SingularGrasp
from .problem import ComplianceProblem


@dataclass(frozen=True, eq=False)
class GraspStiffness:
    """The grasp stiffness of one grasp and its eigen-decomposition.

    Attributes:
        matrix: K, shape (6, 6), about ``center`` [N/m | N ; N | N m/rad].
        contact_stiffness: Kc, shape (nc, nc), the equivalent contact stiffness.
        center: shape (3,), the reference point [m].
        length: L [m], the rotation scale of the eigen-decomposition.
        eigenvalues: shape (6,), ascending, of K̃ = D K D [N/m].
        eigenvectors: shape (6, 6), the principal twists [m; rad] as columns:
            K u_i = λ_i M u_i with M = diag(1, 1, 1, L², L², L²), ‖[v; L ω]‖ = 1.
        rank: numerical rank of K.
        problem: the model it was computed from.
    """

    matrix: np.ndarray
    contact_stiffness: np.ndarray
    center: np.ndarray
    length: float
    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    rank: int
    problem: ComplianceProblem

    @property
    def free_motions(self) -> np.ndarray:
        """Shape (6, 6 − rank), twists the grasp does not resist (K u = 0)."""
        return self.eigenvectors[:, : 6 - self.rank]

    @property
    def is_full_rank(self) -> bool:
        """True when the grasp resists every small displacement of the object."""
        return self.rank == 6

    @cached_property
    def translational(self) -> tuple[np.ndarray, np.ndarray]:
        """Principal translational stiffnesses (3,) [N/m], ascending, and directions (3, 3)."""
        return sym_eig(np.ascontiguousarray(self.matrix[:3, :3]))

    @property
    def translational_stiffness(self) -> np.ndarray:
        """Shape (3,), eigenvalues of K's translation block [N/m], ascending."""
        return self.translational[0]

    @property
    def stiffness_min(self) -> float:
        """The smallest principal translational stiffness [N/m]."""
        return float(self.translational[0][0])

    @cached_property
    def rotational_stiffness(self) -> np.ndarray:
        """Shape (3,), eigenvalues of K's rotation block about the centre [N m/rad], ascending."""
        return sym_eigvals(np.ascontiguousarray(self.matrix[3:, 3:]))

    # -- solves ------------------------------------------------------------------
    def _scale(self) -> np.ndarray:
        return rotation_scale(self.length)

    def displacement(self, wrench: npt.ArrayLike) -> np.ndarray:
        """The object's twist Δu (6,) [m; rad] under the external wrench Δw (6,) [N; N m].

        Solves K Δu = Δw. If K is rank deficient the part of Δu along
        :attr:`free_motions` is undetermined and returned as 0; a wrench with a
        component along them raises :class:`SingularGrasp`.
        """
        w = wrench_vector("wrench", wrench)
        return self.pseudo_solve(w, f"the displacement under the wrench {w.tolist()}")

    @cached_property
    def pseudo_inverse(self) -> np.ndarray:
        """K⁺ = Σ_{λ_i > 0} u_i u_iᵀ / λ_i, shape (6, 6): the D-scaled pseudo-inverse.

        With K̃ = D K D = W Λ Wᵀ and u_i = D w_i, K⁺ = D K̃⁺ D; K⁺ = K⁻¹ at full rank.
        """
        r = self.rank
        U = self.eigenvectors[:, 6 - r :]
        out = (U / self.eigenvalues[6 - r :]) @ U.T
        out.setflags(write=False)
        return out

    def pseudo_solve(self, w: np.ndarray, what: str | None = "the solve") -> np.ndarray:
        """Δu = K⁺ w for ``w`` (6,) or (6, k).

        With ``what`` (a description for the error), a ``w`` with a component
        along the free motions raises :class:`SingularGrasp`, as in
        :meth:`displacement`; ``what=None`` skips that check.
        """
        r = self.rank
        if r < 6 and what is not None:
            lost = np.abs(self.free_motions.T @ w)  # = W₀ᵀ D w, the scaled free components
            size = np.linalg.norm((w.T * self._scale()).T, axis=0)
            if (lost > 1e-8 * np.maximum(size, 1e-300)).any():
                raise SingularGrasp(
                    what, self.free_motions, "the wrench pushes along them; add contacts or a soft finger"
                )
        return self.pseudo_inverse @ w

    def compliance(self) -> np.ndarray:
        """K⁻¹, shape (6, 6) [m/N | m/(N m) ; rad/N | rad/(N m)]; SingularGrasp if rank < 6."""
        if self.rank < 6:
            raise SingularGrasp("the grasp compliance K⁻¹", self.free_motions)
        return self.pseudo_solve(np.eye(6))

    def translational_compliance(self) -> np.ndarray:
        """Shape (3, 3) [m/N]: how far the centre moves per newton of force through it.

        The translation block of K⁻¹ (the object free to turn). Defined also for a
        rank-deficient K whose free motions are rotations about axes through the
        centre (e.g. a two-finger pinch about its contact line); otherwise
        :class:`SingularGrasp`.
        """
        forces = np.vstack([np.eye(3), np.zeros((3, 3))])
        if self.rank < 6:
            v = np.linalg.norm(self.free_motions[:3], axis=0)
            if (v > 1e-8).any():
                raise SingularGrasp(
                    "the translational compliance at the centre",
                    self.free_motions,
                    "a force through the centre moves the object freely; choose a centre on the free rotation axis",
                )
        return self.pseudo_solve(forces, "the translational compliance")[:3]

    # -- checks ---------------------------------------------------------------------
    def residuals(self) -> dict[str, float]:
        """Relative residuals of the defining identities (all ~1e-15 when consistent)."""
        p, K = self.problem, self.matrix
        Kc = self.contact_stiffness
        M = rotation_scale(self.length) ** -2
        U = self.eigenvectors
        nK = np.linalg.norm(K)
        return {
            "symmetry": relative(np.linalg.norm(K - K.T), nK),
            "K = G Kc Gᵀ": relative(np.linalg.norm(K - p.G @ Kc @ p.G.T), nK),
            "Kc C = I": relative(np.linalg.norm(Kc @ p.C - np.eye(p.nc)), 1.0),
            "K u = λ M u": relative(np.linalg.norm(K @ U - (M[:, None] * U) * self.eigenvalues), nK),
            "K free = 0": relative(np.linalg.norm(K @ self.free_motions), nK),
        }

    def check(self, tol: float = 1e-9) -> bool:
        """True when every residual is below ``tol``."""
        return max(self.residuals().values()) <= tol


def rotation_scale(length: float) -> np.ndarray:
    """D's diagonal (6,): 1 for the translation, 1/L for the rotation coordinates."""
    r = 1.0 / length
    return np.array([1.0, 1.0, 1.0, r, r, r])


def wrench_vector(name: str, value: object) -> np.ndarray:
    """``value`` as a finite wrench (6,) [N, N m]; :class:`~fivehand.InvalidParameter` naming ``name`` otherwise."""
    try:
        w = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter(name, value, "6 finite numbers [N; N m]") from None
    if w.shape != (6,) or not np.isfinite(w).all():
        raise InvalidParameter(name, value, "6 finite numbers [N; N m]")
    return w


def _inverse_factor(problem: ComplianceProblem) -> np.ndarray:
    Rinv = cholesky_inverse_factor(problem.C)
    if Rinv is None:  # pragma: no cover - C = Ks⁻¹ + PSD is positive definite
        raise InvalidParameter("contact compliance", "not positive definite", "positive springs")
    return Rinv


def grasp_stiffness(problem: ComplianceProblem) -> GraspStiffness:
    """The :class:`GraspStiffness` of ``problem`` (formulas in the module docstring)."""
    Rinv = _inverse_factor(problem)  # C = Rᵀ R: Kc = R⁻¹ R⁻ᵀ, K = (G R⁻¹)(G R⁻¹)ᵀ, symmetric
    Kc = Rinv @ Rinv.T
    GR = problem.G @ Rinv
    K = GR @ GR.T
    L = problem.length
    d = rotation_scale(L)
    lam, W = sym_eig(K * (d[:, None] * d))
    top = max(float(lam[-1]), 0.0)
    rank = int(np.count_nonzero(lam > RANK_RTOL * top)) if top > 0 else 0
    lam = np.where(lam > RANK_RTOL * top, lam, 0.0) if rank < 6 else lam
    U = W * d[:, None]
    for a in (K, Kc, lam, U):
        a.setflags(write=False)
    return GraspStiffness(K, Kc, problem.center, L, lam, U, rank, problem)

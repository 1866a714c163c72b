"""Grasp quality indices of the grasp matrix and the hand (SynGrasp's quality measures).

* ``sigma_min_G`` (``SGminSVG``): the smallest singular value of G; 0 when the
  contacts cannot balance some wrench direction. Larger is farther from a
  singular grasp.
* ``isotropy`` (``SGgraspIsotropyIndex``): σ_min(G) / σ_max(G) in [0, 1]; 1
  for a grasp whose contact forces all contribute alike.
* ``manipulability_volume`` (``SGmanipEllipsoidVolume``): √det(H Hᵀ) = ∏ σ_i(H)
  with H = (G Gᵀ)⁻¹ G J S, the map from the reference velocities to the
  object twist of the rigid, least-squares grasp (the unit ball's constant is
  left out, as in SynGrasp); 0 when G or H is rank deficient.

G's torque rows are divided by a torque length ρ [m] first (default 1 m:
physical units, as SynGrasp). In physical units σ(G) mixes 1 (forces) and
the contact distances from the centre [m] (torques): for a grasp smaller
than 1 m, σ_min(G) is set by its size. ``torque_length=problem.length`` gives
scale-free values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._util.validation import positive_number
from ._linalg import rank_of, singular_values, spd_logdet
from .problem import ComplianceProblem


@dataclass(frozen=True)
class GraspIndices:
    """The quality indices of one grasp (module docstring).

    Attributes:
        sigma_min_G: smallest singular value of the scaled G.
        sigma_max_G: largest singular value of the scaled G.
        isotropy: sigma_min_G / sigma_max_G.
        manipulability_volume: ∏ σ_i(H), H = (G Gᵀ)⁻¹ G J S.
        rank_G: numerical rank of G.
        torque_length: ρ [m] the torque rows of G were divided by.
    """

    sigma_min_G: float
    sigma_max_G: float
    isotropy: float
    manipulability_volume: float
    rank_G: int
    torque_length: float


def scaled_grasp_matrix(G: np.ndarray, torque_length: float = 1.0) -> np.ndarray:
    """G with its torque rows divided by ``torque_length`` ρ [m], shape (6, nc)."""
    rho = (
        torque_length
        if type(torque_length) is float and 0.0 < torque_length < np.inf
        else positive_number("torque_length", torque_length, "m")
    )
    return G if rho == 1.0 else np.vstack([G[:3], G[3:] / rho])


def sigma_min_G(G: np.ndarray, torque_length: float = 1.0) -> float:
    """The smallest singular value of G (torque rows / ρ); 0 if G has fewer than 6 columns."""
    s = singular_values(scaled_grasp_matrix(np.asarray(G, dtype=float), torque_length))
    return float(s[5]) if s.size >= 6 else 0.0


def grasp_singular_values(problem: ComplianceProblem, torque_length: float = 1.0) -> np.ndarray:
    """Singular values of ``problem`` 's G with torque rows / ρ, descending (6,) at most."""
    if torque_length == 1.0:
        return problem.G_svd[1]  # shared with the subspaces
    return singular_values(scaled_grasp_matrix(problem.G, torque_length))


def grasp_indices(problem: ComplianceProblem, torque_length: float = 1.0) -> GraspIndices:
    """The :class:`GraspIndices` of ``problem`` 's G and J (torque rows of G / ρ)."""
    rho = (
        torque_length
        if type(torque_length) is float and 0.0 < torque_length < np.inf
        else positive_number("torque_length", torque_length, "m")
    )
    Gs = scaled_grasp_matrix(problem.G, rho)
    s = grasp_singular_values(problem, rho)
    smax = float(s[0]) if s.size else 0.0
    smin = float(s[5]) if s.size >= 6 else 0.0
    rank = rank_of(s)
    volume = 0.0
    if rank == 6:  # det(H Hᵀ) = det(G J S Sᵀ Jᵀ Gᵀ) / det(G Gᵀ)², det(G Gᵀ) = ∏ σ_i²
        GJS = Gs @ (problem.J if problem.synergies is None else problem.J @ problem.S)
        num = spd_logdet(GJS @ GJS.T)
        if num is not None:
            volume = float(np.exp(0.5 * num - 2.0 * float(np.add.reduce(np.log(s[:6])))))
    iso = smin / smax if smax > 0 else 0.0
    return GraspIndices(smin, smax, iso, volume, rank, float(rho))

"""Manipulability ellipsoids of a compliant grasp and of each contact's finger.

An :class:`Ellipsoid` is {Σ_i s_i a_i d_i : Σ s_i² <= 1}: semi-axes a_i along
orthonormal directions d_i.

* **Grasp, kinematic** (SynGrasp's ``SGkinManipulability``; Prattichizzo,
  Malvezzi, Gabiccini, Bicchi, RAS 2012): the object twists Δu = V_r Δr
  produced by the rigid-body reference changes Δr (no contact-force change)
  of unit norm ‖Δr‖ <= 1 rad. 6-D, [m; rad] per rad.
* **Grasp, force**: the external wrenches Δw the grasp resists, its references
  held, with actuation forces of unit norm ‖Δσ‖ <= 1 N m (Δσ = Sᵀ Jᵀ Δλ;
  joint torques without synergies): {Δw : ‖Σ_w Δw‖ <= 1}. 6-D, [N; N m] per
  N m; an axis is infinite where the structure alone carries the wrench.
* **Per contact** (Yoshikawa 1985): the velocities J_i q̇ of the contact point
  on its finger for ‖q̇‖ <= 1 rad/s (semi-axes σ_k(J_i) [m/rad]) and the forces
  it exerts for joint torques ‖τ‖ <= 1 N m (semi-axes 1/σ_k [N per N m]).

The 6-D ellipsoids mix units as SynGrasp's do (unit weights); their
:meth:`Ellipsoid.project` onto the translation rows is unit-clean.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..hand.names import FINGERS
from ._linalg import rank_of, relative, svd, sym_eig
from .quasistatic import QuasistaticMaps, frobenius
from .subspaces import GraspSubspaces


@dataclass(frozen=True, eq=False)
class Ellipsoid:
    """Semi-axes ``semi_axes`` (k,) (descending, ``inf`` allowed) along ``directions`` (d, k)."""

    directions: np.ndarray
    semi_axes: np.ndarray

    @property
    def dim(self) -> int:
        """d, the dimension of the space."""
        return int(self.directions.shape[0])

    @property
    def volume(self) -> float:
        """Volume of the d-ellipsoid, V_d ∏ a_i (0 if flat, inf if unbounded)."""
        d = self.dim
        if self.semi_axes.size < d or (self.semi_axes == 0).any():
            return 0.0
        unit_ball = math.pi ** (d / 2) / math.gamma(d / 2 + 1)
        return float(unit_ball * np.prod(self.semi_axes))

    def matrix(self) -> np.ndarray:
        """The map M (d, k) of the unit ball onto the ellipsoid: directions · diag(semi-axes)."""
        return self.directions * self.semi_axes

    def project(self, rows: slice | Sequence[int] | np.ndarray = slice(0, 3)) -> Ellipsoid:
        """The ellipsoid's shadow on the coordinates ``rows`` (default the translation)."""
        finite = np.isfinite(self.semi_axes)
        M = self.directions[rows][:, finite] * self.semi_axes[finite]
        out = image_ellipsoid(M)
        if not finite.all():  # unbounded along the infinite axes' shadows
            Dinf = self.directions[rows][:, ~finite]
            u, s, _ = svd(Dinf, full=False)
            r = rank_of(s)
            extra = Ellipsoid(u[:, :r], np.full(r, np.inf))
            return _merge(extra, out)
        return out


def _merge(unbounded: Ellipsoid, bounded: Ellipsoid) -> Ellipsoid:
    U = unbounded.directions
    M = bounded.matrix()
    M = M - U @ (U.T @ M)
    b = image_ellipsoid(M)
    return Ellipsoid(np.hstack([U, b.directions]), np.concatenate([unbounded.semi_axes, b.semi_axes]))


#: Semi-axes below ``ELLIPSOID_RTOL`` times the scale count as 0 (images) or ∞ (preimages):
#: the axes come from the eigen-decomposition of a Gram matrix (6 x 6 at most), which
#: resolves singular values down to ~1e-8 of the largest.
ELLIPSOID_RTOL = 1e-8


def _gram_axes(M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Singular values (ascending) and left singular vectors of ``M`` (d, n) from eigh(M Mᵀ)."""
    w, U = sym_eig(M @ M.T)
    np.maximum(w, 0.0, out=w)
    return np.sqrt(w), U


def _right_axes(F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Singular values (ascending, d of them) and right singular vectors (d, d) of ``F`` (p, d).

    From the SVD of F itself, not from eigh(Fᵀ F): the preimage's long axes are F's smallest
    singular values, which a Gram matrix resolves only to ~1e-16 σ_max²/σ_min² relative.
    """
    p, d = F.shape
    _, s, vt = svd(F, full=p < d)
    if s.size < d:
        s = np.concatenate([s, np.zeros(d - s.size)])
    return s[::-1], vt.T[:, ::-1]


def image_ellipsoid(M: np.ndarray, scale: float | None = None) -> Ellipsoid:
    """{M x : ‖x‖ <= 1} for ``M`` (d, n).

    The semi-axes are the singular values of M (those above :data:`ELLIPSOID_RTOL`
    times ``scale``, default the largest), descending.
    """
    if M.size == 0:
        return Ellipsoid(np.zeros((M.shape[0], 0)), np.zeros(0))
    s, U = _gram_axes(M)
    top = float(s[-1]) if scale is None else float(scale)
    if top > 0 and s[0] > ELLIPSOID_RTOL * top:  # every axis kept
        return Ellipsoid(U[:, ::-1].copy(), s[::-1].copy())
    keep = s > ELLIPSOID_RTOL * top if top > 0 else np.zeros(s.size, bool)
    return Ellipsoid(U[:, keep][:, ::-1].copy(), s[keep][::-1].copy())


def preimage_ellipsoid(F: np.ndarray, basis: np.ndarray | None = None, scale: float | None = None) -> Ellipsoid:
    """{y : ‖F y‖ <= 1} for ``F`` (p, d): semi-axes 1/σ_i, ``inf`` along null(F), descending.

    With ``basis`` (d, b) orthonormal, only y in its span (the ellipsoid is flat
    outside). ``scale`` as in :func:`image_ellipsoid`.
    """
    Fb = F if basis is None else F @ basis
    s, V = _right_axes(Fb)
    top = float(s[-1]) if scale is None else float(scale)
    alive = s > ELLIPSOID_RTOL * top if top > 0 else np.zeros(s.size, bool)
    semi = np.full(s.size, np.inf)
    semi[alive] = 1.0 / s[alive]  # ascending σ: unbounded first, then descending
    return Ellipsoid(V.copy() if basis is None else basis @ V, semi)


@functools.lru_cache(maxsize=512)
def finger_of(link: str | None) -> str | None:
    """The finger a link belongs to (``None`` for the palm or an unnamed link)."""
    if link is None:
        return None
    return next((f for f in FINGERS if link.startswith(f + "_")), None)


@dataclass(frozen=True, eq=False)
class ContactManipulability:
    """The manipulability of one contact point on its finger.

    Attributes:
        index: the contact's index.
        link: its link (``None`` for a problem from bare matrices).
        finger: the finger of the link, or ``None`` (palm).
        singular_values: shape (3,), σ_k(J_i) descending [m/rad].
        directions: shape (3, 3), the matching unit directions (columns).
    """

    index: int
    link: str | None
    finger: str | None
    singular_values: np.ndarray
    directions: np.ndarray

    def _alive(self) -> np.ndarray:
        s = self.singular_values
        return s > ELLIPSOID_RTOL * max(float(s[0]), 1e-300)

    @property
    def velocity(self) -> Ellipsoid:
        """3-D ellipsoid of point velocities [m/rad] for ‖q̇‖ <= 1 (semi-axes σ_k)."""
        alive = self._alive()
        return Ellipsoid(self.directions[:, alive], self.singular_values[alive])

    @property
    def force(self) -> Ellipsoid:
        """3-D ellipsoid of forces [N per N m] for ‖τ‖ <= 1 (semi-axes 1/σ_k, ∞ where σ_k = 0)."""
        alive = self._alive()[::-1]
        s = self.singular_values[::-1]
        semi = np.full(3, np.inf)
        semi[alive] = 1.0 / s[alive]
        return Ellipsoid(self.directions[:, ::-1], semi)


@dataclass(frozen=True, eq=False)
class GraspManipulability:
    """Kinematic and force manipulability of the grasp, and of each contact.

    Attributes:
        kinematic: 6-D ellipsoid of object twists (module docstring).
        force: 6-D ellipsoid of resisted external wrenches.
        contact_singular_values: shape (m, 3), σ_k(J_i) of each contact, descending [m/rad].
        contact_directions: shape (m, 3, 3), the matching unit directions (columns).
        maps: the quasi-static maps they come from.
        subspaces: the subspaces (rigid-body motions) they come from.
    """

    kinematic: Ellipsoid
    force: Ellipsoid
    contact_singular_values: np.ndarray
    contact_directions: np.ndarray
    maps: QuasistaticMaps
    subspaces: GraspSubspaces

    @cached_property
    def contacts(self) -> tuple[ContactManipulability, ...]:
        """One :class:`ContactManipulability` per contact."""
        p = self.maps.problem
        links = p.links or (None,) * p.n_contacts
        return tuple(
            ContactManipulability(i, link, finger_of(link), self.contact_singular_values[i], self.contact_directions[i])
            for i, link in enumerate(links)
        )

    def residuals(self) -> dict[str, float]:
        """Relative residuals: each ellipsoid reproduces the map it describes (~1e-15)."""
        p = self.maps.problem
        n = np.linalg.norm
        U = self.maps.object_motion[0] @ self.subspaces.rigid_body_motions.reference
        Mk = self.kinematic.matrix()
        out = {"kinematic M Mᵀ = U Uᵀ": relative(n(Mk @ Mk.T - U @ U.T), self.maps.motion_scale**2)}
        F = self.maps.synergy_forces[1]
        finite = np.isfinite(self.force.semi_axes)
        edge = F @ (self.force.directions[:, finite] * self.force.semi_axes[finite])
        out["force ‖Σ_w a_i d_i‖ = 1"] = float(np.max(np.abs(np.linalg.norm(edge, axis=0) - 1.0), initial=0.0))
        worst = 0.0
        for c in self.contacts:
            Ji = p.contact_part(p.J, c.index)[:3]
            M = c.velocity.matrix()
            worst = max(worst, relative(n(M @ M.T - Ji @ Ji.T), n(Ji @ Ji.T)))
        out["contacts M Mᵀ = J_i J_iᵀ"] = worst
        return out

    def check(self, tol: float = 1e-9) -> bool:
        """True when every residual is below ``tol``."""
        return max(self.residuals().values()) <= tol


def contact_singular_values(maps: QuasistaticMaps) -> tuple[np.ndarray, np.ndarray]:
    """σ_k(J_i) (m, 3) descending and their directions (m, 3, 3), from eigh(J_i J_iᵀ)."""
    p = maps.problem
    J, m = p.J, p.n_contacts
    # hard fingers' rows are contact by contact: a view, no gather
    blocks = J.reshape(m, 3, J.shape[1]) if J.shape[0] == 3 * m else J[p.translation_index]  # (m, 3, nv)
    w, V = np.linalg.eigh(blocks @ blocks.transpose(0, 2, 1))
    np.maximum(w, 0.0, out=w)
    return np.sqrt(w[:, ::-1]), V[:, :, ::-1]


def grasp_manipulability(maps: QuasistaticMaps, subspaces: GraspSubspaces) -> GraspManipulability:
    """The :class:`GraspManipulability` of a grasp from its maps and subspaces."""
    stiffness = maps.stiffness
    kin = image_ellipsoid(
        subspaces.rigid_body_motions.object_motion,  # V_r ker(P_r)
        scale=maps.motion_scale,
    )
    basis = None
    if stiffness.rank < 6:  # only the wrenches the grasp resists: range(K) = range(G)
        u, s, _ = maps.problem.G_svd
        basis = u[:, : rank_of(s)]
    p = maps.problem
    Pw = maps.contact_forces[1]
    JS = p.J if p.synergies is None else p.J @ p.S
    force = preimage_ellipsoid(maps.synergy_forces[1], basis, scale=frobenius(JS) * frobenius(Pw))
    sigma, directions = contact_singular_values(maps)
    return GraspManipulability(kin, force, sigma, directions, maps, subspaces)

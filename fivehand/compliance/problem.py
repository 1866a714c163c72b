"""The linear compliant-grasp model of one grasp, built apart from its analyses.

Coordinates, the same for every analysis (wrist frame, small displacements):

* contact i has 3 coordinates, the force λ_i the finger applies on the object
  [N] (and the stretch of its springs [m]), plus for a soft finger (``sfc``) a
  4th, the moment about n_i [N m] (and the relative rotation about n_i [rad]);
  they are stacked in contact order, nc = Σ (3 | 4);
* the object's displacement u = [Δc; Δθ] (6,): the translation of the centre c
  [m] and the small rotation [rad]; a wrench w = [f; τ] (6,) about c [N; N m];
* G (6, nc): w = G λ, block [I₃; [p_i − c]ₓ] (and [0; n_i] for the torsion);
* J (nc, nv): the velocity of each contact point fixed on its link, rows
  J_lin,i (3) (and n_iᵀ J_ang,i for a soft finger), from
  :func:`fivehand.kinematics.jacobians.link_point_jacobians`; G from
  :func:`fivehand.grasp.grasp_matrix.grasp_matrix_from_offsets`.

The model (Prattichizzo, Malvezzi, Bicchi 2010-2012; SynGrasp's
``SGquasistatic``), linearised about an equilibrium with the geometric terms of
the preload neglected::

    G Δλ = −Δw                       object equilibrium (Δw: external wrench)
    Δλ   = Ks (J Δq − Gᵀ Δu)         contact springs
    Δτ   = Jᵀ Δλ                     joint torques balancing the contacts
    Δτ   = Kq (S Δz − Δq)            joint servos about the reference S Δz
    Δσ   = Sᵀ Δτ = Kz (Δz_r − Δz)    synergy actuators

Without synergies S = I, Kz = ∞ and Δz = Δz_r is the joint reference change.
Compliances (inverses) are stored, so a rigid joint or synergy is a 0:
Cθ = Kq⁻¹ + S Kz⁻¹ Sᵀ (nv, nv) and the equivalent contact compliance
C = Ks⁻¹ + J Cθ Jᵀ (nc, nc), whose inverse Kc the analyses use.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .._util.errors import InvalidParameter
from .._util.linalg import cached_constant, eye
from ..grasp.grasp_matrix import grasp_matrix_from_offsets
from ..hand.tables import parent_joint
from ..kinematics.jacobians import link_point_jacobians
from ._linalg import svd
from .contacts import HandContact, as_hand_contacts, contact_arrays, vector3
from .stiffness import ContactStiffness, PadModel, contact_stiffness, joint_stiffness, stiffness_vector
from .synergies import Synergies

if TYPE_CHECKING:
    from ..hand import Hand

#: Smallest characteristic length [m] (a grasp whose contacts all sit at its centre).
MIN_LENGTH = 1e-3


@dataclass(frozen=True, eq=False)
class ComplianceProblem:
    """Everything the analyses of one grasp need, as matrices (module docstring).

    Attributes:
        G: shape (6, nc), grasp matrix about ``center``.
        J: shape (nc, nv), hand Jacobian of the contact coordinates [m/rad; rad/rad].
        Cs: shape (nc, nc), block-diagonal contact compliance Ks⁻¹ [m/N; rad/(N m)].
        cq: shape (nv,), joint compliance 1/Kq [rad/(N m)] (0: rigid joint).
        S: shape (nv, nr), joint-reference map (the synergy matrix, or I).
        cz: shape (nr,), synergy compliance 1/Kz [rad/(N m)] (0 without synergies).
        center: shape (3,), the reference point c of twists and wrenches [m].
        length: L [m], the largest contact distance from c (at least ``MIN_LENGTH``);
            rotations are scaled by it where a rank or an eigenvector needs one unit.
        positions, normals: shape (m, 3), contact points [m] and inward unit normals.
        models: the m contact models (``"pcwf"`` | ``"sfc"``).
        links: the m contact links (``None`` for a problem built from bare matrices).
        stiffness: the contact springs.
        kq: shape (nv,), joint stiffness [N m/rad] (``inf``: rigid).
        synergies: the :class:`Synergies`, or ``None``.
    """

    G: np.ndarray
    J: np.ndarray
    Cs: np.ndarray
    cq: np.ndarray
    S: np.ndarray
    cz: np.ndarray
    center: np.ndarray
    length: float
    positions: np.ndarray
    normals: np.ndarray
    models: tuple[str, ...]
    links: tuple[str, ...] | None
    stiffness: ContactStiffness
    kq: np.ndarray
    synergies: Synergies | None

    @property
    def n_contacts(self) -> int:
        """m, the number of contacts."""
        return len(self.models)

    @property
    def nc(self) -> int:
        """Number of stacked contact coordinates."""
        return int(self.G.shape[1])

    @property
    def nv(self) -> int:
        """Number of joints."""
        return int(self.J.shape[1])

    @property
    def nr(self) -> int:
        """Number of reference inputs: synergies, or joints."""
        return int(self.S.shape[1])

    @cached_property
    def slices(self) -> tuple[slice, ...]:
        """Where each contact's coordinates sit in the stacked vectors."""
        starts = self.translation_index[:, 0]
        return tuple(
            slice(int(a), int(a) + (4 if m == "sfc" else 3)) for a, m in zip(starts, self.models, strict=False)
        )

    @cached_property
    def translation_index(self) -> np.ndarray:
        """Shape (m, 3), the stacked indices of each contact's force (or stretch) components."""
        return coordinate_indices(self.models)[0]

    @cached_property
    def torsion_index(self) -> np.ndarray:
        """Shape (m,), the stacked index of each contact's torsional coordinate, −1 if none."""
        return coordinate_indices(self.models)[1]

    @cached_property
    def Ctheta(self) -> np.ndarray:
        """Cθ = Kq⁻¹ + S Kz⁻¹ Sᵀ, shape (nv, nv) [rad/(N m)]."""
        C = (self.S * self.cz) @ self.S.T if self.cz.any() else np.zeros((self.nv, self.nv))
        C[np.diag_indices(self.nv)] += self.cq
        return C

    @cached_property
    def C(self) -> np.ndarray:
        """Equivalent contact compliance Ks⁻¹ + J Cθ Jᵀ, shape (nc, nc)."""
        if self.cz.any():
            return self.Cs + self.J @ self.Ctheta @ self.J.T
        return self.Cs + (self.J * self.cq) @ self.J.T

    @cached_property
    def Ks(self) -> np.ndarray:
        """Block-diagonal contact stiffness, shape (nc, nc) [N/m; N m/rad]."""
        K = np.zeros((self.nc, self.nc))
        for i, (sl, n) in enumerate(zip(self.slices, self.normals, strict=False)):
            K[sl.start : sl.start + 3, sl.start : sl.start + 3] = self.stiffness.block(i, n)
            if sl.stop - sl.start == 4:
                K[sl.start + 3, sl.start + 3] = self.stiffness.torsional[i]
        return K

    @cached_property
    def G_svd(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Full SVD ``U (6, 6), s, Vt (nc, nc)`` of G (shared by the subspaces and indices)."""
        return svd(self.G, full=True)

    def contact_part(self, x: np.ndarray, i: int) -> np.ndarray:
        """Contact ``i`` 's coordinates of a stacked vector (or rows of a matrix) ``x``."""
        return np.asarray(x)[self.slices[i]]


# -- building ---------------------------------------------------------------------
@functools.lru_cache(maxsize=256)
def _coordinate_indices(models: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    width = np.array([4 if m == "sfc" else 3 for m in models])
    start = np.concatenate([[0], np.cumsum(width)[:-1]])
    trans = start[:, None] + np.arange(3)
    tors = np.where(width == 4, start + 3, -1)
    trans.setflags(write=False)
    tors.setflags(write=False)
    return trans, tors


def coordinate_indices(models: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Stacked indices (m, 3) of each contact's 3 components and (m,) of its torsion (−1: none)."""
    return _coordinate_indices(tuple(models))


@functools.lru_cache(maxsize=256)
def _block_positions(models: tuple[str, ...]) -> np.ndarray:
    """Flat indices into an (nc, nc) matrix of the contacts' 3 x 3 blocks, shape (m, 3, 3)."""
    trans = coordinate_indices(models)[0]
    nc = len(models) * 3 + models.count("sfc")
    out = trans[:, :, None] * nc + trans[:, None, :]
    out.setflags(write=False)
    return out


def _contact_compliance(
    normals: np.ndarray, models: tuple[str, ...], tors: np.ndarray, ks: ContactStiffness, nc: int
) -> np.ndarray:
    nn = normals[:, :, None] * normals[:, None, :]
    blocks = nn * (1.0 / ks.normal - 1.0 / ks.tangential)[:, None, None] + _EYE3 / ks.tangential[:, None, None]
    Cs = np.zeros((nc, nc))
    Cs.put(_block_positions(models), blocks)
    soft = tors >= 0
    if soft.any():
        Cs[tors[soft], tors[soft]] = 1.0 / ks.torsional[soft]
    return Cs


_EYE3 = np.eye(3)
_EYE3.setflags(write=False)


def _stacked_jacobian(
    J_lin: np.ndarray, J_ang: np.ndarray | None, normals: np.ndarray, trans: np.ndarray, tors: np.ndarray, nc: int
) -> np.ndarray:
    soft = tors >= 0
    if not soft.any():
        return J_lin
    J = np.zeros((nc, J_lin.shape[1]))
    J[trans.ravel()] = J_lin
    assert J_ang is not None, "soft-finger contacts need J_ang"  # validated by the callers
    Ja = J_ang.reshape(len(normals), 3, -1)[soft]
    J[tors[soft]] = np.einsum("ki,kij->kj", normals[soft], Ja)
    return J


@functools.lru_cache(maxsize=64)
def _hard_block_positions(m: int) -> np.ndarray:
    """The flat positions of m hard fingers' 3 x 3 blocks in a (3m, 3m) matrix."""
    return _block_positions(("pcwf",) * m)


def _hard_contact_compliance(normals: np.ndarray, ks: ContactStiffness) -> np.ndarray:
    """Cs (3m, 3m) of hard fingers: blocks n nᵀ (1/k_n − 1/k_t) + I / k_t."""
    m = len(normals)
    inv_t = 1.0 / ks.tangential
    a = 1.0 / ks.normal - inv_t
    blocks = normals[:, :, None] * (normals * a[:, None])[:, None, :]
    blocks += _EYE3 * inv_t[:, None, None]
    Cs = np.zeros((3 * m, 3 * m))
    Cs.put(_hard_block_positions(m), blocks)
    return Cs


@cached_constant
def _zeros(n: int) -> np.ndarray:
    return np.zeros(n)


def _as_synergies(synergies: Any, nv: int) -> Synergies | None:
    if synergies is None:
        return None
    if not isinstance(synergies, Synergies):
        synergies = Synergies(synergies)
    if synergies.matrix.shape[0] != nv:
        raise InvalidParameter("synergies.shape", synergies.matrix.shape, f"({nv}, s)")
    return synergies


def assemble_problem(
    positions: np.ndarray,
    normals: np.ndarray,
    models: Sequence[str],
    J_lin: np.ndarray,
    J_ang: np.ndarray | None,
    ks: ContactStiffness,
    kq: np.ndarray,
    center: Any = None,
    synergies: Any = None,
    links: Sequence[str] | None = None,
) -> ComplianceProblem:
    """A :class:`ComplianceProblem` from validated arrays (see :func:`problem_from_jacobians`)."""
    m = len(models)
    if len(ks) != m:
        raise InvalidParameter("ks", f"springs for {len(ks)} contacts", f"springs for {m} contacts")
    c = np.add.reduce(positions, axis=0) * (1.0 / m) if center is None else vector3("center", center, "m")
    d = positions - c
    length = max(math.sqrt(np.maximum.reduce(np.add.reduce(d * d, axis=1))), MIN_LENGTH)
    models = tuple(models)
    trans, tors = coordinate_indices(models)
    soft = tors >= 0
    G = grasp_matrix_from_offsets(d, normals, soft).T.copy()
    if "sfc" in models:
        nc = G.shape[1]
        J = _stacked_jacobian(J_lin, J_ang, normals, trans, tors, nc)
        Cs = _contact_compliance(normals, models, tors, ks, nc)
    else:  # hard fingers: contiguous 3 x 3 blocks, filled from templates
        nc = 3 * m
        J = J_lin
        Cs = _hard_contact_compliance(normals, ks)
    nv = J.shape[1]
    syn = _as_synergies(synergies, nv)
    S = eye(nv) if syn is None else syn.matrix  # read-only, shared
    cz = _zeros(nv) if syn is None else 1.0 / cast(np.ndarray, syn.kz)  # Synergies makes kz an array (s,)
    for a in (G, J, Cs, c, positions, normals):
        a.setflags(write=False)
    problem = ComplianceProblem(
        G,
        J,
        Cs,
        1.0 / kq,
        S,
        cz,
        c,
        length,
        positions,
        normals,
        tuple(models),
        None if links is None else tuple(links),
        ks,
        kq,
        syn,
    )
    problem.__dict__["translation_index"] = trans  # cached_property values, already at hand
    problem.__dict__["torsion_index"] = tors
    return problem


def problem_from_jacobians(
    positions: Any,
    normals: Any,
    J_lin: Any,
    J_ang: Any = None,
    *,
    contact_model: str | Sequence[str] = "pcwf",
    ks: Any,
    kq: Any,
    center: Any = None,
    synergies: Any = None,
) -> ComplianceProblem:
    """The model of any hand given by its contact Jacobians (no Pinocchio model needed).

    Args:
        positions: shape (m, 3), contact points [m].
        normals: shape (m, 3) (or broadcast to it), contact normals into the object.
        J_lin: shape (3m, nv), contact-point velocity Jacobians [m/rad].
        J_ang: shape (3m, nv), the links' angular-velocity Jacobians; needed for ``sfc``.
        contact_model: ``"pcwf"`` | ``"sfc"``, for all or one per contact.
        ks: a :class:`ContactStiffness`, or one k [N/m] for every spring of hard fingers.
        kq: joint stiffness [N m/rad], a number or (nv,); ``inf``: rigid.
        center: reference point c [m], default the contacts' centroid.
        synergies: a :class:`Synergies` or a matrix (nv, s), or ``None``.
    """
    P = np.asarray(positions, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 1:
        raise InvalidParameter("positions.shape", P.shape, "(m, 3) with m >= 1")
    contacts = as_hand_contacts(
        [(f"contact{i}", p, n) for i, (p, n) in enumerate(zip(P, np.broadcast_to(normals, P.shape), strict=False))],
        contact_model,
    )
    JL = np.array(J_lin, dtype=float)
    if JL.ndim != 2 or JL.shape[0] != 3 * len(contacts) or not np.isfinite(JL).all():
        raise InvalidParameter("J_lin.shape", JL.shape, f"({3 * len(contacts)}, nv), finite")
    JA = None
    if J_ang is not None:
        JA = np.array(J_ang, dtype=float)
        if JA.shape != JL.shape or not np.isfinite(JA).all():
            raise InvalidParameter("J_ang.shape", JA.shape, f"{JL.shape}, finite")
    models = [c.model for c in contacts]
    if "sfc" in models and JA is None:
        raise InvalidParameter("J_ang", None, f"an array {JL.shape}", "soft-finger contacts need it")
    if not isinstance(ks, ContactStiffness):
        if "sfc" in [c.model for c in contacts]:
            raise InvalidParameter(
                "ks", ks, "a ContactStiffness", "soft-finger contacts need a torsional stiffness [N m/rad]"
            )
        ks = ContactStiffness.uniform(len(contacts), ks, ks, 1.0)
    kq = stiffness_vector("kq", kq, JL.shape[1])
    positions = np.array([c.position for c in contacts])
    normals = np.array([c.normal for c in contacts])
    return assemble_problem(positions, normals, models, JL, JA, ks, kq, center, synergies)


# -- the hand's contact Jacobians ------------------------------------------------
def contact_jacobians(
    hand: Hand, q: np.ndarray, contacts: Sequence[HandContact]
) -> tuple[np.ndarray, np.ndarray | None]:
    """Jacobians of contact points fixed on their links, wrist axes, at ``q`` (25,).

    ``contacts``: :class:`HandContact` s (or anything with ``link`` and ``position``).

    Returns ``(J_lin, J_ang)``, each shape (3m, 25): the point's velocity
    [m/rad] and its link's angular velocity [rad/rad], the conventions of
    :func:`fivehand.kinematics.hand_jacobian` (``kind="spatial"``,
    ``point_frame="wrist"``). From Pinocchio's joint Jacobians in the WORLD
    convention [v_O; ω] (v_O: velocity of the link point at the wrist origin),
    restricted to each link's supporting joints: v_p = v_O + ω × p.
    """
    links = [c.link for c in contacts]
    return link_point_jacobians(hand, q, links, np.array([c.position for c in contacts], dtype=float))


def build_compliance_problem(
    hand: Hand,
    q: Any,
    contacts: Sequence[Any],
    *,
    contact_model: str | Sequence[str] | None = None,
    ks: ContactStiffness | PadModel | None = None,
    kq: Any = None,
    center: Any = None,
    synergies: Any = None,
) -> ComplianceProblem:
    """The compliant model of ``hand`` at ``q`` holding an object at ``contacts``.

    Args:
        hand: A :class:`fivehand.Hand`.
        q: Configuration (25,) [rad], Pinocchio's order.
        contacts: Link, point [m] and inward normal of each contact, wrist frame
            (see :func:`~fivehand.compliance.contacts.as_hand_contacts`).
        contact_model: ``"pcwf"`` (hard finger) | ``"sfc"`` (soft finger), for
            all or one per contact; ``None`` keeps each contact's own (default pcwf).
        ks: Contact springs: a :class:`ContactStiffness`, or a :class:`PadModel`
            (default ``PadModel()``) evaluated on each link's pad radius.
        kq: Joint stiffness (see :func:`~fivehand.compliance.stiffness.joint_stiffness`);
            default the servo gains of :func:`fivehand.hand.actuators.joint_gains`.
        center: Reference point c of the object's twist and wrench [m], wrist
            frame; default the contacts' centroid.
        synergies: A :class:`Synergies` or a matrix (25, s); ``None``: every joint
            reference is an input.
    """
    q = hand.check_configuration(q)
    links, positions, normals, models = contact_arrays(contacts, contact_model)
    for link in links:
        parent_joint(hand, link)  # UnknownName listing the links
    if ks is None or isinstance(ks, PadModel):
        ks = contact_stiffness(hand, links, ks)
    elif not isinstance(ks, ContactStiffness):
        raise InvalidParameter("ks", ks, "a ContactStiffness, a PadModel or None")
    kq = joint_stiffness(hand, kq)
    J_lin, J_ang = link_point_jacobians(hand, q, links, positions, angular="sfc" in models)
    return assemble_problem(positions, normals, models, J_lin, J_ang, ks, kq, center, synergies, links)

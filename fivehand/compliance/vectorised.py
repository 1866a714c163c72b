"""Grasp stiffness and grasp-matrix indices of many grasps at once, on arrays.

For B grasps that touch the object with the same m links (e.g. a family of
precision grasps, or one grasp swept over a parameter), :func:`stiffness_batch`
computes K (B, 6, 6), the principal translational stiffnesses, ``stiffness_min``
and ``sigma_min_G`` with batched numpy: only the Jacobians are computed grasp
by grasp (one ``computeJointJacobians`` each). The formulas are those of
:mod:`.grasp_stiffness` and :mod:`.indices`; per grasp the results equal
:func:`~fivehand.compliance.analyze_compliance` 's (tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from .._util.errors import InvalidParameter
from .._util.validation import choice, positive_number
from ..grasp.grasp_matrix import grasp_matrix_from_offsets
from ..hand.tables import parent_joint
from ..kinematics.jacobians import pinocchio_data, point_jacobians_from_world, support_rows
from .contacts import HAND_CONTACT_MODELS
from .problem import coordinate_indices
from .stiffness import ContactStiffness, PadModel, contact_stiffness, joint_stiffness

if TYPE_CHECKING:
    from ..hand import Hand


@dataclass(frozen=True, eq=False)
class StiffnessBatch:
    """Stiffness and indices of B grasps (see :mod:`.grasp_stiffness` and :mod:`.indices`).

    Attributes:
        K: shape (B, 6, 6), grasp stiffness about each grasp's centre.
        center: shape (B, 3), the centres [m].
        translational_stiffness: shape (B, 3), ascending eigenvalues of K's
            translation block [N/m].
        stiffness_min: shape (B,), the smallest of them [N/m].
        sigma_min_G: shape (B,), smallest singular value of G (torque rows / ρ).
        isotropy: shape (B,), σ_min(G) / σ_max(G).
        torque_length: ρ [m].
    """

    K: np.ndarray
    center: np.ndarray
    translational_stiffness: np.ndarray
    stiffness_min: np.ndarray
    sigma_min_G: np.ndarray
    isotropy: np.ndarray
    torque_length: float

    def __len__(self) -> int:
        return int(self.K.shape[0])


def _array(name: str, value: Any, shape: tuple) -> np.ndarray:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter(name, value, f"an array of shape {shape}") from None
    if a.shape != shape or not np.isfinite(a).all():
        raise InvalidParameter(f"{name}.shape", a.shape, f"{shape}, finite")
    return a


def stiffness_batch(
    hand: Hand,
    q: Any,
    links: Sequence[str],
    positions: Any,
    normals: Any,
    *,
    contact_model: str = "pcwf",
    ks: ContactStiffness | PadModel | None = None,
    kq: Any = None,
    center: Any = None,
    torque_length: float = 1.0,
) -> StiffnessBatch:
    """K, ``stiffness_min`` and ``sigma_min_G`` of B grasps with the same contact links.

    Args:
        hand: A :class:`fivehand.Hand`.
        q: shape (B, 25), configurations [rad], Pinocchio's order.
        links: the m contact links, the same for every grasp.
        positions: shape (B, m, 3), contact points, wrist frame [m].
        normals: shape (B, m, 3), normals into the object (normalised here).
        contact_model: ``"pcwf"`` | ``"sfc"`` for every contact.
        ks: contact springs, as in :func:`~fivehand.compliance.analyze_compliance` (shared by all grasps).
        kq: joint stiffness, as in :func:`~fivehand.compliance.analyze_compliance` (shared by all grasps).
        center: shape (B, 3) or (3,), the centres [m]; default each grasp's contact centroid.
        torque_length: ρ [m] for ``sigma_min_G`` and ``isotropy``.
    """
    links = [str(x) for x in links]
    m = len(links)
    if m == 0:
        raise InvalidParameter("links", links, "at least one contact link")
    for link in links:
        parent_joint(hand, link)
    Q = np.array(q, dtype=float)
    if Q.ndim != 2 or Q.shape[1] != hand.nq or Q.shape[0] < 1 or not np.isfinite(Q).all():
        raise InvalidParameter("q.shape", Q.shape, f"(B, {hand.nq}), finite")
    B = Q.shape[0]
    P = _array("positions", positions, (B, m, 3))
    N = _array("normals", normals, (B, m, 3))
    norm = np.linalg.norm(N, axis=2, keepdims=True)
    if not (norm > 1e-12).all():
        raise InvalidParameter("normals", "a zero normal", "non-zero directions")
    N = N / norm
    model = choice("contact_model", contact_model, HAND_CONTACT_MODELS)
    rho = positive_number("torque_length", torque_length, "m")
    if ks is None or isinstance(ks, PadModel):
        ks = contact_stiffness(hand, links, ks)
    elif not isinstance(ks, ContactStiffness) or len(ks) != m:
        raise InvalidParameter("ks", ks, f"a ContactStiffness of {m} contacts, a PadModel or None")
    cq = 1.0 / joint_stiffness(hand, kq)
    if center is None:
        C0 = P.mean(axis=1)
    else:
        C0 = _array("center", center, (B, 3) if np.ndim(center) == 2 else (3,))
        C0 = np.array(np.broadcast_to(C0, (B, 3)))

    # Jacobians, grasp by grasp (Pinocchio), then everything batched.
    model_, data = hand.model, pinocchio_data(hand)
    Jw = np.empty((B, 6, hand.nq))
    for b in range(B):
        pin.computeJointJacobians(model_, data, Q[b])
        Jw[b] = data.J
    soft = model == "sfc"
    J_lin, J_ang = point_jacobians_from_world(Jw, P, support_rows(hand, links), angular=soft)
    trans, tors = coordinate_indices([model] * m)
    nc = 4 * m if soft else 3 * m
    J = np.zeros((B, nc, hand.nq))
    J[:, trans.ravel()] = J_lin
    G = grasp_matrix_from_offsets(P - C0[:, None, :], N, np.full(m, soft)).swapaxes(1, 2)
    nn = N[..., :, None] * N[..., None, :]
    blocks = nn / ks.normal[None, :, None, None] + (np.eye(3) - nn) / ks.tangential[None, :, None, None]
    Cs = np.zeros((B, nc, nc))
    Cs[:, trans[:, :, None], trans[:, None, :]] = blocks
    if soft:
        assert J_ang is not None
        J[:, tors] = np.einsum("bki,bkij->bkj", N, J_ang.reshape(B, m, 3, hand.nq))
        Cs[:, tors, tors] = 1.0 / ks.torsional[None, :]
    C = Cs + (J * cq) @ J.transpose(0, 2, 1)
    L = np.linalg.cholesky(C)
    Linv = np.linalg.inv(L)
    GL = G @ Linv.transpose(0, 2, 1)  # G L⁻ᵀ: K = (G L⁻ᵀ)(G L⁻ᵀ)ᵀ is symmetric by construction
    K = GL @ GL.transpose(0, 2, 1)
    kt = np.linalg.eigvalsh(K[:, :3, :3])
    s = np.linalg.svd(scaled_grasp_matrix_batch(G, rho), compute_uv=False)
    smin = s[:, 5] if s.shape[1] >= 6 else np.zeros(B)
    iso = np.where(s[:, 0] > 0, smin / np.where(s[:, 0] > 0, s[:, 0], 1.0), 0.0)
    return StiffnessBatch(K, C0, kt, kt[:, 0].copy(), smin, iso, rho)


def scaled_grasp_matrix_batch(G: np.ndarray, torque_length: float) -> np.ndarray:
    """G (B, 6, nc) with the torque rows divided by ``torque_length``."""
    if torque_length == 1.0:
        return G
    out = G.copy()
    out[:, 3:] /= torque_length
    return out

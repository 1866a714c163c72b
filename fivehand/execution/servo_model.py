"""The quasi-static model of a grasp held by position servos: contacts as springs in series with the joints.

A position servo of stiffness ``kp_j`` [N m/rad] aimed at ``q_j + dq_j`` and a
contact spring ``Ks_k`` at each contact make, for contact forces ``lambda``
(3m,) [N] applied by the fingers on the object (wrist frame), the stacked
contact stiffness seen through the servos (SynGrasp's ``SGgraspStiffness``
without synergies; Malvezzi & Prattichizzo 2014)::

    Kc = (Ks^-1 + J Kp^-1 J^T)^-1                               (3m x 3m) [N/m]

with ``J`` (3m, 25) the contacts' point Jacobian in the wrist frame. With the
object held fixed, a servo offset ``dq`` presses the contacts with
``Kc J dq``. Let go, and loaded by an external wrench ``w`` (6,) [N, N m]
about the reference point ``c``, the object moves by ``du`` until
``G lambda + w = 0``, with ``lambda = Kc (J dq - G^T du)``; then::

    du        = (G Kc G^T)^-1 (G Kc J dq + w)
    lambda(w) = P Kc J dq - R w,      R = Kc G^T (G Kc G^T)^-1,      P = I - R G

(``du`` the translation of ``c`` and the rotation vector, to first order: a press whose forces
do not balance on the held object moves it when it is let go).

``G`` (6, 3m) the grasp matrix ``[I; [p_k - c]x]`` (unscaled torques),
``P`` projects a preload onto its internal part (``G P = 0``) and ``R w`` is
the share of the load each contact takes. Each contact is unilateral: a
contact whose predicted normal force is negative separates, and the model is
solved again without it (:func:`contact_forces`, an active-set iteration).

Units: lengths m, angles rad, forces N, stiffnesses N/m (contacts) and
N m/rad (joints); every vector in the wrist frame, joints in Pinocchio's q order.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field

import numpy as np

from .._util.errors import InvalidParameter

#: Relative singular-value cut-off of ``G Kc G^T``: directions below it are not resisted.
SINGULAR_RTOL = 1e-7
#: Relative equilibrium residual ``|G lambda + w|`` above which the contacts do not hold the object.
EQUILIBRIUM_RTOL = 1e-6
#: Tangential stiffness of a sliding contact, as a fraction of k_t: it carries a normal force only.
SLIDING_KT = 1e-9


@dataclass(frozen=True, eq=False)
class ServoContactModel:
    """A grasp's contacts, servos and springs (module doc).

    Attributes:
        links: Hand link of each contact (m,).
        points: Contact points (m, 3) [m], wrist frame.
        normals: Unit normals into the object (m, 3).
        mu: Friction coefficient of each contact (m,).
        center: The object's centre of mass (3,) [m]: the torque reference of ``G``.
        jacobian: ``J`` (3m, 25) [m/rad].
        kp: Servo stiffnesses (25,) [N m/rad].
        contact_stiffness: ``(k_n, k_t)`` [N/m] of every contact spring.
    """

    links: tuple[str, ...]
    points: np.ndarray
    normals: np.ndarray
    mu: np.ndarray
    center: np.ndarray
    jacobian: np.ndarray
    kp: np.ndarray
    contact_stiffness: tuple[float, float]

    def __post_init__(self) -> None:
        m = len(self.links)
        if self.points.shape != (m, 3) or self.normals.shape != (m, 3) or self.mu.shape != (m,):
            raise InvalidParameter(
                "contacts",
                f"<{m} links, points {self.points.shape}, normals {self.normals.shape}>",
                "m links, (m, 3) points and normals, m mu",
            )
        if self.jacobian.shape != (3 * m, len(self.kp)):
            raise InvalidParameter(
                "jacobian", f"<shape {self.jacobian.shape}>", f"(3m, nq) = ({3 * m}, {len(self.kp)})"
            )
        if not np.all(np.isfinite(self.kp) & (self.kp > 0)):
            raise InvalidParameter("kp", self.kp.tolist(), "servo stiffnesses > 0 N m/rad")
        kn, kt = self.contact_stiffness
        if not (np.isfinite(kn) and np.isfinite(kt) and kn > 0 and kt > 0):
            raise InvalidParameter("contact_stiffness", self.contact_stiffness, "(k_n, k_t) > 0 N/m")

    @property
    def m(self) -> int:
        """Number of contacts."""
        return len(self.links)

    def subset(self, keep: np.ndarray) -> ServoContactModel:
        """The model of the contacts ``keep`` (m,) bool alone, the same servos and springs.

        Raises:
            InvalidParameter: ``keep`` not one boolean per contact.
        """
        keep = np.asarray(keep)
        if keep.shape != (self.m,) or keep.dtype != bool:
            raise InvalidParameter(
                "keep",
                keep.tolist() if keep.size < 40 else f"<shape {keep.shape}>",
                f"{self.m} booleans, one per contact",
            )
        return ServoContactModel(
            tuple(link for link, k in zip(self.links, keep, strict=True) if k),
            self.points[keep],
            self.normals[keep],
            self.mu[keep],
            self.center,
            self.jacobian[_rows(self.m, keep)],
            self.kp,
            self.contact_stiffness,
        )

    def grasp_matrix(self, active: np.ndarray | None = None) -> np.ndarray:
        """``G`` (6, 3m_a) of the active contacts (all by default), torques about :attr:`center`."""
        from ..grasp.wrench import moment_blocks

        idx = np.arange(self.m) if active is None else np.flatnonzero(active)
        return moment_blocks(self.points[idx] - self.center, 1.0).reshape(3 * len(idx), 6).T.copy()

    def stiffness(self, active: np.ndarray | None = None, sliding: np.ndarray | None = None) -> np.ndarray:
        """``Kc`` (3m_a, 3m_a) [N/m] of the active contacts (module doc).

        A ``sliding`` contact (m,) keeps only its normal spring (tangential stiffness
        :data:`SLIDING_KT` of k_t).
        """
        rows = _rows(self.m, active)
        J = self.jacobian[rows]
        kn, kt = self.contact_stiffness
        C = (J / self.kp) @ J.T
        for j, k in enumerate(np.arange(self.m) if active is None else np.flatnonzero(active)):
            n = self.normals[k]
            nn = np.outer(n, n)
            kt_k = kt * SLIDING_KT if sliding is not None and sliding[k] else kt
            C[3 * j : 3 * j + 3, 3 * j : 3 * j + 3] += nn / kn + (np.eye(3) - nn) / kt_k
        return np.linalg.inv(C)

    def response(
        self, active: np.ndarray | None = None, sliding: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """``(Kc, R, P)`` of the active contacts (module doc), or None without contacts.

        With the pseudo-inverse of ``G Kc G^T`` (cut-off :data:`SINGULAR_RTOL`): a direction the
        contacts do not resist (a pinch's turn about the line of its pads) takes no load, and
        :func:`contact_forces` checks that none is asked of it. Computed once per contact state
        (the arrays are read-only).
        """
        if active is not None and not np.any(active):
            return None
        key = (
            None if active is None or np.all(active) else np.asarray(active, dtype=bool).tobytes(),
            None if sliding is None or not np.any(sliding) else np.asarray(sliding, dtype=bool).tobytes(),
        )
        known = _RESPONSES.setdefault(self, {})
        hit = known.get(key)
        if hit is None:
            Kc = self.stiffness(active, sliding)
            G = self.grasp_matrix(active)
            R = Kc @ G.T @ np.linalg.pinv(G @ Kc @ G.T, rcond=SINGULAR_RTOL, hermitian=True)
            hit = (Kc, R, np.eye(len(Kc)) - R @ G)
            for a in hit:
                a.setflags(write=False)
            known[key] = hit
        return hit


#: Per model (immutable), its responses by contact state.
_RESPONSES: weakref.WeakKeyDictionary[ServoContactModel, dict] = weakref.WeakKeyDictionary()


@dataclass(frozen=True, eq=False)
class ContactForces:
    """The forces of one load case (:func:`contact_forces`).

    Attributes:
        forces: Force of each contact (m, 3) [N] (zero on a separated contact).
        active: Which contacts stay in contact (m,).
        sliding: Which of them slide (carry a normal force only) (m,).
        held: False when the contacts left leave the object free (``G Kc G^T`` singular).
        motion: The object's motion from its pose at the contact pose (6,): the translation of the
            reference point [m] and the rotation vector [rad], ``(G Kc G^T)^+ (G Kc J dq + w)``
            (module doc); zeros when not held.
    """

    forces: np.ndarray
    active: np.ndarray
    sliding: np.ndarray
    held: bool
    motion: np.ndarray = field(default_factory=lambda: np.zeros(6))


def contact_forces(
    model: ServoContactModel, dq: np.ndarray, wrench: np.ndarray, cache: dict | None = None
) -> ContactForces:
    """The contact forces when servos offset by ``dq`` hold the object under ``wrench``.

    ``dq`` (25,) [rad] is the offset from the contact pose, ``wrench`` (6,) [N, N m] the
    external load (module doc).

    Contacts change state one at a time until every one is consistent: a contact whose normal
    force would be negative separates (the most negative first); else a sticking contact whose
    force leaves its friction cone slides (the one furthest out first), keeping its normal spring
    and losing its tangential one (its kinetic friction is not counted: a conservative choice).
    ``cache``, a dict shared by calls on one model, keeps the responses of the contact states met
    (the same answers, computed once).

    Raises:
        InvalidParameter: ``dq`` not one finite offset per joint, or ``wrench`` not 6 finite numbers.
    """
    m = model.m
    dq = np.asarray(dq, dtype=float)
    wrench = np.asarray(wrench, dtype=float)
    if dq.shape != model.kp.shape or not np.all(np.isfinite(dq)):
        raise InvalidParameter(
            "dq", dq.tolist() if dq.size < 40 else f"<shape {dq.shape}>", f"{len(model.kp)} finite joint offsets [rad]"
        )
    if wrench.shape != (6,) or not np.all(np.isfinite(wrench)):
        raise InvalidParameter(
            "wrench", wrench.tolist() if wrench.size < 40 else f"<shape {wrench.shape}>", "6 finite numbers [N, N m]"
        )
    active = np.ones(m, dtype=bool)
    sliding = np.zeros(m, dtype=bool)
    press = model.jacobian @ dq
    spread = _spread(model.points)
    for _ in range(2 * m + 1):
        key = (active.tobytes(), sliding.tobytes())
        if cache is not None and key in cache:
            resp, G = cache[key]
        else:
            resp = model.response(active, sliding)
            G = model.grasp_matrix(active)
            if cache is not None:
                cache[key] = resp, G
        if resp is None:
            break
        Kc, R, P = resp
        lam = (P @ (Kc @ press[_rows(m, active)]) - R @ wrench).reshape(-1, 3)
        residual = G @ lam.ravel() + wrench
        scale = max(float(np.linalg.norm(wrench)), float(np.abs(lam).max(initial=0.0)), 1e-9)
        if np.linalg.norm(residual[:3]) > EQUILIBRIUM_RTOL * scale or np.linalg.norm(
            residual[3:]
        ) > EQUILIBRIUM_RTOL * scale * max(spread, 1e-3):
            break  # the load (or the preload) pushes along a direction nothing resists
        idx = np.flatnonzero(active)
        normal = np.einsum("ij,ij->i", lam, model.normals[idx])
        worst = int(np.argmin(normal))
        if normal[worst] < 0.0:
            active[idx[worst]] = False
            sliding[idx[worst]] = False
            continue
        tangent = np.linalg.norm(lam - normal[:, None] * model.normals[idx], axis=1)
        excess = np.where(sliding[idx], -np.inf, tangent - model.mu[idx] * normal)
        out = int(np.argmax(excess))
        if excess[out] > 1e-12 * max(1.0, float(np.max(normal))):
            sliding[idx[out]] = True
            continue
        forces = np.zeros((m, 3))
        forces[active] = lam
        # R = Kc G^T (G Kc G^T)^+, so R^T J dq = (G Kc G^T)^+ G Kc J dq
        K = G @ Kc @ G.T
        motion = R.T @ press[_rows(m, active)] + np.linalg.pinv(K, rcond=SINGULAR_RTOL, hermitian=True) @ wrench
        return ContactForces(forces, active, sliding, True, motion)
    return ContactForces(np.zeros((m, 3)), active, sliding, False)


def _spread(points: np.ndarray) -> float:
    """Largest distance [m] of a contact point from the contacts' mean: the lever arm scale."""
    return float(np.max(np.linalg.norm(points - points.mean(axis=0), axis=1)))


def _rows(m: int, active: np.ndarray | None) -> np.ndarray:
    """Row indices of the active contacts' 3-blocks."""
    idx = np.arange(m) if active is None else np.flatnonzero(active)
    return (3 * idx[:, None] + np.arange(3)).ravel()

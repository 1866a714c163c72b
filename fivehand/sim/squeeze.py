"""The squeeze: servo targets that press the loaded contacts about 1 mm into the object.

A grasp's ``q`` puts the fingers on the object's surface (within 1 mm). A
position servo aimed at ``q`` would hold them there with no force; the hold
test aims it further, at ``q + dq``, so that the servos press. As in
DexGraspNet's validator (contacts pushed 1 mm along their normals) and the
squeeze pose of BODex / DexGraspBench, ``dq`` pushes every loaded finger
contact (a point fixed on its link) ``depth`` past the surface, along its
normal. It has two parts:

1. **close the gap**: the least servo-energy joint motion (Kp-weighted least
   squares on the normal rows A = N J of the contact Jacobian) that moves
   each contact by its gap to the object along its normal: a free motion;
2. **press**: a servo aimed ``dq_p`` past a hand that the object holds exerts
   the torques Kp dq_p, which the contact forces f balance, ``Kp dq_p = J^T f``.
   So the press is chosen by its forces, ``dq_p = Kp^-1 J^T f``, f (m, 3) the
   solution of the small QP (ProxSuite)::

       min  sum_k (n_k^T J_k dq_p / depth - 1)^2  +  w_t sum_k |f_k - (n_k . f_k) n_k|^2 / F^2
       s.t. G f = 0               the press alone pushes the object nowhere (no net force, no net
                                  torque about its COM)
            f_k in the pyramid inscribed in the friction cone of SQUEEZE_CONE x mu, every contact
            |J^T f| <= tau_max    the press alone saturates no servo

   each contact pushed as close to ``depth`` as balanced forces inside the
   friction cones allow, with a small preference (w_t = :data:`TANGENTIAL_WEIGHT`,
   F the force of a free ``depth`` push) for normal forces. Without the balance
   (each contact simply pushed 1 mm), a three-finger grasp of a ball whose
   normals all lean one way squeezes the ball out of the hand before any load
   is applied; with it, the hand held at q feels forces the object can take.

Contacts on the palm (:data:`~fivehand.self_collision.PALM_PAD_LINKS`: the wrist, and the long fingers'
metacarpals, which the stiff CMC servos of the palm arch barely move: 1 mm
there would take tens of newtons) are not pushed; no servo presses them (their
rows of J are left out of dq); the fingers press the object onto them and
their forces take part in the balance. When no balanced press exists (the
QP fails), the press falls back to the least servo-energy offset that pushes
every contact exactly ``depth`` (``balanced`` False). ``q + dq`` is clipped
to the joint limits. Angles in rad, lengths in m, forces in N, Pinocchio's q
order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameter
from ..self_collision import PALM_PAD_LINKS

#: How far each loaded contact is pushed along its normal past the surface [m].
SQUEEZE_DEPTH = 1e-3
#: The squeeze forces keep inside the friction pyramid of this fraction of mu.
SQUEEZE_CONE = 0.8
#: Weight of the squared tangential forces (relative to the squared push error).
TANGENTIAL_WEIGHT = 1e-2
#: Edges of the friction pyramids.
PYRAMID_EDGES = 8
#: Relative singular-value cut-off of the least-squares solves.
RCOND = 1e-9


@dataclass(frozen=True, eq=False)
class Squeeze:
    """Servo targets of a grasp's squeeze.

    Attributes:
        q: The grasp's configuration (25,) [rad].
        target: ``q + dq`` clipped to the joint limits (25,) [rad].
        links: Links of the loaded contacts (m,).
        points: Their contact points (m, 3) [m], wrist frame.
        normals: Their unit normals into the object (m, 3).
        gaps: Their gaps to the object at q (m,) [m] (negative: penetration).
        push: The push asked of each contact along its normal (m,) [m]: its gap + depth (0 on the palm).
        forces: The squeeze force f_k at each contact (m, 3) [N] when the hand is held at q.
        movable: Which contacts the squeeze pushes (m,) (False on the palm, :data:`~fivehand.self_collision.PALM_PAD_LINKS`).
        depth: The push past the surface asked for [m].
        balanced: True when ``forces`` balance on the object inside the friction cones (the QP
            solved); False for the fallback.
    """

    q: np.ndarray
    target: np.ndarray
    links: tuple[str, ...]
    points: np.ndarray
    normals: np.ndarray
    gaps: np.ndarray
    push: np.ndarray
    forces: np.ndarray
    movable: np.ndarray
    depth: float
    balanced: bool

    @property
    def dq(self) -> np.ndarray:
        """``target - q`` (25,) [rad]."""
        return self.target - self.q


def plan_squeeze(hand, q, contacts, mu, center, depth: float = SQUEEZE_DEPTH, gaps=None, kp=None,
            tau_max: float | None = None) -> Squeeze:
    """The squeeze of a grasp (module doc).

    Args:
        hand: The :class:`~fivehand.Hand`.
        q: Its configuration (25,) [rad].
        contacts: The loaded contacts, each with ``link``, ``position`` (3,) [m] and ``normal``
            (3,) into the object (:class:`~fivehand.GraspContact`).
        mu: Friction coefficient, one for all or one per contact.
        center: The object's COM (3,) [m], wrist frame (the torque balance's reference).
        depth: Push past the surface along each normal [m], >= 0.
        gaps: Each contact's gap to the object at q (m,) [m], default 0.
        kp: Servo stiffnesses (25,) [N m/rad] in q order; default the hand's
            (:func:`fivehand.actuators.joint_gains`).
        tau_max: Servo torque bound [N m], or None.

    Raises:
        InvalidParameter: a negative depth or mu, a non-positive stiffness, a contact without a
            link, gaps of the wrong shape.
    """
    from ..actuators import joint_gains
    from ..kinematics import hand_jacobian

    if not np.isfinite(depth) or depth < 0:
        raise InvalidParameter("depth", depth, "a length >= 0 m")
    q = hand.check_configuration(q)
    kp = joint_gains(hand.params).kp_vector(hand.q_index) if kp is None else np.asarray(kp, dtype=float)
    if kp.shape != q.shape or not np.all(np.isfinite(kp) & (kp > 0)):
        raise InvalidParameter("kp", kp.tolist() if kp.size < 40 else kp.shape, f"{len(q)} stiffnesses > 0 N m/rad")
    contacts = list(contacts)
    m = len(contacts)
    mus = np.broadcast_to(np.asarray(mu, dtype=float), (m,)).copy()
    if np.any(~np.isfinite(mus) | (mus < 0)):
        raise InvalidParameter("mu", mu, "friction coefficients >= 0")
    gaps = np.zeros(m) if gaps is None else np.asarray(gaps, dtype=float)
    if gaps.shape != (m,) or not np.all(np.isfinite(gaps)):
        raise InvalidParameter("gaps", gaps.tolist(), f"{m} finite gaps [m], one per contact")
    for i, c in enumerate(contacts):
        if c.link is None:
            raise InvalidParameter(f"contacts[{i}].link", None, "the hand link touching the object")
    if m == 0:
        z = np.zeros((0, 3))
        return Squeeze(q.copy(), q.copy(), (), z, z, np.zeros(0), np.zeros(0), z, np.zeros(0, bool), float(depth),
                       True)
    center = np.asarray(center, dtype=float)
    points = np.array([np.asarray(c.position, dtype=float) for c in contacts])
    normals = np.array([np.asarray(c.normal, dtype=float) / np.linalg.norm(c.normal) for c in contacts])
    J = hand_jacobian(hand, q, [(c.link, p) for c, p in zip(contacts, points)], point_frame="wrist")
    movable = np.array([c.link not in PALM_PAD_LINKS and bool(np.any(J[3 * k:3 * k + 3] != 0.0))
                        for k, c in enumerate(contacts)])
    J = J * np.repeat(movable, 3)[:, None]  # the servos press only the movable contacts
    close = np.where(movable, gaps, 0.0)
    N = np.zeros((m, 3 * m))  # N f: the normal components of f; N J: the normal rows of J
    for k in range(m):
        N[k, 3 * k:3 * k + 3] = normals[k]
    A = (N @ J)[movable]  # (mm, 25)
    AC = A / kp
    # 1. close the gaps: the least servo-energy motion that brings each movable contact onto the
    #    surface (a free motion, no force)
    dq_close = AC.T @ np.linalg.lstsq(AC @ A.T, close[movable], rcond=RCOND)[0] if A.shape[0] else np.zeros_like(q)
    # 2. press: the offset whose servo torques the squeeze forces balance, pushing depth past the surface
    D = AC @ J.T  # normal push at each movable contact per unit contact force, (mm, 3m) [m/N]
    target_push = np.full(A.shape[0], float(depth))
    f = None
    if depth > 0 and A.shape[0]:
        f = _balanced_forces(D, target_push, normals, movable, points, center, mus, J, tau_max)
    balanced = f is not None
    if f is None:  # least servo energy with every movable contact pushed exactly depth
        lam = np.linalg.lstsq(D @ N[movable].T, target_push, rcond=RCOND)[0] if A.shape[0] else np.zeros(0)
        f = np.zeros((m, 3))
        f[movable] = np.maximum(lam, 0.0)[:, None] * normals[movable]
        f = f.ravel()
    dq = dq_close + (J.T @ f) / kp
    target = np.clip(q + dq, hand.lower, hand.upper)
    push = np.where(movable, close + depth, 0.0)
    return Squeeze(q.copy(), target, tuple(c.link for c in contacts), points, normals, gaps, push,
                   f.reshape(m, 3), movable, float(depth), balanced)


def _balanced_forces(D, target_push, normals, movable, points, center, mus, J, tau_max):
    """The QP of the module doc; the forces (3m,) [N], or None when it does not solve."""
    import proxsuite

    m = len(normals)
    scale = _force_scale(D, normals, movable)  # [N/m]: force of a unit free normal push
    ref = max(float(np.median(np.abs(target_push))), 1e-6)
    H = (D.T @ D) / ref**2
    g = -(D.T @ target_push) / ref**2
    F = scale * ref
    T = np.zeros((3 * m, 3 * m))
    for k in range(m):
        T[3 * k:3 * k + 3, 3 * k:3 * k + 3] = np.eye(3) - np.outer(normals[k], normals[k])
    H = H + (TANGENTIAL_WEIGHT / F**2) * T + (1e-8 / F**2) * np.eye(3 * m)
    rho = max(float(np.max(np.linalg.norm(points - center, axis=1))), 1e-6)
    G = np.zeros((6, 3 * m))
    for k in range(m):
        r = (points[k] - center) / rho
        G[:3, 3 * k:3 * k + 3] = np.eye(3)
        G[3:, 3 * k:3 * k + 3] = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    rows, lower, upper = [], [], []
    inscribed = SQUEEZE_CONE * np.cos(np.pi / PYRAMID_EDGES)  # the pyramid's faces touch the cone of SQUEEZE_CONE mu
    for k in range(m):
        n = normals[k]
        t1 = np.cross(n, [0.0, 0.0, 1.0] if abs(n[2]) < 0.9 else [1.0, 0.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(n, t1)
        for j in range(PYRAMID_EDGES):  # (mu'' n - t_j) . f >= 0: the tangential force along t_j <= mu'' f_n
            a = 2 * np.pi * j / PYRAMID_EDGES
            row = np.zeros(3 * m)
            row[3 * k:3 * k + 3] = (inscribed * mus[k] * n - np.cos(a) * t1 - np.sin(a) * t2) / F
            rows.append(row)
            lower.append(0.0)
            upper.append(1e20)
    C = np.array(rows)
    lower, upper = np.array(lower), np.array(upper)
    if tau_max is not None:
        C = np.vstack([C, J.T / tau_max])
        lower = np.r_[lower, -np.ones(J.shape[1])]
        upper = np.r_[upper, np.ones(J.shape[1])]
    res = proxsuite.proxqp.dense.solve(H, g, G, np.zeros(6), C, lower, upper, eps_abs=1e-9, max_iter=2000)
    if res.info.status != proxsuite.proxqp.PROXQP_SOLVED:
        return None
    f = np.asarray(res.x, dtype=float)
    if np.max(np.abs(G @ f)) > 1e-6 * F or np.min(C[np.array(lower) == 0.0] @ f) < -1e-6:
        return None
    if not np.any(D @ f > 0.1 * target_push):  # a squeeze that presses nowhere is no squeeze
        return None
    return f


def _force_scale(D, normals, movable) -> float:
    """Force [N/m] per metre of free normal push: 1 / the median normal compliance of the movable contacts."""
    idx = np.flatnonzero(movable)
    compliance = [float(D[i, 3 * k:3 * k + 3] @ normals[k]) for i, k in enumerate(idx)]
    c = float(np.median(compliance)) if compliance else 0.0
    return 1.0 / c if c > 0 else 1.0

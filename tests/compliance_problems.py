"""Named fixtures of the compliance tests, and an independent nonlinear grasp model.

* :func:`planar_pinch`: two one-joint fingers pinching along x; the closed
  form of its stiffness is springs in series (pad + joint) and in parallel
  (two fingers).
* :func:`hand_grasp`: contacts of the project's hand in its "power" pose
  (three fingertips, a middle phalanx, the palm), normals towards their centroid.
* :class:`NonlinearGrasp`: the same grasp as finite-displacement springs on
  Pinocchio's forward kinematics and frame Jacobians (frames added at the
  contact points), solved for equilibrium with scipy's root finder. It shares
  no code with ``fivehand.compliance``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.optimize import root

from fivehand.hand.poses import pose_q

# -- a planar two-finger pinch (bare matrices) --------------------------------------
PINCH = dict(a=0.03, r=(0.05, 0.07), kq=(0.8, 1.5), kn=(3000.0, 4500.0), kt=(2000.0, 2500.0), ktors=(0.01, 0.02))


def planar_pinch(soft: bool = False):
    """Positions, normals, J_lin, J_ang of two fingers at (∓a, 0, 0) pushing along ±x.

    Finger i is one revolute joint about z at o_i = p_i − (0, r_i, 0): its tip
    moves along ∓x (J column ω_z × (p − o) = (−r_i, 0, 0)), nothing else.
    """
    a, r = PINCH["a"], PINCH["r"]
    P = np.array([[-a, 0.0, 0.0], [a, 0.0, 0.0]])
    N = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    J_lin = np.zeros((6, 2))
    J_lin[0, 0] = -r[0]
    J_lin[3, 1] = -r[1]
    J_ang = np.zeros((6, 2))
    J_ang[2, 0] = 1.0
    J_ang[5, 1] = 1.0
    return P, N, J_lin, J_ang


def pinch_closed_form(soft: bool) -> np.ndarray:
    """K (6, 6) of :func:`planar_pinch` about the origin, from series and parallel springs."""
    a, r, kq, kn, kt, kth = (PINCH[k] for k in ("a", "r", "kq", "kn", "kt", "ktors"))
    series = [1.0 / (1.0 / kn[i] + r[i] ** 2 / kq[i]) for i in range(2)]  # pad + joint along x
    s = (-1.0, 1.0)  # contact i at s_i a on the x axis
    K = np.zeros((6, 6))
    K[0, 0] = series[0] + series[1]  # the two fingers in parallel
    K[1, 1] = K[2, 2] = kt[0] + kt[1]  # tangential pads in parallel, joints rigid across
    K[1, 5] = K[5, 1] = a * (s[0] * kt[0] + s[1] * kt[1])  # y force from a turn about z
    K[2, 4] = K[4, 2] = -a * (s[0] * kt[0] + s[1] * kt[1])
    K[4, 4] = K[5, 5] = a**2 * (kt[0] + kt[1])
    K[3, 3] = (kth[0] + kth[1]) if soft else 0.0  # torsion pads about the x axis
    return K


# -- a grasp of the project's hand ------------------------------------------------------
HAND_LINKS = ("thumb_tip", "index_tip", "middle_tip", "ring_middle", "wrist")


def hand_grasp(hand, links=HAND_LINKS, pose="power"):
    """``q, links, positions (m, 3), normals (m, 3)`` of a grasp of ``hand``.

    Points: the tip frames' origins; the middle of a phalanx for a segment
    link; a point 1 cm in front of the palm for ``wrist``. Normals point from
    each point to the points' centroid (as if they held a ball there).
    """
    q = pose_q(hand, pose)
    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, q)
    pts = []
    for link in links:
        oMf = data.oMf[hand.model.getFrameId(link, pin.FrameType.BODY)]
        if link.endswith("_tip"):
            off = np.zeros(3)
        elif link == "wrist":
            off = np.array([0.05, 0.0, -0.025])
        else:
            off = np.array([0.01, 0.0, -0.006])
        pts.append(oMf.act(off))
    P = np.array(pts)
    c = P.mean(axis=0)
    N = (c - P) / np.linalg.norm(c - P, axis=1, keepdims=True)
    return q, list(links), P, N


# -- the nonlinear model ----------------------------------------------------------------
class NonlinearGrasp:
    """Finite-displacement springs between hand points and object points (module docstring).

    Contact i joins a point fixed on its link (a frame added to a copy of the
    model) and a point fixed on the object, both at p_i at q0 and u = 0. Its
    force on the object is λ_i = Ks_i (x_f − x_o) with Ks_i = k_n n nᵀ +
    k_t (I − n nᵀ) (n turning with the object); a soft finger adds the moment
    k_θ φ_i n about n, φ_i = n · (log3(R_f R_f0ᵀ) − θ). The object's pose is c +
    t and exp3(θ) about its centre c for u = [t; θ]; the joints are springs
    Kq about their references.
    """

    def __init__(self, hand, q0, links, P, N, kn, kt, ktors, kq, soft, center):
        self.model = pin.Model(hand.model)
        self.q0 = np.array(q0, dtype=float)
        d0 = self.model.createData()
        pin.forwardKinematics(self.model, d0, self.q0)
        self.fids = []
        for i, (link, p) in enumerate(zip(links, P, strict=False)):
            lf = self.model.getFrameId(link, pin.FrameType.BODY)
            parent = self.model.frames[lf].parentJoint
            placement = d0.oMi[parent].inverse() * pin.SE3(np.eye(3), np.asarray(p, dtype=float))
            self.fids.append(
                self.model.addFrame(pin.Frame(f"contact_{i}", parent, lf, placement, pin.FrameType.OP_FRAME))
            )
        self.data = self.model.createData()
        self.P, self.N = np.asarray(P, dtype=float), np.asarray(N, dtype=float)
        self.kn, self.kt, self.ktors = map(np.asarray, (kn, kt, ktors))
        self.kq = np.asarray(kq, dtype=float)
        self.soft, self.c = soft, np.asarray(center, dtype=float)
        self.R0 = [self._frames(self.q0)[1][i] for i in range(len(P))]

    def _frames(self, q):
        pin.framesForwardKinematics(self.model, self.data, q)
        X = np.array([self.data.oMf[f].translation for f in self.fids])
        R = np.array([self.data.oMf[f].rotation for f in self.fids])
        return X, R

    def _jacobians(self, q):
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        return [pin.getFrameJacobian(self.model, self.data, f, pin.LOCAL_WORLD_ALIGNED) for f in self.fids]

    def contact_forces(self, q, u):
        """Forces (m, 3) [N] and torsional moments (m,) [N m] on the object, and the object points."""
        t, theta = u[:3], u[3:]
        Ro = pin.exp3(theta)
        Xo = self.c + t + (self.P - self.c) @ Ro.T
        No = self.N @ Ro.T
        Xf, Rf = self._frames(q)
        e = Xf - Xo
        nn = No[:, :, None] * No[:, None, :]
        Ks = self.kn[:, None, None] * nn + self.kt[:, None, None] * (np.eye(3) - nn)
        lam = np.einsum("kij,kj->ki", Ks, e)
        mom = np.zeros(len(self.P))
        if self.soft:
            for i in range(len(self.P)):
                phi = pin.log3(Rf[i] @ self.R0[i].T) - theta
                mom[i] = self.ktors[i] * (No[i] @ phi)
        return lam, mom, Xo, No

    def joint_residual(self, q, u, q_ref):
        """Kq (q − q_ref) + Σ J_iᵀ [λ_i; m_i n_i]: zero at the hand's equilibrium."""
        lam, mom, _, No = self.contact_forces(q, u)
        g = self.kq * (q - q_ref)
        for Ji, f, m, n in zip(self._jacobians(q), lam, mom, No, strict=False):
            g += Ji[:3].T @ f + Ji[3:].T @ (m * n)
        return g

    def wrench(self, q, u):
        """Wrench (6,) of the contacts on the object about the fixed centre c."""
        lam, mom, Xo, No = self.contact_forces(q, u)
        torque = np.cross(Xo - self.c, lam).sum(axis=0) + (mom[:, None] * No).sum(axis=0)
        return np.concatenate([lam.sum(axis=0), torque])

    def hand_equilibrium(self, u, q_ref=None):
        """The joints' equilibrium q for the object held displaced by u (scipy root)."""
        q_ref = self.q0 if q_ref is None else q_ref
        sol = root(lambda q: self.joint_residual(q, u, q_ref), self.q0, method="hybr", options={"xtol": 1e-15})
        assert np.linalg.norm(self.joint_residual(sol.x, u, q_ref)) < 1e-12, sol.message
        return sol.x

    def full_equilibrium(self, q_ref, w_ext):
        """Joints q and object twist u balancing the reference q_ref and external wrench w_ext."""
        n = len(self.q0)

        def residual(x):
            q, u = x[:n], x[n:]
            return np.concatenate([self.joint_residual(q, u, q_ref), self.wrench(q, u) + w_ext])

        sol = root(residual, np.concatenate([self.q0, np.zeros(6)]), method="hybr", options={"xtol": 1e-15})
        assert np.linalg.norm(residual(sol.x)) < 1e-11, sol.message
        return sol.x[:n], sol.x[n:]

"""Build the grasp-force QP as inspectable matrices (solving is in :mod:`.force_solve`).

Problem, in ProxSuite's form::

    minimise    ½ xᵀ H x + gᵀ x
    subject to  A x = b,      l <= C x <= u

Variables x: the stacked contact forces of :mod:`.grasp_matrix` (per contact f_i
in the object frame [N], plus the torsion m_i [N·m] of a soft finger).

* Objective ``"l2"`` (default): ½‖x‖². ``"normal"``: Σ_i f_n,i + ½ r‖x‖²
  with a small regularisation r (default 1e-6) that makes the optimum unique.
* Equilibrium: G x = −w_ext, G with ρ = 1 (physical units [N, N·m]) about the
  torque reference c. A frictionless (``fpc``) contact adds t·f_i = 0 for its
  tangents.
* Friction: the inscribed k-face pyramid of :func:`.friction.cone_faces`
  A_i f_i <= 0 (planar: the exact two-edge cone); a soft finger adds
  ±m_i − γ_i f_n,i <= 0.
* Normal force: f_min <= n_i·f_i <= f_max (f_max = +inf when not given) [N].
* Joint torques (optional): −τ_max <= Jᵀ x <= τ_max [N·m], J of shape
  (len(x), nv), rows in the same stacking as x (3·m rows for point contacts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..errors import InvalidParameter
from ..validation import choice, number_in_range
from .contact import Contact, check_contacts
from .friction import DEFAULT_EDGES, check_edges, cone_faces, planar_tangent, tangent_basis
from .grasp_matrix import force_slices, grasp_matrix
from .wrench import torque_reference, wrench_dim

OBJECTIVES: tuple[str, ...] = ("l2", "normal")


@dataclass(frozen=True)
class GraspForceQP:
    """The grasp-force QP ``min ½xᵀHx + gᵀx  s.t. Ax = b, l <= Cx <= u``.

    Attributes:
        H, g: objective, shapes (n, n) and (n,).
        A, b: equalities, shapes (n_eq, n) and (n_eq,); the first d rows are G.
        C, l, u: inequalities, shapes (n_in, n), (n_in,), (n_in,); ±inf = no bound.
        contacts: the contacts, in stacking order.
        slices: slice of x owned by each contact.
        normals: matrix N, shape (m, n), with N x = the normal forces [N].
        blocks: named row ranges of C: ``"cone"``, ``"normal"``, ``"torque"``.
        G: the grasp matrix, shape (d, n) (ρ = 1).
        external_wrench: w_ext, shape (d,) [N, N·m].
        friction_edges: k.
        objective: ``"l2"`` | ``"normal"``.
    """

    H: np.ndarray
    g: np.ndarray
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    l: np.ndarray
    u: np.ndarray
    contacts: tuple[Contact, ...]
    slices: tuple[slice, ...]
    normals: np.ndarray
    blocks: dict = field(default_factory=dict)
    G: np.ndarray | None = None
    external_wrench: np.ndarray | None = None
    friction_edges: int = DEFAULT_EDGES
    objective: str = "l2"

    @property
    def n(self) -> int:
        """Number of variables."""
        return self.H.shape[0]

    def objective_value(self, x: np.ndarray) -> float:
        """½ xᵀ H x + gᵀ x."""
        return float(0.5 * x @ self.H @ x + self.g @ x)

    def equality_residual(self, x: np.ndarray) -> float:
        """‖A x − b‖_∞ (equilibrium and frictionless tangents)."""
        return float(np.max(np.abs(self.A @ x - self.b))) if self.b.size else 0.0

    def equilibrium_residual(self, x: np.ndarray) -> float:
        """‖G x + w_ext‖_∞ [N or N·m]."""
        return float(np.max(np.abs(self.G @ x + self.external_wrench)))

    def inequality_violation(self, x: np.ndarray) -> float:
        """max(0, max(Cx − u), max(l − Cx)), the worst inequality violation."""
        if not self.l.size:
            return 0.0
        Cx = self.C @ x
        return float(max(0.0, np.max(Cx - self.u), np.max(self.l - Cx)))

    def cone_margin(self, x: np.ndarray) -> float:
        """Smallest slack of the friction rows, min(u − Cx) over ``"cone"`` [N]; >= 0 inside."""
        rows = self.blocks["cone"]
        if rows.stop == rows.start:
            return math.inf
        return float(np.min(self.u[rows] - self.C[rows] @ x))


def _cone_rows(ct: Contact, k: int) -> np.ndarray:
    """Friction rows of one contact over its own coordinates, shape (r, n_vars)."""
    if ct.model == "fpc":
        return np.zeros((0, ct.n_vars))
    faces = cone_faces(ct.normal, ct.mu, k)
    if ct.model != "sfc":
        return faces
    rows = np.hstack([faces, np.zeros((len(faces), 1))])
    tors = np.array([np.r_[-ct.gamma * ct.normal, 1.0], np.r_[-ct.gamma * ct.normal, -1.0]])
    return np.vstack([rows, tors])


def _tangent_rows(ct: Contact) -> np.ndarray:
    """Rows t·f = 0 fixing a frictionless contact's tangential force, (dim−1, n_vars)."""
    if ct.planar:
        return planar_tangent(ct.normal)[None, :]
    return np.vstack(tangent_basis(ct.normal))


def _block_diag(blocks: Sequence[np.ndarray], cols: Sequence[slice], n: int) -> np.ndarray:
    rows = sum(bk.shape[0] for bk in blocks)
    out = np.zeros((rows, n))
    r = 0
    for bk, sl in zip(blocks, cols):
        out[r : r + bk.shape[0], sl] = bk
        r += bk.shape[0]
    return out


def _torque_bounds(jacobian, tau_max, n: int):
    """(Jᵀ, τ_max) checked: J (n, nv), τ_max scalar or (nv,) and > 0."""
    J = np.asarray(jacobian, dtype=float)
    if J.ndim != 2 or J.shape[0] != n:
        raise InvalidParameter("jacobian", f"array of shape {J.shape}", f"shape ({n}, nv)")
    if not np.all(np.isfinite(J)):
        raise InvalidParameter("jacobian", "non-finite entries", "finite numbers")
    if tau_max is None:
        raise InvalidParameter("tau_max", None, "a positive scalar or (nv,) array [N·m]",
                               "a Jacobian needs torque limits")
    t = np.broadcast_to(np.asarray(tau_max, dtype=float), (J.shape[1],)) if np.ndim(tau_max) == 0 \
        else np.asarray(tau_max, dtype=float)
    if t.shape != (J.shape[1],) or not np.all(np.isfinite(t)) or np.any(t <= 0):
        raise InvalidParameter("tau_max", tau_max, f"a positive scalar or ({J.shape[1]},) array [N·m]")
    return J.T, np.array(t)


def build_grasp_force_qp(
    contacts: Sequence[Contact],
    external_wrench=None,
    *,
    friction_edges: int = DEFAULT_EDGES,
    center=None,
    objective: str = "l2",
    regularization: float = 1e-6,
    min_normal_force: float = 0.0,
    max_normal_force: float | None = None,
    jacobian=None,
    tau_max=None,
) -> GraspForceQP:
    """The grasp-force QP for ``contacts`` balancing ``external_wrench``.

    Args:
        contacts: m contacts, all planar or all spatial.
        external_wrench: w_ext on the object, shape (3,) planar (f_x, f_y, m_z)
            or (6,) spatial (f, τ) [N, N·m] about ``center``; default zero.
        friction_edges: k faces of each spatial pyramid (>= 3).
        center: torque reference c [m], default the origin.
        objective: ``"l2"`` (½‖x‖²) or ``"normal"`` (Σ f_n + ½ r‖x‖²).
        regularization: r > 0 of the ``"normal"`` objective.
        min_normal_force: f_min >= 0 [N] at every contact.
        max_normal_force: f_max >= f_min [N], or None for no bound.
        jacobian: hand Jacobian J, shape (n, nv), rows stacked like x; optional.
        tau_max: joint-torque limits [N·m], scalar or (nv,); needed with ``jacobian``.
    """
    contacts = check_contacts(contacts)
    k = check_edges(friction_edges)
    objective = choice("objective", objective, OBJECTIVES)
    d = wrench_dim(contacts)
    c = torque_reference(contacts, center)
    if external_wrench is None:
        w = np.zeros(d)
    else:
        from .contact import as_vector

        w = as_vector("external_wrench", external_wrench, (d,))
    f_min = number_in_range("min_normal_force", min_normal_force, 0.0, math.inf, "N")
    f_max = math.inf
    if max_normal_force is not None:
        f_max = number_in_range("max_normal_force", max_normal_force, f_min, math.inf, "N")

    slices = force_slices(contacts)
    n = slices[-1].stop
    G = grasp_matrix(contacts, c, 1.0)
    normals = _block_diag(
        [np.r_[ct.normal, np.zeros(ct.n_vars - ct.dim)][None, :] for ct in contacts], slices, n
    )

    fpc = [(ct, sl) for ct, sl in zip(contacts, slices) if ct.model == "fpc"]
    A = np.vstack([G] + ([_block_diag([_tangent_rows(ct) for ct, _ in fpc], [s for _, s in fpc], n)] if fpc else []))
    b = np.r_[-w, np.zeros(A.shape[0] - d)]

    cone = _block_diag([_cone_rows(ct, k) for ct in contacts], slices, n)
    C_blocks = [cone, normals]
    l_blocks = [np.full(len(cone), -np.inf), np.full(len(contacts), f_min)]
    u_blocks = [np.zeros(len(cone)), np.full(len(contacts), f_max)]
    if jacobian is not None:
        JT, t = _torque_bounds(jacobian, tau_max, n)
        C_blocks.append(JT)
        l_blocks.append(-t)
        u_blocks.append(t)
    C = np.vstack(C_blocks)
    r0, r1, r2 = len(cone), len(cone) + len(contacts), C.shape[0]
    blocks = {"cone": slice(0, r0), "normal": slice(r0, r1), "torque": slice(r1, r2)}

    if objective == "l2":
        H, g = np.eye(n), np.zeros(n)
    else:
        r = number_in_range("regularization", regularization, 0.0, math.inf, lo_open=True)
        H, g = r * np.eye(n), normals.sum(axis=0)
    return GraspForceQP(
        H=H, g=g, A=A, b=b, C=C, l=np.concatenate(l_blocks), u=np.concatenate(u_blocks),
        contacts=contacts, slices=tuple(slices), normals=normals, blocks=blocks,
        G=G, external_wrench=w, friction_edges=k, objective=objective,
    )

"""Build the grasp-force QP as inspectable matrices (solving is in :mod:`.solve`).

Problem, in ProxSuite's form::

    minimise    ½ xᵀ H x + gᵀ x
    subject to  A x = b,      l <= C x <= u

Variables x: the stacked contact forces of :mod:`..grasp_matrix` (per contact f_i
in the object frame [N], plus the torsion m_i [N·m] of a soft finger).

* Objective ``"l2"`` (default): ½‖x‖². ``"normal"``: Σ_i f_n,i + ½ r‖x‖²
  with a small regularisation r (default 1e-6) that makes the optimum unique.
* Equilibrium: G x = −w_ext, G with ρ = 1 (physical units [N, N·m]) about the
  torque reference c. A frictionless (``fpc``) contact adds t·f_i = 0 for its
  tangents. The rows of A hold the same equations written about the contacts'
  centroid c̄ with the torque rows divided by the grasp's size L
  (:func:`..wrench.grasp_scale`): G_c̄,L x = −M w_ext with M the change of reference
  (:func:`..wrench.wrench_map`). They have the same solutions, and their conditioning
  does not depend on where c is or on the grasp's size; ``qp.G`` keeps the physical
  G about c for residuals in newtons.
* Friction: the inscribed k-face pyramid of :func:`..friction.cone_faces`
  A_i f_i <= 0 (planar: the exact two-edge cone); a soft finger adds
  ±m_i − γ_i f_n,i <= 0.
* Normal force: f_min <= n_i·f_i <= f_max (f_max = +inf when not given) [N].
* Joint torques (optional): −τ_max <= Jᵀ x <= τ_max [N·m], J of shape
  (len(x), nv), rows in the same stacking as x (3·m rows for point contacts).

Construction: the contact frames, pyramid faces and grasp-matrix blocks of every
contact come from the same array functions as the primitive wrenches
(:mod:`..friction`, :mod:`..wrench`), and where each coefficient goes is computed once
per structure of the grasp (dimension, models, k) and reused. Spatial hard fingers without
joint torques (the common case) take a shorter route to the same matrices: every
grasp-dependent coefficient of A, G and C is linear in a few per-contact features
(μn, t1, t2, n, (p − c̄)/L, p − c), so one product with a cached map and one indexed
store fill them (faster than the general construction).

Limits: external wrench components and normal-force bounds within ±``MAX_FORCE``
= 1e6 N (N·m): the solver's absolute tolerance (1e-10) is then still above the
round-off of the forces.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from ..._util.errors import InvalidParameter

# The largest |component| of the external wrench [N, N·m] and of the normal-force bounds [N] is MAX_FORCE.
from ..._util.input_limits import MAX_CONTACTS, MAX_FORCE, MIN_TORQUE_LENGTH
from ..._util.validation import choice, number_in_range
from ..contact import Contact, as_vector, check_contacts, coordinates, gather_contacts
from ..friction import DEFAULT_EDGES, MAX_EDGES, MIN_EDGES, check_edges, contact_frames, pyramid_faces
from ..grasp_matrix import grasp_matrix_rows
from ..wrench import grasp_scale, moment_blocks

OBJECTIVES: tuple[str, ...] = ("l2", "normal")


@dataclass(frozen=True)
class GraspForceQP:
    """The grasp-force QP ``min ½xᵀHx + gᵀx  s.t. Ax = b, l <= Cx <= u``.

    Attributes:
        H, g: objective, shapes (n, n) and (n,).
        A, b: equalities, shapes (n_eq, n) and (n_eq,): the first d rows are the
            equilibrium about ``reference`` with torque rows divided by ``length``, the
            others fix the tangential forces of frictionless contacts.
        C, l, u: inequalities, shapes (n_in, n), (n_in,), (n_in,); ±inf = no bound.
        contacts: the contacts, in stacking order.
        slices: slice of x owned by each contact.
        normals: matrix N, shape (m, n), with N x = the normal forces [N].
        blocks: named row ranges of C: ``"cone"``, ``"normal"``, ``"torque"``.
        G: the grasp matrix about the caller's torque reference, shape (d, n) (ρ = 1).
        external_wrench: w_ext about that reference, shape (d,) [N, N·m].
        friction_edges: k.
        objective: ``"l2"`` | ``"normal"``.
        reference: c̄, the centroid of the contacts [m], about which A is written.
        length: L, the grasp's size [m] dividing A's torque rows.
        kept_rows: indices of the rows of C that are not implied by the others (the
            normal-force rows n·f >= 0 of contacts with μ > 0 are implied by their
            friction rows when f_min = 0 and there is no f_max); None if not known.
        force_scale: ``max(1, |b|, finite |l|, |u|)`` [N], the size of the forces asked
            for (the solver's tolerances are relative to it); None if not known.
    """

    H: np.ndarray
    g: np.ndarray
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    l: np.ndarray  # noqa: E741 (ProxQP's name for the lower bounds, l <= C x <= u; a public field)
    u: np.ndarray
    contacts: tuple[Contact, ...]
    slices: tuple[slice, ...]
    normals: np.ndarray
    blocks: dict = field(default_factory=dict)
    G: np.ndarray | None = None
    external_wrench: np.ndarray | None = None
    friction_edges: int = DEFAULT_EDGES
    objective: str = "l2"
    reference: np.ndarray | None = None
    length: float = 1.0
    kept_rows: np.ndarray | None = None
    force_scale: float | None = None

    @property
    def n(self) -> int:
        """Number of variables."""
        return self.H.shape[0]

    def objective_value(self, x: np.ndarray) -> float:
        """½ xᵀ H x + gᵀ x."""
        return float(0.5 * x @ self.H @ x + self.g @ x)

    def equality_residual(self, x: np.ndarray) -> float:
        """‖A x − b‖_∞ (equilibrium, normalised, and frictionless tangents)."""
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


@lru_cache(maxsize=256)
def uniform_slices(m: int, nv: int) -> tuple[slice, ...]:
    """The slices of ``m`` contacts with ``nv`` force coordinates each (one shared tuple)."""
    return tuple(slice(nv * i, nv * (i + 1)) for i in range(m))


@dataclass(frozen=True)
class _Layout:
    """Where every coefficient of the QP goes, for one structure of contacts (dimension, models, k).

    Built once per structure and reused (:func:`_layout`).
    """

    n: int
    slices: tuple[slice, ...]
    n_cone: int
    face_at: tuple[np.ndarray, np.ndarray]  # (rows, cols) of the face coefficients, C order
    torsion_at: tuple[np.ndarray, np.ndarray]  # of the soft fingers' torsion rows
    normal_at: tuple[np.ndarray, np.ndarray]  # of N (m, n)
    tangent_at: tuple[np.ndarray, np.ndarray]  # of the frictionless tangent rows of A
    n_tangent: int


@lru_cache(maxsize=256)
def _layout(dim: int, frictionless: bytes, soft: bytes, k: int) -> _Layout:
    """The layout for contacts whose ``fpc`` / ``sfc`` flags are the bytes of bool arrays."""
    m = len(frictionless)
    nv = [dim + s for s in soft]
    off = np.concatenate([[0], np.cumsum(nv)]).astype(int)
    kk = 2 if dim == 2 else k
    fr, fc, tr, tc, tan_r, tan_c = [], [], [], [], [], []
    row = tan_row = 0
    for i in range(m):
        if frictionless[i]:  # tangents fixed by equalities, no cone rows
            for _ in range(dim - 1):
                tan_r += [tan_row] * dim
                tan_c += list(range(off[i], off[i] + dim))
                tan_row += 1
            continue
        for j in range(kk):
            fr += [row + j] * dim
            fc += list(range(off[i], off[i] + dim))
        row += kk
        if soft[i]:
            for j in range(2):
                tr += [row + j] * (dim + 1)
                tc += list(range(off[i], off[i] + dim + 1))
            row += 2
    nr = np.repeat(np.arange(m), dim)
    ncol = (off[:-1, None] + np.arange(dim)[None, :]).ravel()
    arrays = [np.array(a, dtype=int) for a in (fr, fc, tr, tc, tan_r, tan_c)]
    for a in arrays + [nr, ncol]:
        a.setflags(write=False)
    return _Layout(
        n=int(off[-1]),
        slices=tuple(slice(int(a), int(b)) for a, b in zip(off[:-1], off[1:], strict=False)),
        n_cone=row,
        face_at=(arrays[0], arrays[1]),
        torsion_at=(arrays[2], arrays[3]),
        normal_at=(nr, ncol),
        tangent_at=(arrays[4], arrays[5]),
        n_tangent=tan_row,
    )


def _torque_bounds(jacobian: npt.ArrayLike, tau_max: npt.ArrayLike | None, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(Jᵀ, τ_max) checked: J (n, nv), τ_max scalar or (nv,) and > 0."""
    J = np.asarray(jacobian, dtype=float)
    if J.ndim != 2 or J.shape[0] != n:
        raise InvalidParameter("jacobian", f"array of shape {J.shape}", f"shape ({n}, nv)")
    if not np.all(np.isfinite(J)):
        raise InvalidParameter("jacobian", "non-finite entries", "finite numbers")
    if tau_max is None:
        raise InvalidParameter(
            "tau_max", None, "a positive scalar or (nv,) array [N·m]", "a Jacobian needs torque limits"
        )
    t = (
        np.broadcast_to(np.asarray(tau_max, dtype=float), (J.shape[1],))
        if np.ndim(tau_max) == 0
        else np.asarray(tau_max, dtype=float)
    )
    if t.shape != (J.shape[1],) or not np.all(np.isfinite(t)) or np.any(t <= 0):
        raise InvalidParameter("tau_max", tau_max, f"a positive scalar or ({J.shape[1]},) array [N·m]")
    return J.T, np.array(t)


def build_grasp_force_qp(
    contacts: Sequence[Contact],
    external_wrench: npt.ArrayLike | None = None,
    *,
    friction_edges: int = DEFAULT_EDGES,
    center: npt.ArrayLike | None = None,
    objective: str = "l2",
    regularization: float = 1e-6,
    min_normal_force: float = 0.0,
    max_normal_force: float | None = None,
    jacobian: npt.ArrayLike | None = None,
    tau_max: npt.ArrayLike | None = None,
) -> GraspForceQP:
    """The grasp-force QP for ``contacts`` balancing ``external_wrench``.

    Args:
        contacts: m contacts, all planar or all spatial.
        external_wrench: w_ext on the object, shape (3,) planar (f_x, f_y, m_z)
            or (6,) spatial (f, τ) [N, N·m] about ``center``; default zero.
        friction_edges: k faces of each spatial pyramid, in [3, 64].
        center: torque reference c [m] (coordinates within ±10 m), default the origin.
        objective: ``"l2"`` (½‖x‖²) or ``"normal"`` (Σ f_n + ½ r‖x‖²).
        regularization: r > 0 of the ``"normal"`` objective.
        min_normal_force: f_min in [0, 1e6] [N] at every contact.
        max_normal_force: f_max in [f_min, 1e6] [N], or None for no bound.
        jacobian: hand Jacobian J, shape (n, nv), rows stacked like x; optional.
        tau_max: joint-torque limits [N·m], scalar or (nv,); needed with ``jacobian``.
    """
    fast = (
        _build_plain(
            contacts,
            external_wrench,
            friction_edges,
            center,
            objective,
            regularization,
            min_normal_force,
            max_normal_force,
        )
        if jacobian is None
        else None
    )
    if fast is not None:
        return fast
    contacts = check_contacts(contacts)
    arr = gather_contacts(contacts)
    k = check_edges(friction_edges)
    objective = choice("objective", objective, OBJECTIVES)
    dim = arr.dim
    d = 3 if dim == 2 else 6
    c = np.zeros(dim) if center is None else coordinates("center", center, (dim,))
    w = np.zeros(d) if external_wrench is None else as_vector("external_wrench", external_wrench, (d,))
    if np.maximum.reduce(np.abs(w)) > MAX_FORCE:
        raise InvalidParameter("external_wrench", w.tolist(), f"components within ±{MAX_FORCE:g} N, N·m")
    f_min = (
        min_normal_force
        if type(min_normal_force) is float and 0.0 <= min_normal_force <= MAX_FORCE
        else number_in_range("min_normal_force", min_normal_force, 0.0, MAX_FORCE, "N")
    )
    f_max = math.inf
    if max_normal_force is not None:
        f_max = number_in_range("max_normal_force", max_normal_force, f_min, MAX_FORCE, "N")

    lay = _layout(dim, arr.frictionless.tobytes(), arr.soft.tobytes(), k)
    n, m = lay.n, len(arr)
    S = contact_frames(arr.normals)
    # equilibrium about the contacts' centroid with torques divided by the grasp's size:
    # the same equations as G x = -w_ext, well conditioned at every scale and placement
    c_bar, scale = grasp_scale(arr.positions)
    size = float(scale)
    A = np.zeros((d + lay.n_tangent, n))
    if arr.soft.any():
        A[:d] = grasp_matrix_rows(arr, c_bar, size).T
        G = grasp_matrix_rows(arr, c, 1.0).T
    else:  # both grasp matrices from one batched product
        Gt = moment_blocks(arr.positions - np.array([c_bar, c])[:, None, :], np.array([[size], [1.0]]))
        rows = Gt.reshape(2, n, d)
        A[:d] = rows[0].T
        G = rows[1].T.copy()
    if lay.n_tangent:
        A[d:][lay.tangent_at] = S[arr.frictionless][:, 1:].ravel()
    b = np.zeros(A.shape[0])
    b[:d] = _moved_wrench(w, c - c_bar, size)
    b[:d] *= -1.0

    n_cone = lay.n_cone
    n_tau = 0
    if jacobian is not None:
        JT, t = _torque_bounds(jacobian, tau_max, n)
        n_tau = JT.shape[0]
    r1 = n_cone + m
    C = np.zeros((r1 + n_tau, n))
    if arr.plain:
        C[lay.face_at] = pyramid_faces(S, arr.mu, k).ravel()
    else:
        fric = ~arr.frictionless
        if n_cone:
            C[lay.face_at] = pyramid_faces(S[fric], arr.mu[fric], k).ravel()
        if arr.soft.any():
            gam = arr.gamma[arr.soft, None] * arr.normals[arr.soft]
            tors = np.zeros((len(gam), 2, dim + 1))
            tors[:, :, :dim] = -gam[:, None, :]
            tors[:, 0, dim], tors[:, 1, dim] = 1.0, -1.0
            C[lay.torsion_at] = tors.ravel()
    normals = C[n_cone:r1]
    normals[lay.normal_at] = arr.normals.ravel()
    lo = np.empty(C.shape[0])
    u = np.empty(C.shape[0])
    lo[:n_cone] = -np.inf
    u[:n_cone] = 0.0
    lo[n_cone:r1] = f_min
    u[n_cone:r1] = f_max
    if n_tau:
        C[r1:] = JT
        lo[r1:] = -t
        u[r1:] = t
    blocks = {"cone": slice(0, n_cone), "normal": slice(n_cone, r1), "torque": slice(r1, C.shape[0])}
    if f_min == 0.0 and f_max == math.inf:  # the face rows sum to −k μ cos(π/k) n·f
        if arr.plain and not n_tau:  # every normal row is implied
            kept = np.arange(n_cone)
        else:
            keep = np.ones(C.shape[0], dtype=bool)
            keep[n_cone:r1] = (arr.mu == 0.0) | arr.frictionless
            kept = np.flatnonzero(keep)
    else:
        kept = np.arange(C.shape[0])
    kept.setflags(write=False)

    if objective == "l2":
        H, g = np.eye(n), np.zeros(n)
    else:
        r = number_in_range("regularization", regularization, 0.0, math.inf, lo_open=True)
        H, g = r * np.eye(n), np.add.reduce(normals, axis=0)
    return GraspForceQP(
        H=H,
        g=g,
        A=A,
        b=b,
        C=C,
        l=lo,
        u=u,
        contacts=contacts,
        slices=lay.slices,
        normals=normals.copy(),
        blocks=blocks,
        G=G,
        external_wrench=w,
        friction_edges=k,
        objective=objective,
        reference=c_bar,
        length=size,
        kept_rows=kept,
        force_scale=max(
            1.0,
            float(np.maximum.reduce(np.abs(b))),
            f_min,
            f_max if f_max < math.inf else 0.0,
            float(np.max(t)) if n_tau else 0.0,
        ),
    )


def _moved_wrench(w: np.ndarray, dlt: np.ndarray, size: float) -> np.ndarray:
    """The wrench w (about c) about c̄ = c − dlt with torques divided by ``size``.

    [f; (τ + dlt × f) / size] (planar: τ + dlt_x f_y − dlt_y f_x).
    """
    out = w.copy()
    if w.size == 3:
        out[2] = (w[2] + dlt[0] * w[1] - dlt[1] * w[0]) / size
        return out
    f0, f1, f2 = w[0], w[1], w[2]
    x, y, z = dlt[0], dlt[1], dlt[2]
    out[3] = (w[3] + y * f2 - z * f1) / size
    out[4] = (w[4] + z * f0 - x * f2) / size
    out[5] = (w[5] + x * f1 - y * f0) / size
    return out


# --- the common case in a handful of array operations -----------------------------------------
#
# Spatial hard-finger contacts with μ > 0 (``plain``) and no joint torques: every nonzero of A, G
# and C that depends on the grasp is linear in the per-contact features
# F_i = [μ_i n_i, t1_i, t2_i, n_i, q_i, r_i] (q_i = (p_i − c̄)/L, r_i = p_i − c), so one product
# F @ M gives them all and one indexed store puts them in place; the constant entries (the
# identity blocks of A and G) come from a template. Same matrices as the general path above
# (to round-off), which the tests compare against.

#: Rows of the stacked buffer [A; G; C]: A 0-5, G 6-11, C from 12.
_A0, _G0, _C0 = 0, 6, 12


@dataclass(frozen=True)
class _Plan:
    """What one build of ``m`` plain spatial contacts with ``k`` faces needs, made once."""

    n: int
    n_cone: int
    M: np.ndarray  # (18, nnz per contact): feature → coefficient map
    at: np.ndarray  # (m, nnz per contact): flat positions in the (12 + n_cone + m, n) buffer
    template: np.ndarray  # the buffer with its constant entries (identity blocks of A and G)
    u_cone: np.ndarray  # l, u templates with f_min = 0 and no f_max
    l_cone: np.ndarray
    eye: np.ndarray
    slices: tuple[slice, ...]
    kept_cone: np.ndarray  # arange(n_cone): the normal rows are implied
    kept_all: np.ndarray


_EPS3 = np.zeros((3, 3, 3))  # Levi-Civita: (q × f)_b = Σ_{c,a} ε_bca q_c f_a
for _b, _c, _a in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    _EPS3[_b, _c, _a], _EPS3[_b, _a, _c] = 1.0, -1.0


@lru_cache(maxsize=128)
def _plan(m: int, k: int) -> _Plan:
    n, n_cone = 3 * m, k * m
    phi = 2.0 * np.pi * (np.arange(k) + 0.5) / k
    nz = 3 * k + 3 + 9 + 9
    M = np.zeros((18, nz))
    eye3 = np.eye(3)
    for j in range(k):  # face j: −μ cos(π/k) n + cos φ_j t1 + sin φ_j t2
        M[0:3, 3 * j : 3 * j + 3] = -np.cos(np.pi / k) * eye3
        M[3:6, 3 * j : 3 * j + 3] = np.cos(phi[j]) * eye3
        M[6:9, 3 * j : 3 * j + 3] = np.sin(phi[j]) * eye3
    M[9:12, 3 * k : 3 * k + 3] = eye3  # the normal-force row
    for b in range(3):  # torque rows of A (from q) and of G (from r): coefficient of f_a in τ_b
        for a in range(3):
            M[12:15, 3 * k + 3 + 3 * b + a] = _EPS3[b, :, a]
            M[15:18, 3 * k + 12 + 3 * b + a] = _EPS3[b, :, a]
    rows = 12 + n_cone + m
    at = np.empty((m, nz), dtype=np.intp)
    for i in range(m):
        cols = 3 * i + np.arange(3)
        cone = (_C0 + k * i + np.arange(k))[:, None] * n + cols[None, :]
        tau = np.arange(3)[:, None] * n + cols[None, :]
        at[i] = np.concatenate(
            [cone.ravel(), (_C0 + n_cone + i) * n + cols, ((_A0 + 3) * n + tau).ravel(), ((_G0 + 3) * n + tau).ravel()]
        )
    template = np.zeros((rows, n))
    for i in range(m):
        template[_A0 : _A0 + 3, 3 * i : 3 * i + 3] = eye3
        template[_G0 : _G0 + 3, 3 * i : 3 * i + 3] = eye3
    u_cone = np.zeros(n_cone + m)
    u_cone[n_cone:] = np.inf
    l_cone = np.full(n_cone + m, -np.inf)
    l_cone[n_cone:] = 0.0
    out = _Plan(
        n=n,
        n_cone=n_cone,
        M=M,
        at=at,
        template=template,
        u_cone=u_cone,
        l_cone=l_cone,
        eye=np.eye(n),
        slices=uniform_slices(m, 3),
        kept_cone=np.arange(n_cone),
        kept_all=np.arange(n_cone + m),
    )
    for frozen in (M, at, template, u_cone, l_cone, out.eye, out.kept_cone, out.kept_all):
        frozen.setflags(write=False)
    return out


def _build_plain(
    contacts: Sequence[Contact],
    external_wrench: npt.ArrayLike | None,
    friction_edges: int,
    center: npt.ArrayLike | None,
    objective: str,
    regularization: float,
    min_normal_force: float,
    max_normal_force: float | None,
) -> GraspForceQP | None:
    """:func:`build_grasp_force_qp` for plain spatial contacts without joint torques, or None.

    On None the general path builds, and raises for bad input: every check here either passes
    or defers to it.
    """
    cs = contacts if type(contacts) is tuple else tuple(contacts)
    m = len(cs)
    if (
        not 0 < m <= MAX_CONTACTS
        or type(friction_edges) is not int
        or not (MIN_EDGES <= friction_edges <= MAX_EDGES)
        or objective not in OBJECTIVES
    ):
        return None
    for c in cs:
        if type(c) is not Contact or c.model != "pcwf" or not c.mu > 0.0 or c.position.shape != (3,):
            return None
    k = friction_edges
    X = np.array([c.position for c in cs] + [c.normal for c in cs])  # (2m, 3)
    mu = np.array([c.mu for c in cs])
    P, N = X[:m], X[m:]
    nz = N[:, 2]
    if center is None:
        c = None
    else:
        c = coordinates("center", center, (3,))
    w = np.zeros(6) if external_wrench is None else as_vector("external_wrench", external_wrench, (6,))
    wl = w.tolist()
    if max(map(abs, wl)) > MAX_FORCE:
        return None
    f_min = (
        min_normal_force
        if type(min_normal_force) is float and 0.0 <= min_normal_force <= MAX_FORCE
        else number_in_range("min_normal_force", min_normal_force, 0.0, MAX_FORCE, "N")
    )
    f_max = math.inf
    if max_normal_force is not None:
        f_max = number_in_range("max_normal_force", max_normal_force, f_min, MAX_FORCE, "N")
    if objective == "normal":
        r = (
            regularization
            if type(regularization) is float and 0.0 < regularization < math.inf
            else number_in_range("regularization", regularization, 0.0, math.inf, lo_open=True)
        )

    pl = _plan(m, k)
    n, n_cone = pl.n, pl.n_cone
    c_bar = np.add.reduce(P, axis=0) * (1.0 / m)
    R = P - c_bar
    size = math.sqrt(np.maximum.reduce(np.add.reduce(R * R, axis=1)))
    if not size >= MIN_TORQUE_LENGTH:  # coincident contacts, or an underflow: the general rule
        c_bar, scale = grasp_scale(P)
        size = float(scale)
        R = P - c_bar
    size = float(size)
    F = np.empty((m, 18))
    np.multiply(N, mu[:, None], out=F[:, 0:3])
    big = np.abs(nz) > 0.9
    if np.logical_or.reduce(big):  # e = e_x where |n_z| > 0.9 (the tangent rule): e = (bx, 0, bz)
        bx = big.astype(float)
        bz = 1.0 - bx
        ne = np.where(big, N[:, 0], nz)
        s = 1.0 / np.sqrt(1.0 - ne * ne)
        ny = N[:, 1] * s
        F[:, 3] = ny * bz  # t1 = (n × e) s
        F[:, 4] = (nz * bx - N[:, 0] * bz) * s
        F[:, 5] = -ny * bx
        np.multiply(N, (ne * s)[:, None], out=F[:, 6:9])  # t2 = (n (n·e) − e) s
        F[:, 6] -= bx * s
        F[:, 8] -= bz * s
    else:  # e = e_z throughout: t1 = (n × e_z) s, t2 = (n n_z − e_z) s, s = 1 / |n × e_z|
        s = 1.0 / np.sqrt(1.0 - nz * nz)
        F[:, 3] = N[:, 1] * s
        F[:, 4] = -N[:, 0] * s
        F[:, 5] = 0.0
        np.multiply(N, (nz * s)[:, None], out=F[:, 6:9])
        F[:, 8] -= s
    F[:, 9:12] = N
    np.multiply(R, 1.0 / size, out=F[:, 12:15])
    if c is None:
        F[:, 15:18] = P
    else:
        np.subtract(P, c, out=F[:, 15:18])
    buf = pl.template.copy()
    buf.reshape(-1)[pl.at] = F @ pl.M
    A, G, C = buf[_A0 : _A0 + 6], buf[_G0 : _G0 + 6], buf[_C0:]
    # b = −[f; (τ + (c − c̄) × f) / L], the load about c̄ with torques divided by L
    f0, f1, f2, t0, t1, t2 = wl
    x, y, z = (c_bar if c is None else c_bar - c).tolist()  # c − c̄ = −(this)
    bl = [-f0, -f1, -f2, -(t0 - y * f2 + z * f1) / size, -(t1 - z * f0 + x * f2) / size, -(t2 - x * f1 + y * f0) / size]
    b = np.array(bl)
    lo, u = pl.l_cone.copy(), pl.u_cone.copy()
    implied = f_min == 0.0 and f_max == math.inf  # the face rows imply n·f >= 0
    if not implied:
        lo[n_cone:] = f_min
        u[n_cone:] = f_max
    normals = C[n_cone:]
    if objective == "l2":
        H, g = pl.eye.copy(), np.zeros(n)
    else:
        H, g = pl.eye * r, np.add.reduce(normals, axis=0)
    return GraspForceQP(
        H=H,
        g=g,
        A=A,
        b=b,
        C=C,
        l=lo,
        u=u,
        contacts=cs,
        slices=pl.slices,
        normals=normals.copy(),
        blocks={"cone": slice(0, n_cone), "normal": slice(n_cone, n_cone + m), "torque": slice(n_cone + m, n_cone + m)},
        G=G,
        external_wrench=w,
        friction_edges=k,
        objective=objective,
        reference=c_bar,
        length=size,
        kept_rows=pl.kept_cone if implied else pl.kept_all,
        force_scale=max(1.0, max(map(abs, bl)), f_min, f_max if f_max < math.inf else 0.0),
    )

"""Primitive contact wrenches: the generators of the grasp wrench space.

Conventions (``docs/conventions.md``):

* Spatial wrench w = [f; (p − c) × f / ρ], shape (6,); planar wrench
  w = [f_x, f_y, ((p − c) × f)_z / ρ], shape (3,).
* c is the torque reference (the object's centre of mass), default the origin
  of the object frame; ρ is a characteristic length [m] that makes torques
  commensurate with forces, default ρ = max_i ‖p_i − c‖ (an object model may pass
  its own max radius, the GraspIt convention). With these, wrenches are
  dimensionless per unit normal force.
* Primitives per contact: ``fpc`` one (the normal n); ``pcwf`` the k pyramid
  edges (2 in the plane); ``sfc`` the k edges plus the two torsion primitives
  [n; ((p − c) × n ± γ n) / ρ].

Construction (one for every path, vectorised): a force f of contact i maps to its
wrench by the row product f @ Gᵢᵀ with Gᵢᵀ = [I, [p_i − c]×ᵀ / ρ] (:func:`moment_blocks`,
the transposed grasp-matrix block), and the pyramid edges come from the contact
frames of :mod:`.friction`; so the primitives of m contacts are one batched product
(m, k, 3) @ (m, 3, 6), for one grasp or for N grasps at once (:mod:`~fivehand.grasp.vectorised`).

Scale: the verdicts (force closure, rank) do not depend on c or ρ, so they are
computed on the *normalised* wrenches of :func:`grasp_scale` (c = the contacts'
centroid, ρ = the largest distance from it), which are the same numbers at every
scale and placement of a grasp; values that depend on the convention (ε, volume)
are mapped back to the caller's c and ρ exactly (:func:`wrench_map`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

# The accepted range of the torque length ρ [m]: the verdicts are independent of ρ
# throughout (they are computed on normalised wrenches); beyond it ε and the volume
# would be dominated by one block of the wrench.
from .._util.input_limits import MAX_TORQUE_LENGTH, MIN_TORQUE_LENGTH
from .._util.validation import number_in_range
from .contact import Contact, ContactArrays, contact_arrays, coordinates
from .friction import DEFAULT_EDGES, check_edges, contact_frames, pyramid_edges


def torque_reference(contacts: Sequence[Contact], center: npt.ArrayLike | None = None) -> np.ndarray:
    """The torque reference c, shape (2,) or (3,) [m]; default the origin."""
    dim = contacts[0].dim
    if center is None:
        return np.zeros(dim)
    return coordinates("center", center, (dim,))


def check_torque_length(rho: float) -> float:
    """ρ [m] checked against [MIN_TORQUE_LENGTH, MAX_TORQUE_LENGTH]."""
    return number_in_range("torque_length", rho, MIN_TORQUE_LENGTH, MAX_TORQUE_LENGTH, "m")


def max_distance(r: np.ndarray) -> np.ndarray:
    """max_i ‖r_i‖ over the second-to-last axis of ``r`` (..., m, d).

    Coordinates are bounded (±10 m), so the squares cannot overflow; a result below
    1e-150 (where they could underflow) is recomputed with the rows divided by their
    largest ``|component|`` first.
    """
    out = np.sqrt(np.maximum.reduce(np.add.reduce(r * r, axis=-1), axis=-1))
    if np.minimum.reduce(out, axis=None) < 1e-150:
        a = np.maximum.reduce(np.abs(r), axis=(-2, -1))
        safe = np.where(a > 0.0, a, 1.0)
        u = r / safe[..., None, None]
        out = a * np.sqrt(np.maximum.reduce(np.add.reduce(u * u, axis=-1), axis=-1))
    return out


def torque_length(contacts: Sequence[Contact], center: np.ndarray, rho: float | None = None) -> float:
    """ρ [m]: ``rho`` if given, else max ‖p_i − c‖.

    The default is 1 if every contact is at c, i.e. within ``MIN_TORQUE_LENGTH`` of it: so it is always
    inside the accepted range.
    """
    return _rho(contact_arrays(contacts), center, rho)


def grasp_scale(positions: np.ndarray) -> tuple[np.ndarray, np.ndarray | np.float64]:
    """The normalising reference of grasps: centroid c̄ (..., d) and size L (...) [m].

    ``positions`` (..., m, d). L = max_i ‖p_i − c̄‖, or 1 when all contacts coincide (lie
    within ``MIN_TORQUE_LENGTH`` of c̄: dividing by a smaller, e.g. subnormal, size would
    overflow; such a grasp has no torque arms and is not force closure).
    """
    c = np.add.reduce(positions, axis=-2) * (1.0 / positions.shape[-2])
    size = max_distance(positions - c[..., None, :])
    if size.ndim == 0:
        return c, size if size >= MIN_TORQUE_LENGTH else np.float64(1.0)
    return c, np.where(size >= MIN_TORQUE_LENGTH, size, 1.0)


def _linear_blocks() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(L3, B3, L2, B2): Gᵢᵀ = (q @ L + B) reshaped, q = r / ρ (spatial 3 × 6, planar 2 × 3)."""
    B3 = np.zeros((3, 6))
    B3[:, :3] = np.eye(3)
    L3 = np.zeros((3, 3, 6))
    for a in range(3):  # row a of Gᵢᵀ maps e_a to [e_a, q × e_a]: the torque part is linear in q
        for c in range(3):
            L3[c, a, 3:] = np.cross(np.eye(3)[c], np.eye(3)[a])
    B2 = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    L2 = np.zeros((2, 2, 3))
    L2[1, 0, 2], L2[0, 1, 2] = -1.0, 1.0  # (q × f)_z = q_x f_y − q_y f_x
    out = (L3.reshape(3, 18), B3.ravel(), L2.reshape(2, 6), B2.ravel())
    for x in out:
        x.setflags(write=False)
    return out


_L3, _B3, _L2, _B2 = _linear_blocks()


def moment_blocks(r: np.ndarray, rho: float | np.ndarray) -> np.ndarray:
    """Gᵢᵀ with f @ Gᵢᵀ = [f, (r × f)/ρ]: shape (..., 3, 6) for r (..., 3), (..., 2, 3) planar.

    ``rho`` is a scalar or an array broadcasting against r[..., 0].
    """
    r = np.asarray(r, dtype=float)
    q = r * (1.0 / float(rho)) if np.ndim(rho) == 0 else r / np.asarray(rho, dtype=float)[..., None]
    if r.shape[-1] == 2:
        return (q @ _L2 + _B2).reshape(r.shape[:-1] + (2, 3))
    return (q @ _L3 + _B3).reshape(r.shape[:-1] + (3, 6))


def wrench_map(c_from: np.ndarray, rho_from: npt.ArrayLike, c_to: np.ndarray, rho_to: npt.ArrayLike) -> np.ndarray:
    """M with w_to = M w_from for the same force about another reference and length.

    [f; (p − c_to) × f / ρ_to] = M [f; (p − c_from) × f / ρ_from], for every p and f:
    M = [[I, 0], [[c_from − c_to]× / ρ_to, (ρ_from / ρ_to) I]]. Shapes: c (..., 3) → (..., 6, 6),
    c (..., 2) → (..., 3, 3).
    """
    dlt = np.asarray(c_from, dtype=float) - np.asarray(c_to, dtype=float)
    rho_to = np.asarray(rho_to, dtype=float)
    ratio = np.asarray(rho_from, dtype=float) / rho_to
    q = dlt / rho_to[..., None]
    if dlt.shape[-1] == 2:
        M = np.zeros(dlt.shape[:-1] + (3, 3))
        M[..., 0, 0] = M[..., 1, 1] = 1.0
        M[..., 2, 0], M[..., 2, 1] = -q[..., 1], q[..., 0]
        M[..., 2, 2] = ratio
        return M
    M = np.zeros(dlt.shape[:-1] + (6, 6))
    for i in range(3):
        M[..., i, i] = 1.0
        M[..., 3 + i, 3 + i] = ratio
    x, y, z = q[..., 0], q[..., 1], q[..., 2]
    M[..., 3, 1], M[..., 3, 2] = -z, y  # [c_from − c_to]× / ρ_to in the force columns
    M[..., 4, 0], M[..., 4, 2] = z, -x
    M[..., 5, 0], M[..., 5, 1] = -y, x
    return M


def _torsion_rows(arr: ContactArrays, Gt: np.ndarray, rho: float | np.ndarray) -> np.ndarray:
    """The two torsion primitives [n; (r × n ± γ n)/ρ] of every contact, (m, 2, 6)."""
    base = np.einsum("mi,mij->mj", arr.normals, Gt)
    tors = np.zeros_like(base)
    tors[:, 3:] = (arr.gamma / rho)[:, None] * arr.normals
    return np.stack([base + tors, base - tors], axis=1)


def contact_wrenches(
    arr: ContactArrays, k: int, center: np.ndarray, rho: float | np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Primitive wrenches of one grasp's contacts about ``center`` with length ``rho``.

    Returns:
        (W, counts): W, shape (n_prim, 3 | 6), one row per primitive stacked by contact;
        counts, shape (m,), primitives per contact (1 frictionless, k or 2 with friction,
        + 2 torsion primitives for a soft finger with γ > 0).
    """
    S = contact_frames(arr.normals)
    E = pyramid_edges(S, arr.mu, k)  # (m, k', d); μ = 0 gives k' copies of n
    Gt = moment_blocks(arr.positions - center, rho)
    W = E @ Gt
    m, kk, D = W.shape
    if arr.plain:
        return W.reshape(m * kk, D), np.full(m, kk)
    frictional = arr.mu > 0.0
    twist = arr.soft & (arr.gamma > 0.0)
    counts = np.where(frictional, kk, 1) + 2 * twist
    keep = np.arange(kk) < np.where(frictional, kk, 1)[:, None]
    if twist.any():
        W = np.concatenate([W, _torsion_rows(arr, Gt, rho)], axis=1)
        keep = np.concatenate([keep, np.repeat(twist[:, None], 2, axis=1)], axis=1)
    return W[keep], counts


def primitive_wrenches(
    contacts: Sequence[Contact],
    friction_edges: int = DEFAULT_EDGES,
    center: npt.ArrayLike | None = None,
    torque_length_m: float | None = None,
) -> np.ndarray:
    """All primitive wrenches of a grasp, stacked by contact.

    Args:
        contacts: m contacts, all planar or all spatial.
        friction_edges: k, edges of each spatial pyramid, in [3, 64].
        center: torque reference c, shape (2,) | (3,) [m]; default origin.
        torque_length_m: ρ [m] in [1e-12, 1e9]; default max_i ‖p_i − c‖.

    Returns:
        W, shape (n_prim, 3) planar or (n_prim, 6) spatial, one row per primitive.
    """
    arr = contact_arrays(contacts)
    k = check_edges(friction_edges)
    c = torque_reference(contacts, center)
    rho = _rho(arr, c, torque_length_m)
    return contact_wrenches(arr, k, c, rho)[0]


def _rho(arr: ContactArrays, c: np.ndarray, rho: float | None) -> float:
    """ρ: ``rho`` checked, else max ‖p_i − c‖, or 1 when that is below MIN_TORQUE_LENGTH."""
    if rho is not None:
        return check_torque_length(rho)
    r = float(max_distance(arr.positions - c))
    return r if r >= MIN_TORQUE_LENGTH else 1.0


def normalized_wrenches(arr: ContactArrays, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The primitives about the grasp's own scale (:func:`grasp_scale`).

    Returns:
        (W, counts, c̄, L): W about the centroid c̄ with length L, counts as in
        :func:`contact_wrenches`. The caller's wrenches for reference c and length ρ
        are W @ wrench_map(c̄, L, c, ρ)ᵀ.
    """
    c_bar, size = grasp_scale(arr.positions)
    W, counts = contact_wrenches(arr, k, c_bar, size)
    return W, counts, c_bar, float(size)


def user_convention(
    arr: ContactArrays, center: npt.ArrayLike | None = None, rho: float | None = None
) -> tuple[np.ndarray, float]:
    """The caller's torque reference and length, checked: (c (d,), ρ)."""
    c = np.zeros(arr.dim) if center is None else coordinates("center", center, (arr.dim,))
    return c, _rho(arr, c, rho)

"""Friction cones and their linearisations, for one contact or for arrays of them.

Conventions (``docs/conventions.md``):

* Spatial tangent basis: e = (0, 0, 1) unless ``|n · e_z| > 0.9``, then e = (1, 0, 0);
  t1 = normalize(n × e), t2 = n × t1 (so (t1, t2, n) is right-handed).
* Friction pyramid with k edges (default 8):
  f_j = n + μ (cos(2πj/k) t1 + sin(2πj/k) t2), j = 0 … k−1, NOT normalised (each
  edge has normal component 1). The edges lie on the cone, so the pyramid is
  inscribed: a force inside it is inside the true cone.
* The same pyramid as inequalities on f:
  (cos φ_j t1 + sin φ_j t2) · f <= μ cos(π/k) (n · f), φ_j = 2π(j + ½)/k.
* Planar cone (2-D): t = (−n_y, n_x) (n turned by +90°); exactly two edges
  n ± μ t, and the exact inequalities ±t · f <= μ (n · f).
* A frictionless contact (μ = 0 or model ``fpc``) has the single edge n.

Every construction goes through the *contact frame* S = [n; t1; t2] (rows, shape
(3, 3), or [n; t] in the plane): an edge is the row [1, μ cos φ_j, μ sin φ_j] times S
and a face the row [−μ cos(π/k), cos φ_j, sin φ_j] times S. The array functions
(:func:`contact_frames`, :func:`pyramid_edges`, :func:`pyramid_faces`) take any
leading shape (contacts, or grasps × contacts) and are what the force-closure test,
the batch analysis and the grasp-force QP all use; the one-contact functions below
are thin views of them.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import numpy.typing as npt

from .._util.errors import InvalidParameter

# The smallest and largest number of pyramid edges accepted. Three is the smallest
# pyramid that bounds the tangent plane; 64 edges approximate the circular cone to
# 0.12 % (1 − cos(π/64)) while the cost of every metric grows with k.
from .._util.input_limits import MAX_FRICTION_EDGES as MAX_EDGES
from .._util.input_limits import MIN_FRICTION_EDGES as MIN_EDGES

#: Default number of edges of the spatial friction pyramid.
DEFAULT_EDGES = 8


def check_edges(k: object) -> int:
    """``k`` as an int in [MIN_EDGES, MAX_EDGES], else :class:`InvalidParameter`."""
    allowed = f"an integer in [{MIN_EDGES}, {MAX_EDGES}]"
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)):
        raise InvalidParameter("friction_edges", k, allowed)
    if not MIN_EDGES <= k <= MAX_EDGES:
        raise InvalidParameter("friction_edges", k, allowed)
    return int(k)


#: e_z and e_x, and the matrices K with n @ K = n × e for each (the tangent-basis rule).
_E = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
_K = np.array(
    [[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]]
)


def contact_frames(normals: np.ndarray) -> np.ndarray:
    """Contact frames of unit normals: rows [n, t1, t2] (spatial) or [n, t] (planar).

    Args:
        normals: unit normals, shape (..., 3) or (..., 2).

    Returns:
        S, shape (..., 3, 3) or (..., 2, 2); S[..., 0, :] is n.
    """
    n = np.asarray(normals, dtype=float)
    if n.shape[-1] == 2:
        out = np.empty(n.shape[:-1] + (2, 2))
        out[..., 0, :] = n
        out[..., 1, 0] = -n[..., 1]
        out[..., 1, 1] = n[..., 0]
        return out
    out = np.empty(n.shape[:-1] + (3, 3))
    out[..., 0, :] = n
    big = np.abs(n[..., 2]) > 0.9
    if np.logical_or.reduce(big, axis=None):
        pick = big.astype(np.intp)
        e, K = _E[pick], _K[pick]
        ne = np.where(big, n[..., 0], n[..., 2])
        t1 = (n[..., None, :] @ K)[..., 0, :]
    else:  # e = e_z for every contact
        e, ne = _E[0], n[..., 2]
        t1 = n @ _K[0]
    # |n × e| = sqrt(1 − (n·e)²) for a unit n; t2 = n × t1 = (n (n·e) − e) / |n × e|
    s = (1.0 / np.sqrt(1.0 - ne * ne))[..., None]
    np.multiply(t1, s, out=out[..., 1, :])
    np.multiply(n * ne[..., None] - e, s, out=out[..., 2, :])
    return out


@lru_cache(maxsize=128)
def _coefficient_rows(k: int, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """(base, per_mu) with coefficient rows = base + μ per_mu, shapes (k, 3) / (2, 2)."""
    if kind == "planar-edges":
        base, per_mu = np.array([[1.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 1.0], [0.0, -1.0]])
    elif kind == "planar-faces":
        base, per_mu = np.array([[0.0, 1.0], [0.0, -1.0]]), np.array([[-1.0, 0.0], [-1.0, 0.0]])
    else:
        phi = 2.0 * np.pi * (np.arange(k) + (0.5 if kind == "faces" else 0.0)) / k
        trig = np.stack([np.zeros(k), np.cos(phi), np.sin(phi)], axis=1)
        if kind == "edges":  # [1, μ cos φ_j, μ sin φ_j]
            base, per_mu = np.tile([1.0, 0.0, 0.0], (k, 1)), trig
        else:  # [−μ cos(π/k), cos φ_j, sin φ_j]
            base = trig
            per_mu = np.tile([-np.cos(np.pi / k), 0.0, 0.0], (k, 1))
    base.setflags(write=False)
    per_mu.setflags(write=False)
    return base, per_mu


def edge_coefficients(mu: npt.ArrayLike, k: int, planar: bool = False) -> np.ndarray:
    """Pyramid edges in frame coordinates: rows [1, μ cos φ_j, μ sin φ_j], φ_j = 2πj/k.

    Args:
        mu: friction coefficients, shape (...).
        k: number of edges (spatial); a planar cone always has 2, [1, ±μ].
        planar: the planar cone's edges (d = 2) instead of the spatial pyramid's.

    Returns:
        shape (..., k, 3) spatial or (..., 2, 2) planar.
    """
    base, per_mu = _coefficient_rows(k, "planar-edges" if planar else "edges")
    return base + np.asarray(mu, dtype=float)[..., None, None] * per_mu


def face_coefficients(mu: npt.ArrayLike, k: int, planar: bool = False) -> np.ndarray:
    """Pyramid faces in frame coordinates: rows [−μ cos(π/k), cos φ_j, sin φ_j], φ_j = 2π(j + ½)/k.

    Planar: [−μ, ±1]. A force f is inside when every row times S f is <= 0. Shapes as
    :func:`edge_coefficients`.
    """
    base, per_mu = _coefficient_rows(k, "planar-faces" if planar else "faces")
    return base + np.asarray(mu, dtype=float)[..., None, None] * per_mu


def pyramid_edges(frames: np.ndarray, mu: npt.ArrayLike, k: int = DEFAULT_EDGES) -> np.ndarray:
    """Edges of the friction pyramids of contacts with ``frames`` (..., d, d) and coefficients ``mu`` (...).

    Shape (..., k, 3) or (..., 2, 2); μ = 0 gives k copies of n.
    """
    planar = frames.shape[-1] == 2
    return edge_coefficients(mu, k, planar) @ frames


def pyramid_faces(frames: np.ndarray, mu: npt.ArrayLike, k: int = DEFAULT_EDGES) -> np.ndarray:
    """Face rows of the pyramids, shape (..., k, 3) or (..., 2, 2): inside iff rows · f <= 0."""
    planar = frames.shape[-1] == 2
    return face_coefficients(mu, k, planar) @ frames


# --- one contact ------------------------------------------------------------------------------


def tangent_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tangent vectors (t1, t2), shape (3,) each, of the unit normal ``n`` (3,)."""
    S = contact_frames(np.asarray(n, dtype=float))
    return S[1], S[2]


def cone_edges(n: np.ndarray, mu: float, k: int = DEFAULT_EDGES) -> np.ndarray:
    """Edges of the friction cone at normal ``n``, shape (k, 3) or (2, 2); (1, d) if μ = 0.

    Each edge has normal component exactly 1 [N per unit normal force].
    """
    n = np.asarray(n, dtype=float)
    if mu == 0.0:
        return n[None, :].copy()
    if n.size == 3:
        k = check_edges(k)
    return pyramid_edges(contact_frames(n), mu, k)


def cone_faces(n: np.ndarray, mu: float, k: int = DEFAULT_EDGES) -> np.ndarray:
    """Face rows A, shape (k, 3) or (2, 2), with the pyramid = {f : A f <= 0}.

    Spatial: row j = cos φ_j t1 + sin φ_j t2 − μ cos(π/k) n, φ_j = 2π(j + ½)/k.
    Planar: rows ±t − μ n (exact). These are the same polyhedron as
    :func:`cone_edges`.
    """
    n = np.asarray(n, dtype=float)
    if n.size == 3:
        k = check_edges(k)
    return pyramid_faces(contact_frames(n), mu, k)


def cone_margin(f: np.ndarray, n: np.ndarray, mu: float, k: int = DEFAULT_EDGES) -> float:
    """Smallest slack −max_j(A_j f) of force ``f`` in the pyramid [N]; >= 0 inside.

    For μ = 0 the margin is −‖f_t‖ (only the normal direction is allowed) capped
    by the normal force n·f.
    """
    f = np.asarray(f, dtype=float)
    n = np.asarray(n, dtype=float)
    if mu == 0.0:
        return float(min(f @ n, -np.linalg.norm(f - (f @ n) * n)))
    return float(-np.max(cone_faces(n, mu, k) @ f))

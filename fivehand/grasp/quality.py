"""Grasp quality: Ferrari–Canny ε (L1 and L∞) and the grasp-wrench-space volume.

Conventions (``docs/conventions.md``):

* ε L1: radius of the largest origin-centred ball inside the convex hull of the
  primitive wrenches (``scipy.spatial.ConvexHull``, i.e. qhull). Units are those
  of the wrenches: per unit total normal force, torques divided by ρ.
* ε L∞: the same radius for the hull of the Minkowski sum ⊕_i {w_i,1 … w_i,k}
  (Ferrari & Canny 1992: one primitive of every contact summed), which grows as
  Π_i k_i points, so only for small contact sets (``max_points``).
* A grasp that is not in force closure has ε = 0 (both norms), never negative;
  degenerate (flat) hulls have ε = 0 and volume 0, never an exception.
* Volume: the d-dimensional volume of the L1 hull (0 if flat).

Scale: the hull is computed on well-conditioned wrenches (the grasp's normalised
wrenches, or the given ones with each column divided by its largest ``|entry|``) and
mapped back exactly: a linear map w' = M w sends the facet a·w + o <= 0 to
(M⁻ᵀa)·w' + o <= 0, whose distance from the origin is −o / ‖M⁻ᵀa‖, and multiplies
the volume by ``|det M|``. So ε and the volume are those of the caller's convention at
any ρ in [1e-12, 1e9] m and any torque reference within the coordinate limits.

Cost: qhull's time grows with the number of facets; at 200 contacts × 8 edges
(1600 wrenches in 6-D) the ε L1 hull takes about 0.3 s (see bench/README.md). ε L∞ is
refused above ``MAX_MINKOWSKI_POINTS`` = 1024 summed points (about 1 s).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.spatial import ConvexHull, QhullError

from .._util.errors import InvalidParameter
from .contact import Contact, contact_arrays
from .force_closure import ForceClosureResult, as_wrench_array, closure_one, column_scales
from .friction import DEFAULT_EDGES, check_edges
from .wrench import normalized_wrenches, user_convention, wrench_map

#: Default cap on the Minkowski-sum size for ε L∞: its 6-D hull takes about 1 s at 1024
#: points (5 contacts × 4 edges) and 14 s at 4096 (4 contacts × 8 edges), so larger sums
#: are refused before any work.
MAX_MINKOWSKI_POINTS = 1_024


def wrench_hull(W: np.ndarray) -> ConvexHull | None:
    """The convex hull (qhull) of the wrenches ``W`` (n, d); None when it is flat or degenerate."""
    try:
        return ConvexHull(W)
    except (QhullError, ValueError):
        return None


def hull_epsilon(W: np.ndarray, Minv: np.ndarray | None = None) -> float:
    """Min over hull facets of the origin's distance to the facet; 0 if outside/flat.

    With ``Minv`` (d, d) = M⁻¹, the distance is that in the image w' = M w of the hull.
    """
    hull = wrench_hull(W)
    if hull is None:
        return 0.0
    return facet_epsilon(hull, Minv)


def facet_epsilon(hull: ConvexHull, Minv: np.ndarray | None) -> float:
    """The smallest distance from the origin to a facet of ``hull``; 0 when the origin is outside.

    The distance is in the image w' = M w when ``Minv`` = M⁻¹ is given.
    """
    offsets = -hull.equations[:, -1]  # qhull facet normals are unit
    if Minv is None:
        eps = float(np.min(offsets))
    else:
        a = hull.equations[:, :-1] @ Minv
        eps = float(np.min(offsets / np.sqrt(np.einsum("ij,ij->i", a, a))))
    return eps if eps > 0.0 else 0.0


def _column_scaled(wrenches: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    W = as_wrench_array(wrenches)
    s = column_scales(W)
    return W / s, s


def epsilon_l1(wrenches: npt.ArrayLike) -> float:
    """Ferrari–Canny ε L1 of primitive ``wrenches`` (n, d); 0 if not force closure."""
    Ws, s = _column_scaled(wrenches)
    if not closure_one(Ws)[0]:
        return 0.0
    return hull_epsilon(Ws, np.diag(1.0 / s))


def gws_volume(wrenches: npt.ArrayLike) -> float:
    """Volume of the convex hull of ``wrenches`` (n, d); 0 when the hull is flat."""
    Ws, s = _column_scaled(wrenches)
    hull = wrench_hull(Ws) if Ws.shape[0] > Ws.shape[1] else None
    return 0.0 if hull is None else float(hull.volume * np.prod(s))


def check_minkowski_size(sizes: Sequence[int] | np.ndarray, max_points: int) -> None:
    """Refuse a Minkowski sum of groups of ``sizes`` points with more than ``max_points``."""
    total = float(np.prod(np.asarray(sizes, dtype=float)))
    if total > max_points:
        raise InvalidParameter(
            "contacts",
            f"{total:.3g} Minkowski-sum points",
            f"at most {max_points}",
            "ε L∞ is for small contact sets; use fewer contacts or friction edges",
        )


def minkowski_sum(groups: Sequence[np.ndarray], max_points: int = MAX_MINKOWSKI_POINTS) -> np.ndarray:
    """Vertices covering ⊕ groups (each (k_i, d)), pruned to hull vertices as it grows."""
    check_minkowski_size([len(g) for g in groups], max_points)
    S = groups[0]
    for g in groups[1:]:
        S = (S[:, None, :] + g[None, :, :]).reshape(-1, S.shape[1])
        if len(S) > 4 * S.shape[1] * 50:
            hull = wrench_hull(S)
            if hull is not None:
                S = S[hull.vertices]
    return S


def _normalized(
    contacts: Sequence[Contact], friction_edges: int, center: npt.ArrayLike | None, torque_length: float | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """(W, counts, M⁻¹, |det M|, rank-and-verdict) for the grasp's normalised wrenches."""
    arr = contact_arrays(contacts)
    k = check_edges(friction_edges)
    c, rho = user_convention(arr, center, torque_length)
    W, counts, c_bar, size = normalized_wrenches(arr, k)
    M = wrench_map(c_bar, size, c, rho)
    return W, counts, np.linalg.inv(M), abs(float(np.linalg.det(M)))


def epsilon_linf(
    contacts: Sequence[Contact],
    friction_edges: int = DEFAULT_EDGES,
    center: npt.ArrayLike | None = None,
    torque_length: float | None = None,
    max_points: int = MAX_MINKOWSKI_POINTS,
) -> float:
    """Ferrari–Canny ε L∞ (per unit normal force at every contact); 0 if not FC.

    Refused (:class:`InvalidParameter`, before any hull) when the Minkowski sum would
    have more than ``max_points`` points.
    """
    W, counts, Minv, _ = _normalized(contacts, friction_edges, center, torque_length)
    check_minkowski_size(counts, max_points)
    if not closure_one(W)[0]:
        return 0.0
    groups = np.split(W, np.cumsum(counts)[:-1])
    return hull_epsilon(minkowski_sum(groups, max_points), Minv)


@dataclass(frozen=True)
class GraspQuality:
    """Quality figures of a grasp (see module docs for units).

    Attributes:
        force_closure: the exact verdict for the discretised cones.
        rank: rank of the primitive wrenches.
        epsilon_l1: Ferrari–Canny ε L1 (0 if not FC).
        volume: GWS (L1 hull) volume.
    """

    force_closure: bool
    rank: int
    epsilon_l1: float
    volume: float


def grasp_quality(
    contacts: Sequence[Contact],
    friction_edges: int = DEFAULT_EDGES,
    center: npt.ArrayLike | None = None,
    torque_length: float | None = None,
) -> GraspQuality:
    """Force closure, rank, ε L1 and GWS volume of a grasp in one call (one hull)."""
    fc, eps, volume = closure_and_hull(contacts, friction_edges, center, torque_length)
    return GraspQuality(fc.is_force_closure, fc.rank, eps, volume)


def closure_and_hull(
    contacts: Sequence[Contact],
    friction_edges: int = DEFAULT_EDGES,
    center: npt.ArrayLike | None = None,
    torque_length: float | None = None,
) -> tuple[ForceClosureResult, float, float]:
    """(force-closure result, ε L1, volume) from one set of normalised wrenches and one hull."""
    W, _, Minv, det = _normalized(contacts, friction_edges, center, torque_length)
    fc = ForceClosureResult(*_closure(W))
    hull = wrench_hull(W) if W.shape[0] > W.shape[1] else None
    if hull is None:
        return fc, 0.0, 0.0
    eps = facet_epsilon(hull, Minv) if fc.is_force_closure else 0.0
    return fc, eps, float(hull.volume) * det


def _closure(W: np.ndarray) -> tuple[bool, float, int, int, float]:
    fc, margin, rank, residual = closure_one(W)
    return fc, margin, rank, W.shape[1], residual

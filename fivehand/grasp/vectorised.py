"""Grasp analysis on arrays: force closure, margin, rank and ε L1 of N grasps at once.

Inputs are plain arrays, for N grasps of m contacts each (the same m for all):

* ``positions`` (N, m, 3) [m] and ``normals`` (N, m, 3), inward (any non-zero
  length, normalised here); or (N, m, 2) both, for planar grasps;
* ``mu`` a scalar, (m,) or (N, m); μ = 0 makes a contact frictionless.

Every contact is a hard finger (``pcwf``; a frictionless one when μ = 0) with the
conventions of :mod:`fivehand.grasp`: k-edge inscribed pyramids, wrenches
[f; (p − c) × f / ρ], ε = 0 when not in force closure, degenerate grasps "not force
closure" and never an exception. Soft fingers and mixed models: use the per-grasp
functions (:func:`~fivehand.grasp.force_closure`, :func:`~fivehand.grasp.grasp_quality`).

The construction is the one the per-grasp functions use (:mod:`.friction`,
:mod:`.wrench`), applied with a leading grasp axis: contact frames, pyramid edges and
moment blocks are batched array products, with no loop over grasps or contacts; the
force-closure kernel decides the rank and two projection certificates for the whole
stack at once and runs NNLS only for the grasps those leave open
(:func:`.force_closure.closure_stack`). ε needs one qhull per grasp in force closure.

The verdict, rank and margin are computed on each grasp's normalised wrenches, so they
are the same as the per-grasp :func:`~fivehand.grasp.force_closure` gives and do not
depend on ``center`` or ``torque_length``; ε is that of the caller's convention.
(A frictionless contact contributes k copies of its normal here, where the per-grasp
functions keep one: the hull, the verdict and ε are the same, the margin, a lower
bound on the LP margin either way, can differ.)

Memory is bounded: the grasps are processed in chunks of about 260 k wrench entries (2 MB).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from .._util.errors import InvalidParameter
from .contact import MAX_CONTACTS, MAX_COORDINATE, MAX_MU
from .force_closure import closure_stack
from .friction import DEFAULT_EDGES, check_edges, contact_frames, pyramid_edges
from .quality import facet_epsilon, wrench_hull
from .wrench import (
    MAX_TORQUE_LENGTH,
    MIN_TORQUE_LENGTH,
    grasp_scale,
    max_distance,
    moment_blocks,
    wrench_map,
)

#: Wrench entries (grasps × primitives × d) handled at once.
CHUNK_ENTRIES = 2**18


@dataclass(frozen=True)
class BatchClosure:
    """Force closure of N grasps (:func:`batch_force_closure`).

    Attributes:
        force_closure: shape (N,), the verdicts.
        margin: shape (N,), lower bounds on the LP margin t* (0 where not in force closure).
        rank: shape (N,), rank of each grasp's primitive wrenches.
        epsilon_l1: shape (N,), Ferrari–Canny ε L1 in the caller's convention (0 where
            not in force closure), or None when not requested.
        dim: the wrench-space dimension d (3 planar, 6 spatial).
    """

    force_closure: np.ndarray
    margin: np.ndarray
    rank: np.ndarray
    epsilon_l1: np.ndarray | None
    dim: int

    def __post_init__(self) -> None:
        n = self.force_closure.shape
        arrays = [self.force_closure, self.margin, self.rank]
        if self.epsilon_l1 is not None:
            arrays.append(self.epsilon_l1)
        if any(a.shape != n for a in arrays) or len(n) != 1:
            raise InvalidParameter("BatchClosure", [a.shape for a in arrays], "arrays of one shape (N,)")
        for a in arrays:
            a.setflags(write=False)

    def __len__(self) -> int:
        return int(self.force_closure.shape[0])

    def check(self) -> bool:
        """The result is self-consistent.

        Margin > 0 and rank = d exactly where in force closure, ε >= 0 and ε > 0 only there.
        """
        fc = self.force_closure
        ok = np.array_equal(self.margin > 0.0, fc) and bool(np.all(self.rank[fc] == self.dim))
        if self.epsilon_l1 is not None:
            e = self.epsilon_l1
            ok = ok and bool(np.all(e >= 0.0)) and not bool(np.any(e[~fc] > 0.0))
        return ok


def _first_bad(name: str, bad: np.ndarray) -> str:
    """``name[i, j]`` of the first True entry of ``bad`` (the leading axes of the array)."""
    idx = np.argwhere(bad)[0]
    return f"{name}[{', '.join(str(int(i)) for i in idx)}]"


def _array(name: str, value: Any, shape: str) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidParameter(name, type(value).__name__, f"an array of {shape} finite numbers") from None
    if not np.all(np.isfinite(a)):
        bad = ~np.isfinite(a)
        raise InvalidParameter(_first_bad(name, bad), a[tuple(np.argwhere(bad)[0])], "a finite number")
    return a


def check_arrays(positions: Any, normals: Any, mu: Any = 0.5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Validated (positions (N, m, d), unit normals (N, m, d), μ (N, m)).

    Raises naming the first offending entry, e.g. ``normals[3, 1]``.
    """
    P = _array("positions", positions, "shape (N, m, 3) or (N, m, 2)")
    if P.ndim != 3 or P.shape[2] not in (2, 3) or P.shape[1] < 1:
        raise InvalidParameter("positions", f"array of shape {P.shape}", "shape (N, m, 3) or (N, m, 2), m >= 1")
    N, m, d = P.shape
    if m > MAX_CONTACTS:
        raise InvalidParameter("positions", f"{m} contacts per grasp", f"at most {MAX_CONTACTS}")
    far = np.abs(P) > MAX_COORDINATE
    if far.any():
        where = np.argwhere(far)[0]
        raise InvalidParameter(
            _first_bad("positions", far[..., :].any(axis=-1)),
            P[where[0], where[1]].tolist(),
            f"coordinates within ±{MAX_COORDINATE:g} m",
        )
    Nn = _array("normals", normals, f"shape {P.shape}")
    if Nn.shape != P.shape:
        raise InvalidParameter("normals", f"array of shape {Nn.shape}", f"shape {P.shape}, like positions")
    scale = np.max(np.abs(Nn), axis=-1)
    if np.any(scale == 0.0):
        bad = scale == 0.0
        raise InvalidParameter(_first_bad("normals", bad), [0.0] * d, "a non-zero direction")
    Nn = Nn / scale[..., None]
    Nn = Nn / np.sqrt(np.einsum("...i,...i->...", Nn, Nn))[..., None]
    M = _array("mu", mu, f"a scalar, ({m},) or ({N}, {m})")
    try:
        M = np.broadcast_to(M, (N, m))
    except ValueError:
        raise InvalidParameter("mu", f"array of shape {M.shape}", f"a scalar, ({m},) or ({N}, {m})") from None
    out = (M < 0.0) | (M > MAX_MU)
    if out.any():
        raise InvalidParameter(_first_bad("mu", out), float(M[tuple(np.argwhere(out)[0])]), f"[0, {MAX_MU:g}]")
    return P, Nn, M


def _convention(center: Any, torque_length: Any, P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The caller's torque references (N, d) and lengths (N,), checked.

    Defaults: the origin and ρ = max ‖p_i − c‖ per grasp.
    """
    N, m, d = P.shape
    if center is None:
        c = np.zeros((N, d))
    else:
        c0 = _array("center", center, f"shape ({d},) or ({N}, {d})")
        try:
            c = np.broadcast_to(c0, (N, d))
        except ValueError:
            raise InvalidParameter("center", f"array of shape {c0.shape}", f"shape ({d},) or ({N}, {d})") from None
        far = np.abs(c) > MAX_COORDINATE
        if far.any():
            i = int(np.argwhere(far)[0][0])
            raise InvalidParameter(
                f"center[{i}]" if c0.ndim > 1 else "center", c[i].tolist(), f"coordinates within ±{MAX_COORDINATE:g} m"
            )
    if torque_length is None:
        rho = max_distance(P - c[:, None, :]) if N else np.ones(0)
        rho = np.where(rho >= MIN_TORQUE_LENGTH, rho, 1.0)  # coinciding contacts: as torque_length()
    else:
        r = _array("torque_length", torque_length, f"a scalar or ({N},)")
        try:
            rho = np.broadcast_to(r, (N,))
        except ValueError:
            raise InvalidParameter("torque_length", f"array of shape {r.shape}", f"a scalar or ({N},)") from None
        bad = (rho < MIN_TORQUE_LENGTH) | (rho > MAX_TORQUE_LENGTH)
        if bad.any():
            raise InvalidParameter(
                _first_bad("torque_length", bad) if r.ndim else "torque_length",
                float(rho[np.argmax(bad)]),
                f"[{MIN_TORQUE_LENGTH:g}, {MAX_TORQUE_LENGTH:g}] m",
            )
    return c, rho


def stacked_wrenches(
    P: np.ndarray, Nn: np.ndarray, M: np.ndarray, k: int, center: np.ndarray, rho: np.ndarray
) -> np.ndarray:
    """Primitive wrenches of validated arrays, shape (N, m·k', D).

    k' = k (2 planar) edges per contact, about ``center`` (N, d) with lengths ``rho`` (N,).
    """
    N, m, d = P.shape
    E = pyramid_edges(contact_frames(Nn), M, k)  # (N, m, k', d)
    Gt = moment_blocks(P - center[:, None, :], rho[:, None])  # (N, m, d, D)
    W = E @ Gt
    return W.reshape(N, m * W.shape[2], W.shape[3])


def batch_wrenches(
    positions: Any,
    normals: Any,
    mu: Any = 0.5,
    friction_edges: int = DEFAULT_EDGES,
    center: Any = None,
    torque_length: Any = None,
) -> np.ndarray:
    """Primitive wrenches of N grasps, shape (N, m·k, 6) (planar: (N, 2m, 3)), in the caller's convention.

    The default convention is c = origin, ρ = max ‖p_i − c‖ per grasp; rows are stacked by contact as
    :func:`~fivehand.grasp.primitive_wrenches` stacks them.
    """
    P, Nn, M = check_arrays(positions, normals, mu)
    k = check_edges(friction_edges)
    c, rho = _convention(center, torque_length, P)
    return stacked_wrenches(P, Nn, M, k, c, rho)


def batch_force_closure(
    positions: Any,
    normals: Any,
    mu: Any = 0.5,
    friction_edges: int = DEFAULT_EDGES,
    *,
    epsilon: bool = False,
    center: Any = None,
    torque_length: Any = None,
) -> BatchClosure:
    """Force closure, margin, rank and (optionally) ε L1 of N grasps at once.

    Args:
        positions: contact points, shape (N, m, 3) or (N, m, 2) [m], ``|coordinates| <= 10 m``.
        normals: inward normals, same shape (normalised here; zero is refused).
        mu: friction coefficients in [0, 10]: a scalar, (m,) or (N, m).
        friction_edges: k in [3, 64] (spatial; a planar cone has its 2 exact edges).
        epsilon: also compute ε L1 (one qhull per grasp in force closure).
        center: torque reference(s) for ε, shape (d,) or (N, d) [m]; default origin.
        torque_length: ρ for ε, a scalar or (N,) [m] in [1e-12, 1e9]; default max ‖p_i − c‖.

    Returns:
        A :class:`BatchClosure`.
    """
    P, Nn, M = check_arrays(positions, normals, mu)
    k = check_edges(friction_edges)
    c_user, rho_user = _convention(center, torque_length, P) if epsilon else (None, None)
    N, m, d = P.shape
    D = 3 if d == 2 else 6
    kk = 2 if d == 2 else k
    fc = np.zeros(N, dtype=bool)
    margin = np.zeros(N)
    rank = np.zeros(N, dtype=int)
    eps = np.zeros(N) if epsilon else None
    step = max(1, CHUNK_ENTRIES // (m * kk * D))
    for lo in range(0, N, step):
        sl = slice(lo, min(N, lo + step))
        c_bar, scale = grasp_scale(P[sl])
        size = cast(np.ndarray, scale)  # an array (chunk,): P[sl] is (chunk, m, d)
        W = stacked_wrenches(P[sl], Nn[sl], M[sl], k, c_bar, size)
        fc[sl], margin[sl], rank[sl], _ = closure_stack(W)
        if epsilon:
            assert eps is not None and c_user is not None and rho_user is not None  # all set with epsilon
            for j in np.flatnonzero(fc[sl]):
                i = lo + j
                hull = wrench_hull(W[j])
                if hull is not None:
                    Minv = np.linalg.inv(wrench_map(c_bar[j], size[j], c_user[i], rho_user[i]))
                    eps[i] = facet_epsilon(hull, Minv)
    return BatchClosure(fc, margin, rank, eps, D)

"""Postural synergies: a joint-reference subspace q_r = q_r0 + S z, and its stiffness Kz.

Following Prattichizzo, Malvezzi and Bicchi (RSS 2010) and SynGrasp, a hand
driven through synergies moves its joint references only along the s columns
of S (25 x s): Δq_r = S Δz. The synergy actuators have a stiffness Kz (s,)
[N m/rad when the columns of S are unit vectors, as eigengrasps are]: the
synergy forces σ = Sᵀ τ deflect them by Δz_r − Δz = Kz⁻¹ Δσ. ``kz = inf``
(the default) makes them rigid; then synergies only restrict the inputs, and
the grasp stiffness is that of the joints and contacts alone.

:func:`synergies_from` computes eigengrasps (Santello, Flanders and Soechting
1998; Ciocarlie and Allen 2009): the principal components of a set of grasp
configurations.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._util.errors import InvalidParameter
from ._linalg import svd
from .stiffness import stiffness_vector

#: Share of the configurations' variance the default number of eigengrasps explains.
DEFAULT_VARIANCE = 0.9


@dataclass(frozen=True, eq=False)
class Synergies:
    """A synergy matrix and its stiffness.

    Attributes:
        matrix: S, shape (25, s), columns in Pinocchio's q order [rad per unit z].
        kz: shape (s,), synergy stiffness [N m/rad]; ``inf`` = rigid (default).
        mean: shape (25,), the mean configuration the eigengrasps are about [rad], or None.
        variance: shape (s,), variance of the configurations along each column [rad²], or None.
        explained: shape (s,), share of the total variance along each column, or None.
    """

    matrix: np.ndarray
    kz: np.ndarray | float = math.inf
    mean: np.ndarray | None = None
    variance: np.ndarray | None = None
    explained: np.ndarray | None = None

    def __post_init__(self) -> None:
        S = np.array(self.matrix, dtype=float)
        if S.ndim != 2 or S.shape[1] < 1:
            raise InvalidParameter("synergies.shape", S.shape, "(n_joints, s) with s >= 1")
        if not np.isfinite(S).all():
            raise InvalidParameter("synergies", "non-finite entries", "finite numbers")
        if np.linalg.matrix_rank(S) < S.shape[1]:
            raise InvalidParameter("synergies", f"rank {np.linalg.matrix_rank(S)}", f"{S.shape[1]} independent columns")
        S.setflags(write=False)
        object.__setattr__(self, "matrix", S)
        object.__setattr__(self, "kz", stiffness_vector("kz", self.kz, S.shape[1]))

    @property
    def n_synergies(self) -> int:
        """s, the number of columns."""
        return int(self.matrix.shape[1])

    def with_stiffness(self, kz: Any) -> Synergies:
        """The same synergies with stiffness ``kz`` [N m/rad] (a number or s of them)."""
        return Synergies(self.matrix, kz, self.mean, self.variance, self.explained)


def configurations(grasps: Any) -> np.ndarray:
    """The configurations of ``grasps`` as an array (N, n): an array, or items with ``.q``."""
    if isinstance(grasps, np.ndarray):
        Q = np.asarray(grasps, dtype=float)
    else:
        if not isinstance(grasps, Iterable):
            raise InvalidParameter("grasps", grasps, "an array (N, 25) or grasps with a .q")
        rows = []
        for i, g in enumerate(grasps):
            q = getattr(g, "q", g)
            try:
                rows.append(np.asarray(q, dtype=float))
            except (TypeError, ValueError):
                raise InvalidParameter(f"grasps[{i}]", g, "a configuration (25,) or an object with .q") from None
        shapes = {r.shape for r in rows}
        if len(shapes) > 1:
            raise InvalidParameter("grasps", f"configurations of shapes {sorted(shapes)}", "one shape (n,)")
        Q = np.array(rows)
    if Q.ndim != 2 or Q.shape[0] < 2:
        raise InvalidParameter("grasps.shape", Q.shape, "(N, n_joints) with N >= 2 configurations")
    if not np.isfinite(Q).all():
        raise InvalidParameter("grasps", "non-finite joint angles", "finite angles [rad]")
    return Q


def synergies_from(
    grasps: Any, n: int | None = None, *, variance: float = DEFAULT_VARIANCE, kz: Any = math.inf
) -> Synergies:
    """Eigengrasps: the first principal components of a set of grasp configurations.

    Args:
        grasps: An array (N, 25) of configurations [rad], or N objects with a
            ``.q`` (e.g. the grasps of a synthesis run), N >= 2.
        n: Number of eigengrasps; default the fewest that explain ``variance``.
        variance: Share of the total variance in (0, 1] that fixes the default n.
        kz: Synergy stiffness [N m/rad] (number or n values); default rigid.

    Returns:
        :class:`Synergies` with orthonormal columns (the principal directions,
        by decreasing variance, each signed so its largest entry is positive),
        the mean configuration and the variance along each column.
    """
    Q = configurations(grasps)
    mean = Q.mean(axis=0)
    _, s, vt = svd(Q - mean, full=False)
    var = s**2 / (Q.shape[0] - 1)
    total = float(var.sum())
    if not total > 0:
        raise InvalidParameter("grasps", "identical configurations", "configurations that vary")
    share = var / total
    available = int(np.count_nonzero(s > 1e-12 * s[0]))
    if n is None:
        if not (isinstance(variance, (int, float)) and 0 < variance <= 1):
            raise InvalidParameter("variance", variance, "(0, 1]")
        n = min(int(np.searchsorted(np.cumsum(share), variance - 1e-12) + 1), available)
    elif isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= available:
        raise InvalidParameter("n", n, f"an integer in [1, {available}] (the configurations' rank)")
    S = vt[:n].T.copy()
    signs = np.sign(S[np.argmax(np.abs(S), axis=0), np.arange(n)])
    S *= signs
    return Synergies(S, kz, mean, var[:n].copy(), share[:n].copy())

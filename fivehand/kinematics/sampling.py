"""How a finger's joint space is sampled for its workspace.

Two schemes (:class:`WorkspaceSampling`):

* ``"grid"`` - the paper's: every joint range divided into ``n`` equal
  intervals, all ``(n + 1) ** dof`` combinations of the interval ends.
* ``"uniform"`` - ``n`` configurations drawn uniformly within the limits
  from a seeded generator (one stream per finger, derived from ``seed``).

Samples are produced in chunks as cosines and sines of the joint angles,
shape (dof, m), ready for :meth:`FingerChain.tip_from_trig`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._util.errors import InvalidParameter
from .._util.validation import choice
from ..hand.names import FINGERS
from .finger_chain import CHUNK, FingerChain

SCHEMES: tuple[str, ...] = ("grid", "uniform")
#: Allowed grid intervals per joint.
GRID_RANGE: tuple[int, int] = (1, 60)
#: Allowed number of uniform samples per finger.
SAMPLES_RANGE: tuple[int, int] = (10, 50_000_000)
#: Most configurations one finger may be asked for (memory: 24 bytes per tip).
MAX_POINTS = 50_000_000


def _integer(name: str, value: Any, lo: int, hi: int) -> int:
    """``value`` as an int in [lo, hi] (integral floats and digit strings accepted)."""
    allowed = f"an integer in [{lo}, {hi}]"
    if isinstance(value, bool):
        raise InvalidParameter(name, value, allowed)
    try:
        v = int(value)
        if isinstance(value, (float, np.floating)) and v != value:
            raise ValueError
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameter(name, value, allowed) from None
    if not lo <= v <= hi:
        raise InvalidParameter(name, value, allowed)
    return v


@dataclass(frozen=True)
class WorkspaceSampling:
    """A validated sampling scheme.

    Attributes:
        scheme: ``"grid"`` or ``"uniform"``.
        n: Intervals per joint (grid, in ``GRID_RANGE``) or samples per finger
            (uniform, in ``SAMPLES_RANGE``).
        seed: Seed of the uniform scheme (ignored by the grid).
    """

    scheme: str = "grid"
    n: int = 8
    seed: int = 0

    def __post_init__(self) -> None:
        choice("scheme", self.scheme, SCHEMES)
        if self.scheme == "grid":
            object.__setattr__(self, "n", _integer("grid", self.n, *GRID_RANGE))
        else:
            object.__setattr__(self, "n", _integer("samples", self.n, *SAMPLES_RANGE))
        object.__setattr__(self, "seed", _integer("seed", self.seed, 0, 2**63 - 1))

    def count(self, dof: int) -> int:
        """Number of configurations for a finger with ``dof`` joints."""
        return (self.n + 1) ** dof if self.scheme == "grid" else self.n

    def check_size(self, dofs: Iterable[int]) -> None:
        """Raise InvalidParameter when a finger would get more than ``MAX_POINTS`` samples."""
        worst = max(self.count(d) for d in dofs)
        if worst > MAX_POINTS:
            biggest = max(dofs)
            limit = int(math.floor(MAX_POINTS ** (1.0 / biggest))) - 1
            raise InvalidParameter(
                "grid",
                self.n,
                f"at most {limit} for a {biggest}-joint finger",
                hint=f"{worst} configurations exceed {MAX_POINTS}; use --samples for large clouds",
            )

    def trig_chunks(self, chain: FingerChain, chunk: int = CHUNK) -> Iterator[tuple[np.ndarray, np.ndarray]]:
        """Yield ``(cos q, sin q)`` of consecutive chunks of configurations, each (dof, m)."""
        if self.scheme == "grid":
            yield from _grid_chunks(chain, self.n, chunk)
        else:
            rng = np.random.default_rng([self.seed, FINGERS.index(chain.finger)])
            for start in range(0, self.n, chunk):
                m = min(chunk, self.n - start)
                q = rng.uniform(chain.lower[:, None], chain.upper[:, None], size=(chain.dof, m))
                yield np.cos(q), np.sin(q)

    def configurations(self, chain: FingerChain) -> np.ndarray:
        """All configurations as an array (N, dof) [rad] (for small samplings and tests)."""
        if self.scheme == "grid":
            axes = [np.linspace(lo, hi, self.n + 1) for lo, hi in zip(chain.lower, chain.upper, strict=False)]
            return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, chain.dof)
        rng = np.random.default_rng([self.seed, FINGERS.index(chain.finger)])
        parts = []
        for start in range(0, self.n, CHUNK):
            m = min(CHUNK, self.n - start)
            parts.append(rng.uniform(chain.lower[:, None], chain.upper[:, None], size=(chain.dof, m)).T)
        return np.concatenate(parts)


def _grid_chunks(chain: FingerChain, n: int, chunk: int) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    values = np.linspace(chain.lower, chain.upper, n + 1, axis=1)  # (dof, n + 1)
    ctab, stab = np.cos(values), np.sin(values)
    total = (n + 1) ** chain.dof
    shape = (n + 1,) * chain.dof
    for start in range(0, total, chunk):
        idx = np.unravel_index(np.arange(start, min(start + chunk, total)), shape)
        C = np.stack([ctab[k][i] for k, i in enumerate(idx)])
        S = np.stack([stab[k][i] for k, i in enumerate(idx)])
        yield C, S

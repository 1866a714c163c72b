"""One unit of synthesis work and its result.

They are the contract between the grasp synthesiser (:mod:`fivehand.synthesis.synthesize`)
and the batch runner (:mod:`fivehand.synthesis.batch`).

A :class:`SynthesisJob` is plain data (picklable, JSON-able) so that it can be
shipped to a worker process or a Dask worker; its :attr:`~SynthesisJob.job_id`
is a stable hash of its fields, used to name result files and to resume.
Its grasps are :class:`fivehand.Grasp` documents (:mod:`fivehand.document.grasp`):
every position, normal and pose in the **wrist frame** of the hand [m], ``q``
in Pinocchio's order in code and by joint name in files.
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .._util.errors import InvalidParameter
from .._util.validation import choice, number_in_range
from ..document.grasp import Grasp
from ..hand.parameters import HandParameters

GRASP_KINDS: tuple[str, ...] = ("precision", "power", "any")


@dataclass(frozen=True)
class SynthesisJob:
    """Find up to ``count`` verified grasps of one object by one hand.

    Attributes:
        hand: The hand's parameters.
        object_spec: The object, as :func:`fivehand.objects.make_object` takes it
            (a JSON-able dict; a mesh ``path`` must be absolute).
        mu: Friction coefficient hand-object, >= 0.
        kind: ``"precision"`` (2-5 fingertips), ``"power"`` (inner links and
            palm) or ``"any"``.
        count: How many grasps are wanted, >= 1 (a job file's ``grasps.count``). ``n_grasps``, its
            former name, still works as a keyword and an attribute; files and tables keep it.
        seed: Seed of every random choice: same job, same grasps.
        gravity: Gravity in the wrist frame [m/s^2], shape (3,).
        worst_axis: Also report the worst of the six axis directions of gravity.
        simulate: Also run the MuJoCo hold test (:func:`fivehand.sim.hold_test`) on every
            grasp found: a grasp is kept only when it holds along ``gravity`` (with
            ``worst_axis``, in all six axis directions), and its metrics gain
            ``sim_hold_gravity`` and ``sim_hold_6``. Needs ``pip install fivehand[sim]``.
        tau_max: Joint torque bound [N m], > 0.
        max_attempts: Candidate grasps tried before giving up, >= 1.
        plan_check: Keep a grasp only when the compliant check of its execution plan
            (:mod:`fivehand.execution`) predicts that it holds under every test load;
            False keeps every verified grasp (their documents still carry the plan
            and its predicted margins), e.g. to measure the check against simulation.
        best_of: How many verified grasps to find before keeping the best ``count`` of them
            (by score), in [count, 10^7]; ``None`` (the default) stops at ``count``, the
            fastest. The search ends at ``best_of`` grasps or ``max_attempts`` attempts, whichever
            comes first: ``best_of=max_attempts`` returns the best ``count`` of the whole budget.
        grasp_type: A grasp type of :func:`fivehand.grasp_types.grasp_types` (e.g. ``"tripod"``):
            only grasps that meet its definition are kept, and they record it; ``"all"``: ``count``
            grasps of every type that applies to the object (by its shape and width); ``None``
            (the default): by ``kind`` alone. A type sets the kind: leave ``kind`` at ``"any"``.
    """

    hand: HandParameters
    object_spec: Mapping[str, Any]
    mu: float
    kind: str = "any"
    count: int = 5
    seed: int = 0
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    worst_axis: bool = False
    tau_max: float = 1.0
    max_attempts: int = 200
    simulate: bool = False
    plan_check: bool = True
    best_of: int | None = None
    grasp_type: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.hand, HandParameters):
            raise InvalidParameter("hand", self.hand, "a fivehand.HandParameters")
        if not isinstance(self.object_spec, Mapping) or "type" not in self.object_spec:
            raise InvalidParameter("object_spec", self.object_spec, "a dict with a 'type' key")
        object.__setattr__(self, "object_spec", dict(self.object_spec))
        object.__setattr__(self, "mu", number_in_range("mu", self.mu, 0.0, 10.0))
        object.__setattr__(self, "kind", choice("kind", self.kind, GRASP_KINDS))
        object.__setattr__(self, "count", _count("count", self.count, 1, 10_000))
        object.__setattr__(self, "seed", _count("seed", self.seed, 0, 2**63 - 1))
        g = tuple(number_in_range(f"gravity[{i}]", v, -1e3, 1e3) for i, v in enumerate(self.gravity))
        if len(g) != 3:
            raise InvalidParameter("gravity", self.gravity, "3 components [m/s^2]")
        object.__setattr__(self, "gravity", g)
        object.__setattr__(self, "worst_axis", bool(self.worst_axis))
        if not isinstance(self.simulate, (bool, np.bool_)):
            raise InvalidParameter("simulate", self.simulate, "True or False")
        object.__setattr__(self, "simulate", bool(self.simulate))
        if not isinstance(self.plan_check, (bool, np.bool_)):
            raise InvalidParameter("plan_check", self.plan_check, "True or False")
        object.__setattr__(self, "plan_check", bool(self.plan_check))
        object.__setattr__(self, "tau_max", number_in_range("tau_max", self.tau_max, 0.0, 1e3, "N m", lo_open=True))
        object.__setattr__(self, "max_attempts", _count("max_attempts", self.max_attempts, 1, 10**7))
        if self.best_of is not None:
            object.__setattr__(self, "best_of", _count("best_of", self.best_of, self.count, 10**7))
        if self.grasp_type is not None:
            from ..grasp_types import grasp_type

            if self.grasp_type != "all":
                grasp_type(self.grasp_type)  # UnknownName listing the types
            if self.kind != "any":
                raise InvalidParameter(
                    "kind", self.kind, f"'any' with grasp_type {self.grasp_type!r} (it sets the kind)"
                )

    @property
    def search_count(self) -> int:
        """Verified grasps the search looks for before it stops: ``best_of``, else ``count``."""
        return self.count if self.best_of is None else self.best_of

    @property
    def n_grasps(self) -> int:
        """The former name of :attr:`count`."""
        return self.count

    def to_dict(self) -> dict[str, Any]:
        """JSON-able description; ``SynthesisJob.from_dict(job.to_dict()) == job``.

        ``simulate`` appears only when True, ``plan_check`` only when False and ``best_of`` and
        ``grasp_type`` only when set, so the ids of the jobs written before they existed (and of every job on their
        defaults) stay what they were; for the same reason ``count`` is written ``n_grasps``.
        """
        d = {_FILE_KEYS.get(k, k): v for k, v in asdict(self).items()}
        d["gravity"] = list(self.gravity)
        if not self.simulate:
            del d["simulate"]
        if self.plan_check:
            del d["plan_check"]
        if self.best_of is None:
            del d["best_of"]
        if self.grasp_type is None:
            del d["grasp_type"]
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SynthesisJob:
        """The job of a :meth:`to_dict` dict (``gravity`` defaults to (0, 0, -9.81) m/s^2)."""
        d = dict(d)
        if "n_grasps" in d:
            d["count"] = d.pop("n_grasps")
        d["hand"] = HandParameters(**d["hand"])
        d["gravity"] = tuple(d.get("gravity", (0.0, 0.0, -9.81)))
        return cls(**d)

    @functools.cached_property
    def job_id(self) -> str:
        """Stable 16-hex-digit id of this job (hash of its canonical JSON), computed once per job."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


_FILE_KEYS = {"count": "n_grasps"}  # field -> key in job dicts (hashed into job_id) and tables
_dataclass_init = SynthesisJob.__init__


@functools.wraps(_dataclass_init)
def _init_with_alias(self: SynthesisJob, *args: Any, n_grasps: int | None = None, **kwargs: Any) -> None:
    """Make ``SynthesisJob(..., n_grasps=n)``, the former spelling, mean ``count=n``.

    Args:
        self: The job being built.
        *args: The dataclass's positional arguments.
        n_grasps: The former name of ``count``; give one of the two.
        **kwargs: The dataclass's keyword arguments.
    """
    if n_grasps is not None:
        if "count" in kwargs or len(args) > 4:
            raise TypeError("SynthesisJob() takes count or n_grasps (its former name), not both")
        kwargs["count"] = n_grasps
    _dataclass_init(self, *args, **kwargs)


SynthesisJob.__init__ = _init_with_alias  # type: ignore[method-assign]


@dataclass(frozen=True)
class SynthesisResult:
    """What one job produced.

    Attributes:
        job: The job.
        grasps: Verified grasps (documents), best first (by ``metrics["score"]``).
        attempts: Candidates tried.
        seconds: Wall time spent [s].
        reason: Why fewer than ``job.count`` grasps were found (``None``
            when all were), e.g. "object wider than the hand's pad gap".
        n_verified: Verified grasps found in ``attempts`` attempts, before the best
            ``job.count`` were kept (more than ``len(grasps)`` only with ``job.best_of``;
            ``None`` given means ``len(grasps)``, as in results written before it existed).
    """

    job: SynthesisJob
    grasps: tuple[Grasp, ...]
    attempts: int
    seconds: float
    reason: str | None = None
    n_verified: int | None = None

    def __post_init__(self) -> None:
        if self.n_verified is None:
            object.__setattr__(self, "n_verified", len(self.grasps))

    def to_dict(self) -> dict[str, Any]:
        """The result as a JSON-ready dict (its job's id, the job, the grasp documents, counts)."""
        return {
            "job_id": self.job.job_id,
            "job": self.job.to_dict(),
            "grasps": [g.to_dict() for g in self.grasps],
            "attempts": self.attempts,
            "seconds": self.seconds,
            "reason": self.reason,
            "n_verified": self.n_verified,
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SynthesisResult:
        """The result of a :meth:`to_dict` dict."""
        n = d.get("n_verified")
        return cls(
            SynthesisJob.from_dict(d["job"]),
            tuple(Grasp.from_dict(g) for g in d["grasps"]),
            int(d["attempts"]),
            float(d["seconds"]),
            d.get("reason"),
            None if n is None else int(n),
        )


def _count(name: str, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise InvalidParameter(name, value, f"an integer in [{lo}, {hi}]")
    return int(value)

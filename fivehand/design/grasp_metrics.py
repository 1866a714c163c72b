"""Grasp metrics of a design sweep: one value per (hand, object, mu, seed), then their spread.

Two registries make the metric table; adding a column is one small function
and one entry:

* :data:`RESULT_METRICS`: built-in metrics of one synthesis run (a
  :class:`~fivehand.synthesis.job.SynthesisResult`, one seed), computed in the
  parent from the stored results:

  ================== ======= ==================================================================
  ``success_rate``   max     verified grasps found / attempts made, counting every verified grasp
                             (also those beyond ``count`` that ``best_of`` drops), so it is the
                             same rate with or without ``best_of`` (0 when none was tried:
                             object too wide)
  ``n_grasps``       max     verified grasps kept (at most the ``count`` asked for)
  ``best_epsilon``   max     largest Ferrari-Canny epsilon (L1) of the grasps (0 without grasps)
  ``median_epsilon`` max     median epsilon of the grasps (0 without grasps)
  ``force_ratio``    min     least total normal force / weight over the grasps (NaN without grasps)
  ``best_torque_nm`` min     largest joint torque [N m] of the best-ranked grasp (NaN without)
  ``stiffness_min``  max     grasp stiffness of the best-ranked grasp [N/m]: the smallest
                             principal translational stiffness (:mod:`fivehand.compliance`,
                             recorded by synthesis in every grasp; NaN without grasps)
  ================== ======= ==================================================================

* :data:`GRASP_METRICS`: optional per-grasp metrics, switched on by name in
  the sweep file's ``grasp_metrics``. Each is a module-level function
  ``fn(grasp: fivehand.Grasp, job: SynthesisJob) -> float`` named by a
  ``"module:function"`` string, so that local processes and Dask workers
  import it themselves; :func:`design_synthesize` runs it in the worker on
  every verified grasp and stores the value in the grasp's ``metrics`` (and
  so in ``results.csv``); its run value is the ``reduce`` of the grasps'
  values (``mean``: e.g. the share of grasps that hold; ``best``: the
  best-ranked grasp's). ``hold_rate`` is the MuJoCo hold test
  (:mod:`fivehand.sim.design_metric`, ``pip install fivehand[sim]``).

:func:`spread` turns the per-seed values into mean, standard deviation (ddof
1), min, max and the count of finite values.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, cast

import numpy as np

from .._util.errors import FivehandError, InvalidParameter
from .._util.validation import choice
from ..synthesis.job import SynthesisJob, SynthesisResult

DIRECTIONS: tuple[str, ...] = ("max", "min")
REDUCTIONS: tuple[str, ...] = ("mean", "best", "median", "max", "min")
#: Statistics of each metric over seeds, as column suffixes.
STATS: tuple[str, ...] = ("mean", "std", "min", "max", "n")


class MetricUnavailable(FivehandError):
    """A metric named in a sweep file cannot be computed in this installation."""


@dataclass(frozen=True)
class ResultMetric:
    """A metric of one synthesis run.

    Attributes:
        name: Column name.
        unit: Unit ("" for a ratio or a count).
        direction: ``"max"`` or ``"min"``: which way is better.
        description: One line for the docs and the summary.
        fn: ``SynthesisResult -> float`` (NaN when undefined).
    """

    name: str
    unit: str
    direction: str
    description: str
    fn: Callable[[SynthesisResult], float]


@dataclass(frozen=True)
class GraspMetric:
    """An optional per-grasp metric, computed in the worker (see the module doc).

    Attributes:
        name: Column name; also the key stored in each grasp's ``metrics``.
        unit, direction, description: As for :class:`ResultMetric`.
        function: ``"module:function"`` of ``fn(grasp, job) -> float``, or None
            while the code that computes it has not landed.
        reduce: How a run's grasps give the run's value: one of :data:`REDUCTIONS`.
        source: Where the function comes from (named in the error when missing).
    """

    name: str
    unit: str
    direction: str
    description: str
    function: str | None
    reduce: str = "mean"
    source: str = ""

    def __post_init__(self) -> None:
        choice("direction", self.direction, DIRECTIONS)
        choice("reduce", self.reduce, REDUCTIONS)

    def resolve(self) -> Callable[[Any, SynthesisJob], float]:
        """The function itself; MetricUnavailable when it is not set or does not import."""
        if self.function is None:
            raise MetricUnavailable(
                f"grasp metric {self.name!r} is not available yet ({self.source}): set "
                f"GRASP_METRICS[{self.name!r}].function in fivehand/design/grasp_metrics.py"
            )
        module, _, attr = self.function.partition(":")
        try:
            return getattr(importlib.import_module(module), attr)
        except (ImportError, AttributeError) as exc:
            raise MetricUnavailable(
                f"grasp metric {self.name!r} needs {self.function} ({self.source}), which cannot be imported: {exc}"
            ) from None


def _epsilons(r: SynthesisResult) -> list[float]:
    return [float(g.metrics["epsilon"]) for g in r.grasps]


def success_rate(r: SynthesisResult) -> float:
    """Verified grasps per attempt (0 without attempts)."""
    return cast(int, r.n_verified) / r.attempts if r.attempts else 0.0  # SynthesisResult sets n_verified


def n_grasps(r: SynthesisResult) -> float:
    """The number of grasps the run kept."""
    return float(len(r.grasps))


def best_epsilon(r: SynthesisResult) -> float:
    """The largest epsilon quality of the run's grasps (0 without grasps)."""
    return max(_epsilons(r), default=0.0)


def median_epsilon(r: SynthesisResult) -> float:
    """The median epsilon quality of the run's grasps (0 without grasps)."""
    e = _epsilons(r)
    return float(np.median(e)) if e else 0.0


def force_ratio(r: SynthesisResult) -> float:
    """The smallest total normal force over weight of the run's grasps (NaN when none has a weight)."""
    ratios = [
        float(g.metrics["total_normal_force"]) / float(g.metrics["weight"])
        for g in r.grasps
        if float(g.metrics.get("weight", 0.0)) > 0
    ]
    return min(ratios, default=math.nan)


def best_torque_nm(r: SynthesisResult) -> float:
    """The best grasp's largest joint torque [N m] (NaN without grasps)."""
    return float(r.grasps[0].metrics["max_torque_ratio"]) * r.job.tau_max if r.grasps else math.nan


def stiffness_min(r: SynthesisResult) -> float:
    """The best grasp's ``stiffness_min`` [N/m] (NaN without grasps)."""
    # NaN for a grasp that does not record it (a document written before synthesis did)
    return float(r.grasps[0].metrics.get("stiffness_min", math.nan)) if r.grasps else math.nan


#: The built-in metrics of one run, in table order.
RESULT_METRICS: dict[str, ResultMetric] = {
    m.name: m
    for m in (
        ResultMetric("success_rate", "", "max", "verified grasps per attempt", success_rate),
        ResultMetric("n_grasps", "", "max", "verified grasps found", n_grasps),
        ResultMetric("best_epsilon", "", "max", "largest Ferrari-Canny epsilon (L1) of the grasps", best_epsilon),
        ResultMetric("median_epsilon", "", "max", "median epsilon of the grasps", median_epsilon),
        ResultMetric("force_ratio", "", "min", "least total normal force over the object's weight", force_ratio),
        ResultMetric("best_torque_nm", "N m", "min", "largest joint torque of the best-ranked grasp", best_torque_nm),
        ResultMetric(
            "stiffness_min",
            "N/m",
            "max",
            "grasp stiffness (smallest principal translational stiffness) of the best-ranked grasp",
            stiffness_min,
        ),
    )
}

#: Optional per-grasp metrics (module doc). Plug the simulation and compliance functions in here.
GRASP_METRICS: dict[str, GraspMetric] = {
    "hold_rate": GraspMetric(
        "hold_rate",
        "",
        "max",
        "share of the grasps that hold the object in a MuJoCo simulation",
        "fivehand.sim.design_metric:hold_rate",
        reduce="mean",
        source="fivehand.sim (pip install fivehand[sim]): 1.0 when held along gravity",
    ),
}


def register_grasp_metric(metric: GraspMetric) -> None:
    """Add (or replace) a per-grasp metric; sweep files then name it in ``grasp_metrics``.

    The function must be importable by ``"module:function"`` wherever the
    sweep runs (local processes, Dask workers).
    """
    if not isinstance(metric, GraspMetric):
        raise InvalidParameter("metric", metric, "a fivehand.design.grasp_metrics.GraspMetric")
    if metric.name in RESULT_METRICS:
        raise InvalidParameter("metric.name", metric.name, "a name that is not a built-in metric")
    GRASP_METRICS[metric.name] = metric


def grasp_metric(name: str) -> GraspMetric:
    """The registered per-grasp metric ``name`` (InvalidParameter listing them when unknown)."""
    if name not in GRASP_METRICS:
        raise InvalidParameter("grasp_metrics", name, "one of " + " | ".join(GRASP_METRICS))
    return GRASP_METRICS[name]


def design_synthesize(job: SynthesisJob, metrics: Sequence[GraspMetric] = ()) -> SynthesisResult:
    """:func:`fivehand.synthesis.synthesize` of ``job``, then each per-grasp metric on every grasp.

    Module-level and picklable with its ``metrics`` (``functools.partial``).
    Without ``metrics`` it returns exactly what ``synthesize(job)`` returns.
    """
    from ..synthesis.synthesize import synthesize

    result = synthesize(job)
    if not metrics:
        return result
    fns = [(m.name, m.resolve()) for m in metrics]
    grasps = tuple(
        replace(g, metrics={**g.metrics, **{name: float(fn(g, job)) for name, fn in fns}}) for g in result.grasps
    )
    return replace(result, grasps=grasps)


def run_values(result: SynthesisResult, metrics: Sequence[GraspMetric] = ()) -> dict[str, float]:
    """Every built-in metric of one run, then each per-grasp metric reduced over its grasps."""
    out = {name: float(m.fn(result)) for name, m in RESULT_METRICS.items()}
    for m in metrics:
        values = [float(g.metrics[m.name]) for g in result.grasps if m.name in g.metrics]
        out[m.name] = _reduce(values, m.reduce)
    return out


def _reduce(values: list[float], how: str) -> float:
    if not values:
        return math.nan
    if how == "best":
        return values[0]  # grasps are best first
    reducers: dict[str, Callable[[list[float]], Any]] = {
        "mean": np.mean,
        "median": np.median,
        "max": np.max,
        "min": np.min,
    }
    return float(reducers[how](values))


def spread(values: Sequence[float]) -> dict[str, float]:
    """``{mean, std, min, max, n}`` over the finite ``values`` (std with ddof 1; NaN where undefined)."""
    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if len(x) == 0:
        return {"mean": math.nan, "std": math.nan, "min": math.nan, "max": math.nan, "n": 0}
    return {
        "mean": float(x.mean()),
        "std": float(x.std(ddof=1)) if len(x) > 1 else math.nan,
        "min": float(x.min()),
        "max": float(x.max()),
        "n": int(len(x)),
    }


def metric_direction(name: str, kinematic: Mapping[str, str]) -> str:
    """``"max"`` or ``"min"`` of any metric name (built-in, per-grasp, or kinematic via ``kinematic``)."""
    if name in RESULT_METRICS:
        return RESULT_METRICS[name].direction
    if name in GRASP_METRICS:
        return GRASP_METRICS[name].direction
    if name in kinematic:
        return kinematic[name]
    raise InvalidParameter("metric", name, "one of " + " | ".join([*RESULT_METRICS, *GRASP_METRICS, *kinematic]))

"""The best hand over a continuous range of HL and HB/HL for one metric, and whether it beats the noise.

:func:`optimize_design` searches the box ``sweep.optimize.hl`` x
``sweep.optimize.ratio`` by **successive grid refinement**, a derivative-free
pattern search that evaluates a whole grid at once (so every core, or every
Dask worker, is busy):

1. round 0: a ``points`` x ``points`` grid over the box, plus the reference
   hand (``sweep.optimize.reference``, default the 50th-percentile man);
2. round k: a grid of the same size centred on the best design so far, its
   spacing divided by ``points - 1`` (so it spans the best point's
   neighbours), clipped to the box; designs already evaluated are reused.

A design's objective is the metric averaged over the sweep's objects and mu,
per seed (:meth:`.table.DesignTable.hand_values`), then over the seeds; every
design sees the same seeds (common random numbers), so the comparison between
designs is paired. A design without a finite value counts as the worst.

Choosing the best of many noisy designs favours the lucky ones, so the best
and the reference are then **evaluated again on fresh seeds** (the sweep's
seeds shifted by :data:`VALIDATION_OFFSET`): the report gives the per-seed
paired difference (positive = the best design is better), its mean, the 95 %
confidence interval from Student's t, and says the difference is **within the
noise** when that interval contains 0. A kinematic metric has no seeds: it is
computed once per design, exactly, and compared as such.

Each round's runs live in ``DIR/round-<k>/`` and the validation's in
``DIR/validation/`` (design-study folders, :mod:`~fivehand.design.store`), so the optimiser
resumes like a sweep; ``DIR/optimize.json``, ``DIR/optimize.csv`` and
``DIR/optimize.png`` hold the result.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from .._util.atomic import OutputError, write_bytes_atomic, write_text_atomic
from .._util.errors import FivehandError, InvalidParameter
from ..hand.parameters import HandParameters
from .anthropometry import percentile_hand
from .grasp_metrics import RESULT_METRICS
from .kinematic_metrics import KINEMATIC_COLUMNS
from .sweep import DIGITS, DesignHand, Sweep

if TYPE_CHECKING:
    from ..synthesis.job import SynthesisJob, SynthesisResult

#: Validation seeds are the sweep's seeds plus this.
VALIDATION_OFFSET = 1000
#: Confidence level of the reported interval.
CONFIDENCE = 0.95


class OptimizeError(FivehandError):
    """The optimisation could not evaluate its designs (some tasks failed)."""


@dataclass(frozen=True)
class Evaluation:
    """One design's objective: ``values`` per seed (one value for a kinematic metric)."""

    hl: float
    ratio: float
    round: int
    label: str
    values: tuple[float, ...]

    @property
    def mean(self) -> float:
        """The mean over the seeds; NaN unless every value is finite."""
        finite = [v for v in self.values if math.isfinite(v)]
        return float(np.mean(finite)) if len(finite) == len(self.values) and finite else math.nan

    @property
    def std(self) -> float:
        """The sample standard deviation over the seeds (0 for one value)."""
        return float(np.std(self.values, ddof=1)) if len(self.values) > 1 else 0.0


@dataclass(frozen=True)
class Comparison:
    """Best design against the reference on the validation seeds.

    Attributes:
        seeds: The validation seeds (empty for a kinematic metric).
        best, reference: Their values per seed.
        difference: Mean of the per-seed differences, signed so that > 0 means the best design is better.
        ci: 95 % confidence interval of that mean (equal to it for a kinematic metric).
        within_noise: Whether the interval contains 0 (False for a kinematic metric with a difference).
    """

    seeds: tuple[int, ...]
    best: tuple[float, ...]
    reference: tuple[float, ...]
    difference: float
    ci: tuple[float, float]
    within_noise: bool


@dataclass(frozen=True)
class OptimizeResult:
    """What :func:`optimize_design` found (module doc)."""

    metric: str
    direction: str
    bounds: dict[str, tuple[float, float]]
    evaluations: tuple[Evaluation, ...]
    best: Evaluation
    reference: Evaluation
    comparison: Comparison

    @property
    def verdict(self) -> str:
        """One line: the best design, by how much it beats the reference, and whether that is noise."""
        c, b = self.comparison, self.best
        where = f"HL {b.hl:.4f} m, HB/HL {b.ratio:.3f} (HB {b.hl * b.ratio:.4f} m)"
        if not c.seeds:
            if c.difference == 0:
                return (
                    f"best {self.metric} at {where}: {b.mean:.4g}, the same as {self.reference.label} "
                    "(a kinematic metric, computed exactly)"
                )
            return (
                f"best {self.metric} at {where}: {b.mean:.4g} against {self.reference.mean:.4g} for "
                f"{self.reference.label} (a kinematic metric, computed exactly: no seed noise)"
            )
        by = (
            "no different"
            if c.difference == 0
            else f"{abs(c.difference):.3g} {'better' if c.difference > 0 else 'worse'}"
        )
        noise = "within the seed noise" if c.within_noise else "beyond the seed noise"
        return (
            f"best {self.metric} at {where}: on {len(c.seeds)} fresh seeds {_mean(c.best):.4g} against "
            f"{_mean(c.reference):.4g} for {self.reference.label}, {by} "
            f"(95% CI of the paired difference [{c.ci[0]:.3g}, {c.ci[1]:.3g}]): {noise}"
        )

    def to_dict(self) -> dict[str, Any]:
        """The JSON-able form of the result (``optimize.json``), NaN as None."""
        d = {
            "metric": self.metric,
            "direction": self.direction,
            "bounds": {k: list(v) for k, v in self.bounds.items()},
            "best": _evaluation(self.best),
            "reference": _evaluation(self.reference),
            "comparison": {**asdict(self.comparison), "confidence": CONFIDENCE},
            "verdict": self.verdict,
            "evaluations": [_evaluation(e) for e in self.evaluations],
            "method": "successive grid refinement; best and reference re-evaluated on fresh seeds, paired t interval",
        }
        from .outputs import finite_json

        return finite_json(d)


def _mean(values: Iterable[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return float(np.mean(finite)) if finite else math.nan


def _evaluation(e: Evaluation) -> dict[str, Any]:
    return {
        "label": e.label,
        "hl": e.hl,
        "ratio": e.ratio,
        "hb": round(e.hl * e.ratio, DIGITS),
        "round": e.round,
        "mean": e.mean,
        "std": e.std,
        "values": list(e.values),
    }


def optimize_design(
    sweep: Sweep,
    metric: str,
    out_dir: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    progress: bool = True,
    synthesize_fn: Callable[[SynthesisJob], SynthesisResult] | None = None,
) -> OptimizeResult:
    """Search the sweep's ``optimize`` box for the best ``metric`` (module doc); writes into ``out_dir``.

    Raises:
        InvalidParameter: ``metric`` is not a metric of the sweep.
        OutputError: ``out_dir`` holds something else and ``resume`` is False.
    """
    from .runner import run_design

    known = [*RESULT_METRICS, *(m.name for m in sweep.grasp_metrics), *KINEMATIC_COLUMNS]
    if metric not in known:
        raise InvalidParameter("--optimize", metric, "one of " + " | ".join(known))
    from .table import DesignTable

    direction = DesignTable(sweep, {}, {}, {}).direction(metric)
    kinematic = metric in KINEMATIC_COLUMNS
    out = Path(out_dir).expanduser()
    if out.exists() and not out.is_dir():
        raise OutputError(f"--out {str(out)!r} exists and is not a directory")
    if out.is_dir() and any(out.iterdir()) and not resume:
        raise OutputError(
            f"--out {str(out)!r} is not empty: pass --resume to finish an optimisation there, or choose another --out"
        )
    out.mkdir(parents=True, exist_ok=True)
    opt = sweep.optimize
    sign = 1.0 if direction == "max" else -1.0
    base = replace(sweep, objects=()) if kinematic else sweep
    ref = percentile_hand(*_reference(opt.reference))
    ref_hand = DesignHand(opt.reference, _params(ref.hl, ref.hb / ref.hl, sweep, hb=ref.hb), "percentile")

    def evaluate(
        hands: list[DesignHand], folder: Path, seeds: Sequence[int] | None = None
    ) -> dict[str, tuple[float, ...]]:
        sub = replace(base, hands=tuple(hands), seeds=tuple(seeds) if seeds is not None else base.seeds)
        summary = run_design(
            sub,
            folder,
            workers=workers,
            scheduler=scheduler,
            resume=True,
            progress=progress,
            synthesize_fn=synthesize_fn,
            figures=False,
            kinematics=kinematic,
        )
        if summary.failed:
            raise OptimizeError(
                f"{len(summary.failed)} tasks failed in {folder} (rerun with --resume): "
                + next(iter(summary.failed.values()))
            )
        table = cast(DesignTable, summary.table)  # run_design sets it
        return {h.label: tuple(table.hand_values(metric, h)) for h in hands}

    evaluated: dict[tuple[float, float], Evaluation] = {}
    centre = (0.5 * (opt.hl[0] + opt.hl[1]), 0.5 * (opt.ratio[0] + opt.ratio[1]))
    half = (0.5 * (opt.hl[1] - opt.hl[0]), 0.5 * (opt.ratio[1] - opt.ratio[0]))
    reference_eval: Evaluation | None = None
    for k in range(opt.rounds + 1):
        hls = np.clip(centre[0] + np.linspace(-1, 1, opt.points) * half[0], *opt.hl)
        rs = np.clip(centre[1] + np.linspace(-1, 1, opt.points) * half[1], *opt.ratio)
        new = [
            (hl, r, DesignHand(f"r{k}-HL{hl:g}-R{r:g}", _params(hl, r, sweep), "optimize"))
            for hl in dict.fromkeys(round(float(h), DIGITS) for h in hls)
            for r in dict.fromkeys(round(float(x), DIGITS) for x in rs)
            if (hl, r) not in evaluated
        ]
        new = [n for n in new if n[2].params != ref_hand.params]  # a hand once per folder
        values = evaluate([h for _, _, h in new] + ([ref_hand] if k == 0 else []), out / f"round-{k}")
        for hl, r, h in new:
            evaluated[(hl, r)] = Evaluation(hl, r, k, h.label, values[h.label])
        if k == 0:
            reference_eval = Evaluation(ref_hand.params.hl, ref_hand.ratio, 0, ref_hand.label, values[ref_hand.label])
        best = _best(list(evaluated.values()), sign)
        centre = (best.hl, best.ratio)
        half = (half[0] / (opt.points - 1), half[1] / (opt.points - 1))
    best = _best(list(evaluated.values()), sign)
    assert reference_eval is not None  # evaluated in round 0
    if kinematic:
        diff = sign * (best.mean - reference_eval.mean)
        comparison = Comparison((), best.values, reference_eval.values, diff, (diff, diff), False)
    else:
        seeds = tuple(s + VALIDATION_OFFSET for s in sweep.seeds)
        best_hand = DesignHand(best.label, _params(best.hl, best.ratio, sweep), "optimize")
        v = evaluate([best_hand, ref_hand], out / "validation", seeds)
        comparison = _compare(seeds, v[best_hand.label], v[ref_hand.label], sign)
    result = OptimizeResult(
        metric,
        direction,
        {"hl": cast("tuple[float, float]", tuple(opt.hl)), "ratio": cast("tuple[float, float]", tuple(opt.ratio))},
        tuple(evaluated.values()),
        best,
        reference_eval,
        comparison,
    )
    write_text_atomic(out / "optimize.json", json.dumps(result.to_dict(), indent=2) + "\n")
    write_text_atomic(out / "optimize.csv", _csv(result))
    write_bytes_atomic(out / "optimize.png", _figure(result))
    return result


def _reference(text: str) -> tuple[str, int]:
    sex, p = text.rsplit("-p", 1)
    return sex, int(p)


def _params(hl: float, ratio: float, sweep: Sweep, hb: float | None = None) -> HandParameters:
    """The hand HL x HB/HL with the sweep's side, proportions and density (those of its first hand)."""
    p = sweep.hands[0].params if sweep.hands else HandParameters()
    return HandParameters(
        hl=hl,
        hb=round(hl * ratio, DIGITS) if hb is None else hb,
        side=p.side,
        proportions=p.proportions,
        density=p.density,
    )


def _best(evals: list[Evaluation], sign: float) -> Evaluation:
    """The best mean (NaN worst), ties to the first evaluated."""
    score = [sign * e.mean if math.isfinite(e.mean) else -math.inf for e in evals]
    return evals[int(np.argmax(score))]


def _compare(seeds: Sequence[int], best: Sequence[float], ref: Sequence[float], sign: float) -> Comparison:
    """Paired per-seed differences (NaN as the worst: no grasp) and their t interval."""
    from scipy import stats

    b = np.array([v if math.isfinite(v) else -sign * math.inf for v in best], dtype=float)
    r = np.array([v if math.isfinite(v) else -sign * math.inf for v in ref], dtype=float)
    with np.errstate(invalid="ignore"):
        d = sign * (b - r)
    d = np.where(np.isnan(d), 0.0, d)  # both without a value: no difference
    mean = float(np.mean(d))
    if len(d) < 2 or not np.all(np.isfinite(d)):
        return Comparison(tuple(seeds), tuple(best), tuple(ref), mean, (-math.inf, math.inf), True)
    half = float(stats.t.ppf(0.5 + CONFIDENCE / 2, len(d) - 1) * np.std(d, ddof=1) / math.sqrt(len(d)))
    lo, hi = mean - half, mean + half
    return Comparison(tuple(seeds), tuple(best), tuple(ref), mean, (lo, hi), bool(lo <= 0.0 <= hi))


def _csv(result: OptimizeResult) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["round", "label", "hl", "hb", "ratio", "mean", "std", "values"])
    for e in [*result.evaluations, result.reference]:
        w.writerow(
            [
                e.round,
                e.label,
                e.hl,
                round(e.hl * e.ratio, DIGITS),
                e.ratio,
                e.mean,
                e.std,
                ";".join(repr(v) for v in e.values),
            ]
        )
    return buf.getvalue()


def _figure(result: OptimizeResult) -> bytes:
    from .outputs import new_figure, png_bytes

    plt = new_figure()
    fig, ax = plt.subplots(figsize=(6.2, 4.6), layout="constrained")
    evals = list(result.evaluations)
    means = np.array([e.mean for e in evals])
    sc = ax.scatter(
        [e.hl for e in evals],
        [e.ratio for e in evals],
        c=means,
        s=[70 - 15 * e.round for e in evals],
        cmap="viridis" if result.direction == "max" else "viridis_r",
        edgecolors="k",
        linewidths=0.4,
    )
    fig.colorbar(sc, ax=ax, label=f"{result.metric} (mean over seeds)")
    ax.plot(result.best.hl, result.best.ratio, "*", ms=16, mfc="none", mec="C3", mew=1.5, label="best")
    ax.plot(result.reference.hl, result.reference.ratio, "D", ms=9, mfc="none", mec="k", label=result.reference.label)
    ax.set_xlabel("hand length HL [m]")
    ax.set_ylabel("HB / HL")
    ax.set_title(
        f"optimising {result.metric} ({'max' if result.direction == 'max' else 'min'}): {len(evals)} designs",
        fontsize=10,
    )
    ax.legend(fontsize=8, loc="best")
    return png_bytes(fig)

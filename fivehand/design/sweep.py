"""Sweep files: which hands, objects, friction coefficients and seeds a design study covers.

A sweep file is a YAML (or JSON) mapping; only ``hands``, ``objects`` and
``mu`` are required::

    hands:                          # at least one of grid, percentiles, explicit
      grid:                         # every HL with every HB/HL
        hl: [0.17, 0.19, 0.21]      # [m]; or {start: 0.16, stop: 0.22, num: 4}
        ratio: [0.42, 0.47]         # HB/HL in [0.38, 0.58]
      percentiles:                  # ANSUR II hands (docs/design-study.md)
        sex: [female, male]         # default both
        p: [5, 50, 95]              # default all three
      explicit:
        - {name: default, hl: 0.19, hb: 0.09}
    proportions: [paper, buchholz]  # each hand in each (default [paper])
    side: right                     # right | left
    density: 1100                   # [kg/m^3], for the mass
    objects:                        # the one object schema, as in job files
      - {name: rectangle, type: box, size: [0.10, 0.05, 0.03], mass: 0.1}
      - {name: mug, type: mesh, path: meshes/mug.stl, density: 1000}   # relative to this file
    mu: [0.5, 1.0]                  # a number or a list, each in [0, 10]
    seeds: 3                        # seeds 0, 1, 2; or a list [0, 7, 9]
    grasps: {kind: any, count: 5, max_attempts: 100}   # per (hand, object, mu, seed)
    gravity: [0, 0, -9.81]          # wrist frame [m/s^2]
    worst_axis: false
    tau_max: 1.0                    # [N m]
    kinematics: {grid: 6}           # workspace grid intervals per joint
    grasp_metrics: []               # optional per-grasp metrics, e.g. [hold_rate]
    pareto: [mass_kg, success_rate] # the two metrics of the Pareto front
    optimize:                       # for fivehand design --optimize METRIC
      hl: [0.165, 0.210]            # bounds [m]
      ratio: [0.42, 0.48]           # bounds on HB/HL
      rounds: 2                     # grid refinements after the first grid
      points: 3                     # points per axis of each grid
      reference: male-p50           # the percentile hand the optimum is compared with

It expands (:func:`expand_sweep`) into :class:`DesignHand` s (grid hands
first, then percentile hands, then explicit ones, each in every
proportions) and one :class:`~fivehand.synthesis.job.SynthesisJob` per
(hand, object, mu, seed), hand-major, so that hands finish one after another.
Every field is checked before any work, through the project's reading
function and the schema :class:`fivehand.document.sweep.SweepFileModel`
(``fivehand schema design``): a problem raises :class:`SweepFileError`
naming the file and the field, e.g. ``sweep.yaml: hands.grid.ratio[1]=0.7 is
invalid: allowed [0.38, 0.58]``.
"""

from __future__ import annotations

import functools
import hashlib
import json
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .._util.errors import FivehandError, InvalidParameter
from ..hand.parameters import HB_RANGE, HandParameters
from ..synthesis.batch.jobfile import JobFileError, read_objects, read_spec, validate_file
from ..synthesis.job import SynthesisJob
from .anthropometry import percentile_hand
from .grasp_metrics import RESULT_METRICS, GraspMetric, grasp_metric
from .kinematic_metrics import KINEMATIC_COLUMNS

if TYPE_CHECKING:
    from ..document.sweep import LinearRange, SweepFileModel

#: Digits HL and HB are rounded to when a grid or range makes them (sub-micrometre).
DIGITS = 7


class SweepFileError(JobFileError):
    """A sweep file cannot be read, or one of its fields is wrong (``path``, ``field``, ``reason``)."""


@dataclass(frozen=True)
class DesignHand:
    """One hand of a sweep.

    Attributes:
        label: Unique name, e.g. ``"HL0.19-R0.47"``, ``"female-p50"``, ``"default"``
            (``/buchholz`` appended for Buchholz proportions when both are swept).
        params: The hand.
        source: ``"grid"``, ``"percentile"`` or ``"explicit"``.
    """

    label: str
    params: HandParameters
    source: str

    @functools.cached_property
    def hand_id(self) -> str:
        """Stable 12-hex-digit id of the hand's parameters (names its file)."""
        text = json.dumps(asdict(self.params), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:12]

    @property
    def ratio(self) -> float:
        """HB/HL of the hand."""
        return self.params.hb / self.params.hl


@dataclass(frozen=True)
class OptimizeSettings:
    """Bounds ``hl`` [m] and ``ratio`` (HB/HL), ``rounds`` of refinement, ``points`` per axis, ``reference``."""

    hl: tuple[float, float] = (0.165, 0.210)
    ratio: tuple[float, float] = (0.42, 0.48)
    rounds: int = 2
    points: int = 3
    reference: str = "male-p50"


@dataclass(frozen=True)
class Sweep:
    """An expanded sweep file (module doc).

    Attributes:
        path: The sweep file, absolute.
        hands: The hands, in table order.
        objects: ``(name, object spec)`` pairs, mesh paths absolute.
        mus: Friction coefficients.
        seeds: Seeds of every (hand, object, mu).
        kind, count, max_attempts, best_of, grasp_type: Grasps wanted per run (as in job files).
        gravity, worst_axis, tau_max: As in job files.
        grid: Workspace grid intervals per joint.
        grasp_metrics: The optional per-grasp metrics switched on.
        pareto: The two metrics of the Pareto front.
        optimize: Settings of ``--optimize``.
    """

    path: Path
    hands: tuple[DesignHand, ...]
    objects: tuple[tuple[str, dict], ...]
    mus: tuple[float, ...]
    seeds: tuple[int, ...]
    kind: str = "any"
    count: int = 5
    max_attempts: int = 100
    best_of: int | None = None
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    worst_axis: bool = False
    tau_max: float = 1.0
    grid: int = 6
    grasp_type: str | None = None
    grasp_metrics: tuple[GraspMetric, ...] = ()
    pareto: tuple[str, str] = ("mass_kg", "success_rate")
    optimize: OptimizeSettings = field(default_factory=OptimizeSettings)

    def job(self, params: HandParameters, spec: Mapping[str, Any], mu: float, seed: int) -> SynthesisJob:
        """The synthesis job of one (hand, object, mu, seed)."""
        return SynthesisJob(
            hand=params,
            object_spec=spec,
            mu=mu,
            kind=self.kind,
            count=self.count,
            seed=seed,
            gravity=self.gravity,
            worst_axis=self.worst_axis,
            tau_max=self.tau_max,
            max_attempts=self.max_attempts,
            best_of=self.best_of,
            grasp_type=self.grasp_type,
        )

    def cells(self, hands: Iterable[DesignHand] | None = None) -> Iterator[tuple]:
        """``(hand, object name, spec, mu, seed, job)`` for every run, hand-major (of ``hands`` only, if given)."""
        if hands is None:
            return iter(self._cells)
        ids = {h.hand_id for h in hands}
        return (c for c in self._cells if c[0].hand_id in ids)

    @functools.cached_property
    def _cells(self) -> tuple:
        return tuple(
            (hand, name, spec, mu, seed, self.job(hand.params, spec, mu, seed))
            for hand in self.hands
            for name, spec in self.objects
            for mu in self.mus
            for seed in self.seeds
        )

    @functools.cached_property
    def jobs(self) -> tuple[SynthesisJob, ...]:
        """The synthesis job of every run, in :meth:`cells` order."""
        return tuple(c[-1] for c in self._cells)

    @functools.cached_property
    def names(self) -> dict[str, str]:
        """``job_id -> object name`` (the synthesis tables' object column)."""
        return {c[-1].job_id: c[1] for c in self._cells}

    @functools.cached_property
    def job_ids(self) -> tuple[str, ...]:
        """The ids of :attr:`jobs`, in order."""
        return tuple(j.job_id for j in self.jobs)

    def digest(self) -> str:
        """Hash of everything that decides the results (not the labels, Pareto or optimiser settings)."""
        data = {
            "hands": [h.hand_id for h in self.hands],
            "jobs": list(self.job_ids),
            "grid": self.grid,
            "grasp_metrics": [asdict(m) for m in self.grasp_metrics],
        }
        return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def load_sweep(path: str | Path) -> Sweep:
    """Read, validate and expand a sweep file (format in this module's docstring).

    Raises:
        SweepFileError: the file is unreadable, malformed, or a field is wrong.
    """
    path = Path(path).expanduser()
    return expand_sweep(read_spec(path, SweepFileError), path)


def expand_sweep(data: Any, path: str | Path = "<sweep file>") -> Sweep:
    """Validate a parsed sweep file ``data`` and expand it (``path`` names it and anchors mesh paths).

    Raises:
        SweepFileError: naming the field that is wrong.
    """
    from ..document.sweep import SweepFileModel

    path = Path(path).expanduser().absolute()
    model = validate_file(SweepFileModel, data, path, "sweep file", SweepFileError, needs="'hands', 'objects' and 'mu'")
    try:
        objects = tuple(read_objects(list(data["objects"]), path))
    except JobFileError as exc:
        raise SweepFileError(path, exc.field, exc.reason, exc.hint) from None
    hands = _hands(model, path)
    mus = tuple(model.mu) if isinstance(model.mu, list) else (model.mu,)
    if len(set(mus)) != len(mus):
        raise SweepFileError(path, "mu", f"{list(mus)} repeats a value: list each friction coefficient once")
    seeds = tuple(range(model.seeds)) if isinstance(model.seeds, int) else tuple(model.seeds)
    if len(set(seeds)) != len(seeds):
        raise SweepFileError(path, "seeds", f"{list(seeds)} repeats a seed: list each once")
    metrics = []
    for i, name in enumerate(model.grasp_metrics):
        try:
            metric = grasp_metric(name)
            metric.resolve()  # a metric that cannot run fails here, before any work
        except FivehandError as exc:
            raise SweepFileError(path, f"grasp_metrics[{i}]", str(exc)) from None
        metrics.append(metric)
    known = [*RESULT_METRICS, *(m.name for m in metrics), *KINEMATIC_COLUMNS]
    for i, name in enumerate(model.pareto):
        if name not in known:
            raise SweepFileError(
                path, f"pareto[{i}]", f"{name!r} is not a metric of this sweep: one of " + " | ".join(known)
            )
    if model.pareto[0] == model.pareto[1]:
        raise SweepFileError(path, "pareto", f"{model.pareto} names one metric twice: give two different ones")
    opt = model.optimize
    for axis in ("hl", "ratio"):
        lo, hi = getattr(opt, axis)
        if not lo < hi:
            raise SweepFileError(
                path, f"optimize.{axis}", f"[{lo:g}, {hi:g}] is not a range: give [lower, upper] with lower < upper"
            )
    if opt.points % 2 == 0:
        raise SweepFileError(
            path,
            "optimize.points",
            f"{opt.points} is even: give an odd number, so that each grid is centred on the best point so far",
        )
    try:
        sex, p = opt.reference.rsplit("-p", 1)
        percentile_hand(sex, int(p))
    except (ValueError, FivehandError):
        raise SweepFileError(
            path, "optimize.reference", f"{opt.reference!r} is not a percentile hand: one of female-p5 ... male-p95"
        ) from None
    g = tuple(model.gravity)
    return Sweep(
        path=path,
        hands=hands,
        objects=objects,
        mus=mus,
        seeds=seeds,
        kind=model.grasps.kind,
        count=model.grasps.count,
        max_attempts=model.grasps.max_attempts,
        best_of=model.grasps.best_of,
        grasp_type=model.grasps.type,
        gravity=g,
        worst_axis=model.worst_axis,
        tau_max=model.tau_max,
        grid=model.kinematics.grid,
        grasp_metrics=tuple(metrics),
        pareto=tuple(model.pareto),
        optimize=OptimizeSettings(tuple(opt.hl), tuple(opt.ratio), opt.rounds, opt.points, opt.reference),
    )


def _axis(value: list[float] | LinearRange, path: Path, field: str, lo: float, hi: float) -> list[float]:
    if isinstance(value, list):
        values = [float(v) for v in value]
    else:
        values = [round(float(v), DIGITS) for v in np.linspace(value.start, value.stop, value.num)]
        for v in values:
            if not lo <= v <= hi:
                raise SweepFileError(
                    path, field, f"the range {value.start:g} .. {value.stop:g} leaves [{lo:g}, {hi:g}]"
                )
    if len(set(values)) != len(values):
        raise SweepFileError(path, field, f"{values} repeats a value")
    return values


def _hands(model: SweepFileModel, path: Path) -> tuple[DesignHand, ...]:
    from ..hand.parameters import HL_RANGE, RATIO_RANGE

    spec = model.hands
    if spec.grid is None and spec.percentiles is None and spec.explicit is None:
        raise SweepFileError(path, "hands", "give at least one of grid, percentiles, explicit")
    base: list[tuple[str, float, float, str, str]] = []  # label, hl, hb, source, field
    if spec.grid is not None:
        hls = _axis(spec.grid.hl, path, "hands.grid.hl", *HL_RANGE)
        ratios = _axis(spec.grid.ratio, path, "hands.grid.ratio", *RATIO_RANGE)
        for hl in hls:
            for r in ratios:
                base.append((f"HL{hl:g}-R{r:g}", hl, round(hl * r, DIGITS), "grid", "hands.grid"))
    if spec.percentiles is not None:
        for sex in dict.fromkeys(spec.percentiles.sex):
            for p in dict.fromkeys(spec.percentiles.p):
                ph = percentile_hand(sex, p)
                base.append((ph.label, ph.hl, ph.hb, "percentile", "hands.percentiles"))
    for i, h in enumerate(spec.explicit or ()):
        base.append((h.name or f"explicit[{i}]", h.hl, h.hb, "explicit", f"hands.explicit[{i}]"))
    hands: list[DesignHand] = []
    seen: dict[str, str] = {}
    for proportions in dict.fromkeys(model.proportions):
        for label, hl, hb, source, where in base:
            if len(model.proportions) > 1:
                label = f"{label}/{proportions}"
            try:
                if not HB_RANGE[0] <= hb <= HB_RANGE[1]:
                    raise InvalidParameter("hb", hb, f"[{HB_RANGE[0]:g}, {HB_RANGE[1]:g}] m")
                params = HandParameters(hl=hl, hb=hb, side=model.side, proportions=proportions, density=model.density)
            except FivehandError as exc:
                raise SweepFileError(path, where, str(exc)) from None
            hand = DesignHand(label, params, source)
            if label in seen.values():
                raise SweepFileError(path, where, f"the label {label!r} is used twice: name the hands apart")
            if hand.hand_id in seen:
                raise SweepFileError(
                    path,
                    where,
                    f"{label!r} is the same hand as {seen[hand.hand_id]!r} (HL {hl:g} m, HB {hb:g} m): list it once",
                )
            seen[hand.hand_id] = label
            hands.append(hand)
    return tuple(hands)

"""The design table: every metric of every hand, per (object, mu) and per seed, from the stored results.

:func:`design_table` reads what a sweep has finished (the hands' kinematics,
the synthesis runs) into a :class:`DesignTable`, which gives

* :meth:`~DesignTable.seed_rows`: one row per hand x object x mu x seed (the
  run's metrics, :func:`.grasp_metrics.run_values`);
* :meth:`~DesignTable.design_rows`: one row per hand x object x mu, for the
  cells whose hand and seeds are all finished: the hand, its kinematic
  metrics, and each grasp metric's mean, std, min, max and n over the seeds
  (:func:`.grasp_metrics.spread`);
* :meth:`~DesignTable.hand_values`: one metric of one hand, per seed, averaged
  over the sweep's objects and mu (the finite cells), or the kinematic value:
  what the summary, the Pareto front and the optimiser compare;
* for a sweep that asks for grasp types (``grasps: {type: ...}``), :data:`TYPES_ACHIEVED`:
  per seed, how many distinct grasp types the hand achieved over all the objects and mu
  (:meth:`~DesignTable.types_achieved` gives which).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .grasp_metrics import RESULT_METRICS, STATS, metric_direction, run_values, spread
from .kinematic_metrics import KINEMATIC_COLUMNS, KinematicMetrics
from .sweep import DesignHand, Sweep

#: The per-hand metric of a typed sweep: distinct grasp types achieved over the object set, per seed.
TYPES_ACHIEVED = "types_achieved"

if TYPE_CHECKING:
    from ..synthesis.batch.store import ResultStore
    from .store import DesignStore


@dataclass
class DesignTable:
    """Finished results of a sweep (module doc).

    Attributes:
        sweep: The sweep.
        kinematics: ``{hand_id: KinematicMetrics}`` of the finished hands.
        runs: ``{(hand_id, object, mu, seed): {metric: value}}`` of the finished runs.
        run_info: Same keys: ``{job_id, attempts, found, reason, seconds}``.
    """

    sweep: Sweep
    kinematics: Mapping[str, KinematicMetrics]
    runs: Mapping[tuple, dict[str, float]]
    run_info: Mapping[tuple, dict[str, Any]]

    @property
    def grasp_metric_names(self) -> list[str]:
        """Built-in run metrics, then the sweep's per-grasp metrics."""
        return [*RESULT_METRICS, *(m.name for m in self.sweep.grasp_metrics)]

    @property
    def hand_metric_names(self) -> list[str]:
        """Metrics of a hand over the whole object set: :data:`TYPES_ACHIEVED` for a typed sweep."""
        return [TYPES_ACHIEVED] if self.sweep.grasp_type is not None else []

    @property
    def metric_names(self) -> list[str]:
        """Every metric: grasp metrics, the hand metrics, then the numeric kinematic columns."""
        return [*self.grasp_metric_names, *self.hand_metric_names, *KINEMATIC_COLUMNS]

    def direction(self, name: str) -> str:
        """``"max"`` or ``"min"``: which way metric ``name`` is better."""
        if name == TYPES_ACHIEVED:
            return "max"
        return metric_direction(name, KINEMATIC_COLUMNS)

    def types_achieved(self, hand: DesignHand) -> list[set[str]] | None:
        """Per seed, the grasp types ``hand`` achieved over every (object, mu); None until all are finished."""
        out = []
        for seed in self.sweep.seeds:
            found: set[str] = set()
            for obj, _ in self.sweep.objects:
                for mu in self.sweep.mus:
                    info = self.run_info.get((hand.hand_id, obj, mu, seed))
                    if info is None:
                        return None
                    found.update(t for t in str(info.get("types", "")).split(";") if t)
            out.append(found)
        return out

    def hand_fields(self, hand: DesignHand) -> dict[str, Any]:
        """The columns that name ``hand``: id, label, source, hl [m], hb [m], ratio, proportions, side."""
        p = hand.params
        return {
            "hand_id": hand.hand_id,
            "label": hand.label,
            "source": hand.source,
            "hl": p.hl,
            "hb": p.hb,
            "ratio": p.hb / p.hl,
            "proportions": p.proportions,
            "side": p.side,
        }

    def seed_rows(self) -> list[dict[str, Any]]:
        """One row per finished run (``seeds.csv``): the hand's fields, the cell, the run's info and metrics."""
        rows = []
        for hand, name, spec, mu, seed, _job in self.sweep.cells():
            key = (hand.hand_id, name, mu, seed)
            if key in self.runs:
                rows.append(
                    {
                        **self.hand_fields(hand),
                        "object": name,
                        "object_type": spec["type"],
                        "mu": mu,
                        "seed": seed,
                        **self.run_info[key],
                        **self.runs[key],
                    }
                )
        return rows

    def complete(self, hand: DesignHand) -> bool:
        """Whether the hand's kinematics and all its runs are finished."""
        return hand.hand_id in self.kinematics and all(
            (hand.hand_id, name, mu, seed) in self.runs for _, name, _, mu, seed, _ in self.sweep.cells([hand])
        )

    def design_rows(self) -> list[dict[str, Any]]:
        """One row per finished (hand, object, mu) cell (``design.csv``): kinematics and metric stats over seeds."""
        rows = []
        for hand in self.sweep.hands:
            kin = self.kinematics.get(hand.hand_id)
            for name, spec in self.sweep.objects:
                for mu in self.sweep.mus:
                    keys = [(hand.hand_id, name, mu, s) for s in self.sweep.seeds]
                    if kin is None or not all(k in self.runs for k in keys):
                        continue
                    row = {
                        **self.hand_fields(hand),
                        "object": name,
                        "object_type": spec["type"],
                        "mu": mu,
                        "n_seeds": len(keys),
                        **kin.columns(),
                    }
                    for m in self.grasp_metric_names:
                        stats = spread([self.runs[k][m] for k in keys])
                        row.update({f"{m}_{s}": stats[s] for s in STATS})
                    rows.append(row)
        return rows

    def hand_values(self, name: str, hand: DesignHand) -> list[float]:
        """Metric ``name`` of ``hand``: per seed, the mean over the finite (object, mu) cells.

        NaN when none is finite; a kinematic metric as one value. Empty when not finished.
        """
        if name in KINEMATIC_COLUMNS:
            kin = self.kinematics.get(hand.hand_id)
            return [] if kin is None else [float(kin.columns()[name])]
        if name == TYPES_ACHIEVED:
            per_seed = self.types_achieved(hand)
            return [] if per_seed is None else [float(len(t)) for t in per_seed]
        out = []
        for seed in self.sweep.seeds:
            cells = [
                self.runs.get((hand.hand_id, obj, mu, seed)) for obj, _ in self.sweep.objects for mu in self.sweep.mus
            ]
            present = [c for c in cells if c is not None]
            if len(present) != len(cells):
                return []
            finite = [c[name] for c in present if math.isfinite(c[name])]
            out.append(float(np.mean(finite)) if finite else math.nan)
        return out

    def hand_summary(self, name: str, hand: DesignHand) -> dict[str, float]:
        """:func:`.grasp_metrics.spread` of :meth:`hand_values`."""
        return spread(self.hand_values(name, hand))


def design_table(sweep: Sweep, store: DesignStore, synth: ResultStore) -> DesignTable:
    """The :class:`DesignTable` of what ``store`` and ``synth`` hold.

    ``store`` is the :class:`.store.DesignStore`, ``synth`` its
    :class:`~fivehand.synthesis.batch.store.ResultStore`.
    """
    runs, info = {}, {}
    for (hand, name, _, mu, seed, _job), job_id in zip(sweep.cells(), sweep.job_ids, strict=False):
        result = synth.results.get(job_id)
        if result is None:
            continue
        key = (hand.hand_id, name, mu, seed)
        runs[key] = run_values(result, sweep.grasp_metrics)
        info[key] = {
            "job_id": job_id,
            "attempts": result.attempts,
            "found": len(result.grasps),
            "reason": result.reason or "",
            "seconds": result.seconds,
            "types": ";".join(sorted({g.grasp_type for g in result.grasps if g.grasp_type})),
        }
    return DesignTable(sweep, dict(store.hands), runs, info)


def pareto_front(points: Mapping[str, tuple[float, float]], directions: tuple[str, str]) -> list[str]:
    """Keys of the non-dominated points ``{key: (x, y)}``, in the order given.

    ``directions`` is ``"max"``/``"min"`` per axis. A point dominates another when it is as good
    on both axes and better on one; points with a NaN coordinate are left out.
    """
    sign = np.array([1.0 if d == "max" else -1.0 for d in directions])
    pts = {k: sign * np.asarray(v, dtype=float) for k, v in points.items() if np.all(np.isfinite(v))}
    front = []
    for k, p in pts.items():
        dominated = any(np.all(q >= p) and np.any(q > p) for j, q in pts.items() if j != k)
        if not dominated:
            front.append(k)
    return front

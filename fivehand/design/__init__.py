"""Kinematic design study: which hand size and proportions grasp a given object set best.

- :mod:`.sweep` - the sweep file (hands x objects x mu x seeds) and its expansion;
- :mod:`.anthropometry` - ANSUR II percentile hands;
- :mod:`.kinematic_metrics` - per-hand reach, opposition, envelope, tip span, pad gap, mass;
- :mod:`.opposition` - opposition workspaces and the Kapandji-style score;
- :mod:`.grasp_metrics` - per-run grasp metrics, their spread over seeds, the per-grasp hooks;
- :mod:`.store`, :mod:`.runner` - the results folder and the resumable runner (local or Dask);
- :mod:`.table`, :mod:`.outputs` - design.csv, seeds.csv, summary.json, heat maps, Pareto front;
- :mod:`.optimize` - the optimiser over HL and HB/HL.

``fivehand design SWEEP.yaml --out DIR`` runs a sweep; docs/design-study.md describes it all.
"""

from .._util.lazy import attach
from .anthropometry import PERCENTILES, PercentileHand, percentile_hand, percentile_hands
from .sweep import DesignHand, Sweep, SweepFileError, expand_sweep, load_sweep

__all__ = [
    "PERCENTILES",
    "DesignHand",
    "PercentileHand",
    "Sweep",
    "SweepFileError",
    "expand_sweep",
    "load_sweep",
    "percentile_hand",
    "percentile_hands",
    "run_design",
    "optimize_design",
    "kinematic_metrics",
    "kapandji_score",
    "opposition_volumes",
    "GraspMetric",
    "register_grasp_metric",
]

_LAZY = {
    "run_design": "runner",
    "optimize_design": "optimize",
    "kinematic_metrics": "kinematic_metrics",
    "kapandji_score": "opposition",
    "opposition_volumes": "opposition",
    "GraspMetric": "grasp_metrics",
    "register_grasp_metric": "grasp_metrics",
}


__getattr__, __dir__ = attach(__name__, _LAZY)

"""One-call analysis of a grasp description: force closure, ε, volume and forces.

This is what ``fivehand analyze`` prints, as JSON with the fields ``force_closure``,
``epsilon``, ``rank``, ``forces``, ``normal_forces``, ``total_normal_force``,
``equilibrium_residual`` and ``status``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .force import GraspForceResult, build_grasp_force_qp, solve_grasp_force_qp
from .quality import closure_and_hull
from .spec import GraspSpec


@dataclass(frozen=True)
class GraspAnalysis:
    """Force closure, quality and optimal forces of one grasp."""

    force_closure: bool
    epsilon: float
    rank: int
    margin: float
    volume: float
    forces: GraspForceResult

    def as_dict(self) -> dict:
        """JSON-ready dictionary (NaN becomes null)."""
        f = self.forces

        def clean(a: npt.ArrayLike) -> list[float | None]:
            return [None if not np.isfinite(v) else float(v) for v in np.ravel(a)]

        def num(v: float) -> float | None:
            return float(v) if np.isfinite(v) else None

        return {
            "force_closure": bool(self.force_closure),
            "epsilon": float(self.epsilon),
            "rank": int(self.rank),
            "margin": float(self.margin),
            "volume": float(self.volume),
            "forces": [clean(row) for row in f.forces],
            "normal_forces": clean(f.normal_forces),
            "total_normal_force": num(f.total_normal_force),
            "equilibrium_residual": num(f.equilibrium_residual),
            "cone_margin": num(f.cone_margin),
            "status": f.status,
            "reason": f.reason,
            "iterations": int(f.iterations),
        }


def analyze_grasp(spec: GraspSpec) -> GraspAnalysis:
    """Analyse a validated :class:`GraspSpec`.

    The verdict, rank and margin come from the grasp's normalised wrenches, so they do
    not depend on the file's units, torque reference or ``torque_length``; ε and the
    volume are in the file's convention (:mod:`.quality`). Every part is bounded in
    the contact count (at most 200 contacts, about 3 s in all at that size).
    """
    fc, eps, volume = closure_and_hull(spec.contacts, spec.friction_edges, spec.center, spec.torque_length)
    qp = build_grasp_force_qp(
        spec.contacts,
        spec.external_wrench,
        friction_edges=spec.friction_edges,
        center=spec.center,
        objective=spec.objective,
        min_normal_force=spec.min_normal_force,
        max_normal_force=spec.max_normal_force,
        jacobian=spec.jacobian,
        tau_max=spec.tau_max,
    )
    return GraspAnalysis(fc.is_force_closure, eps, fc.rank, fc.margin, volume, solve_grasp_force_qp(qp))

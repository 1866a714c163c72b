"""The hold test as a per-grasp metric of design sweeps (``grasp_metrics: [hold_rate]``).

:mod:`fivehand.design.grasp_metrics` names :func:`hold_rate` as
``"fivehand.sim.design_metric:hold_rate"``; importing this module imports
MuJoCo, so a sweep that asks for ``hold_rate`` without ``fivehand[sim]``
installed stops before any work, saying ``pip install fivehand[sim]``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .engine import mujoco_module

if TYPE_CHECKING:
    from ..document.grasp import Grasp

mujoco_module("the hold_rate grasp metric")  # at import: the sweep's check before any work


def hold_rate(grasp: Grasp, job: object | None = None) -> float:
    """1.0 when :func:`fivehand.sim.hold_test` holds ``grasp``, else 0.0.

    Held along its gravity (along all six axes when ``job.worst_axis``); a run's mean is the
    share of its grasps that hold.
    """
    from .protocol import hold_test

    result = hold_test(grasp)
    held = result.held_all if getattr(job, "worst_axis", False) else bool(result.held_gravity)
    return 1.0 if held else 0.0

"""A grasp-analysis problem: contacts and the load they must carry.

:func:`fivehand.grasp.analysis.analyze_grasp` solves it; a grasp document
(:class:`fivehand.Grasp`) builds it (:func:`fivehand.document.analyze.analysis_spec`).
Vectors have 2 components when ``planar`` (wrenches 3: f_x, f_y, m_z) and 3
otherwise (wrenches 6). Units: metres, newtons, newton-metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import Contact


@dataclass(frozen=True)
class GraspSpec:
    """Contacts, torque reference, external wrench, force bounds and, optionally, the hand's Jacobian.

    Attributes:
        contacts: The contacts (normals into the object).
        planar: 2-D problem.
        friction_edges: Edges of each spatial friction pyramid (>= 3).
        center: Torque reference c [m].
        torque_length: rho [m], or None for ``max |p_i - c|``.
        external_wrench: Wrench on the object to balance [N, N m] about c, or None (zero).
        min_normal_force, max_normal_force: Bounds on each normal force [N] (max None: unbounded).
        objective: ``"l2"`` or ``"normal"`` (see :func:`~fivehand.grasp.build_grasp_force_qp`).
        jacobian: Hand contact Jacobian (3m, 25), or None (no joint-torque bound).
        tau_max: Joint torque bound [N m] with ``jacobian``, or None.
    """

    contacts: tuple[Contact, ...]
    planar: bool
    friction_edges: int
    center: np.ndarray
    torque_length: float | None
    external_wrench: np.ndarray | None
    min_normal_force: float
    max_normal_force: float | None
    objective: str = "l2"
    jacobian: np.ndarray | None = None
    tau_max: float | None = None

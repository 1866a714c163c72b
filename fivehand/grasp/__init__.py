"""Grasp analysis: contacts, wrenches, force closure, quality and grasp forces.

Independent of the hand model: a grasp is a list of :class:`Contact` in the
object frame. Conventions follow ``docs/conventions.md`` and are
stated in each module's docstring:

* inward unit normals; models ``fpc`` | ``pcwf`` | ``sfc``;
* spatial pyramid of k edges f_j = n + μ(cos(2πj/k) t1 + sin(2πj/k) t2), inscribed;
* wrench w = [f; (p − c) × f / ρ], default c = origin, ρ = max ‖p_i − c‖;
* not force closure → ε = 0; degenerate sets are not force closure (no exception).

:mod:`.vectorised` analyses N grasps given as arrays at once (:func:`batch_force_closure`);
the per-grasp functions and the QP builder share its vectorised construction. :mod:`.force`
builds and solves the grasp-force QP.
"""

from .contact import CONTACT_MODELS, Contact, make_contacts
from .force import (
    GraspForceQP,
    GraspForceResult,
    GraspForceSolver,
    build_grasp_force_qp,
    solve_batch,
    solve_grasp_force_qp,
)
from .force_closure import ForceClosureResult, force_closure, force_closure_test
from .friction import cone_edges, cone_faces, cone_margin, tangent_basis
from .grasp_matrix import grasp_matrix
from .quality import GraspQuality, epsilon_l1, epsilon_linf, grasp_quality, gws_volume
from .vectorised import BatchClosure, batch_force_closure, batch_wrenches
from .wrench import primitive_wrenches

__all__ = [
    "BatchClosure",
    "CONTACT_MODELS",
    "Contact",
    "ForceClosureResult",
    "GraspForceQP",
    "GraspForceResult",
    "GraspForceSolver",
    "GraspQuality",
    "batch_force_closure",
    "batch_wrenches",
    "build_grasp_force_qp",
    "cone_edges",
    "cone_faces",
    "cone_margin",
    "epsilon_l1",
    "epsilon_linf",
    "force_closure",
    "force_closure_test",
    "grasp_matrix",
    "grasp_quality",
    "gws_volume",
    "make_contacts",
    "primitive_wrenches",
    "solve_batch",
    "solve_grasp_force_qp",
    "tangent_basis",
]

"""The grasp-force QP: build it, solve it with ProxQP, read the answer.

- :mod:`.problem`: :class:`GraspForceQP` and :func:`build_grasp_force_qp` (contact forces
  inside the friction pyramids that balance an external wrench, optionally within joint torques);
- :mod:`.reduce`: the equalities eliminated through a cached null space (:class:`ReducedQP`);
- :mod:`.starts`: the least-distance and warm starting points;
- :mod:`.proxqp`: ProxQP's settings and set-up, and the budget of every solve;
- :mod:`.solve`: the one decision of how a problem is solved, and the three entry points
  :func:`solve_grasp_force_qp`, :class:`GraspForceSolver` and :func:`solve_batch`;
- :mod:`.result`: :class:`GraspForceResult` and its statuses.
"""

from .problem import GraspForceQP, build_grasp_force_qp
from .reduce import ReducedQP, reduce_equalities
from .result import GraspForceResult
from .solve import GraspForceSolver, solve_batch, solve_grasp_force_qp

__all__ = [
    "GraspForceQP",
    "GraspForceResult",
    "GraspForceSolver",
    "ReducedQP",
    "build_grasp_force_qp",
    "reduce_equalities",
    "solve_batch",
    "solve_grasp_force_qp",
]

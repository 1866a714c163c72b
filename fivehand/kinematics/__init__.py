"""Kinematics of the fivehand hand: FK, contact Jacobians, limits, IK, workspace.

Positions are in the wrist frame [m]; configurations are shape (25,) in
Pinocchio's q order [rad] (see :attr:`fivehand.Hand.q_index`).
"""

from .finger_chain import FingerChain, finger_chain, hand_chains
from .forward import TipKinematics, point_positions, tip_placements, tip_positions
from .ik import IK_STATUSES, IKResult, IKTarget, ik_target, solve_ik
from .ik_step import IKSolverError, IKStepQP, build_ik_step, solve_ik_step
from .jacobians import JACOBIAN_KINDS, hand_jacobian, point_jacobian
from .limits import (
    LimitViolation,
    check_joint_limits,
    clip_to_limits,
    limit_violations,
    mid_configuration,
    within_limits,
)
from .points import POINT_FRAMES, LinkPoint, link_names, link_point_from_wrist
from .sampling import WorkspaceSampling
from .workspace import (
    Envelope,
    TipDistance,
    Workspace,
    WorkspaceError,
    compute_workspace,
    fingertip_cloud,
)

__all__ = [
    "IK_STATUSES",
    "IKResult",
    "IKSolverError",
    "IKStepQP",
    "IKTarget",
    "build_ik_step",
    "ik_target",
    "solve_ik",
    "solve_ik_step",
    "TipDistance",
    "Envelope",
    "FingerChain",
    "JACOBIAN_KINDS",
    "LimitViolation",
    "LinkPoint",
    "POINT_FRAMES",
    "TipKinematics",
    "Workspace",
    "WorkspaceError",
    "WorkspaceSampling",
    "check_joint_limits",
    "clip_to_limits",
    "compute_workspace",
    "finger_chain",
    "fingertip_cloud",
    "hand_chains",
    "hand_jacobian",
    "limit_violations",
    "link_names",
    "link_point_from_wrist",
    "mid_configuration",
    "point_jacobian",
    "point_positions",
    "tip_placements",
    "tip_positions",
    "within_limits",
]

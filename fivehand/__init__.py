"""fivehand: design and analyse a parameterised anthropomorphic 5-finger, 25-DoF hand.

Quick start::

    import fivehand
    hand = fivehand.load_hand(hl=0.19, hb=0.09)      # Pinocchio models inside
    urdf = fivehand.urdf_string(hl=0.19, hb=0.09, side="left")

Sub-packages: :mod:`fivehand.kinematics` (FK, Jacobians, IK, workspace),
:mod:`fivehand.grasp` (contacts, force closure, quality, grasp-force QPs),
:mod:`fivehand.objects` (objects to grasp, coal geometry) and
:mod:`fivehand.viewer` (meshcat; imported on first use of ``fivehand.Scene``).
"""

from .dh import FingerDH, dh_matrix, finger_dh, hand_dh
from .errors import FivehandError, InvalidParameter, ModelError, RenderError, UnknownName
from .hand import Hand, hand_from_urdf, load_hand
from .names import FINGER_JOINTS, FINGERS, JOINTS, tip_frame
from .parameters import (
    HB_RANGE,
    HL_RANGE,
    RATIO_RANGE,
    HandParameters,
    segment_lengths,
)
from .render import render_urdf, urdf_string
from .errors import NotWithinJointLimits, ObjectError
from .grasp import (
    Contact,
    GraspForceResult,
    build_grasp_force_qp,
    force_closure,
    grasp_matrix,
    grasp_quality,
    solve_grasp_force_qp,
)
from .kinematics import (
    IKResult,
    LinkPoint,
    TipKinematics,
    compute_workspace,
    hand_jacobian,
    point_jacobian,
    solve_ik,
)
from .objects import make_object


def __getattr__(name):  # lazy: meshcat is only imported when a view is wanted
    if name == "Scene":
        from .viewer import Scene

        return Scene
    raise AttributeError(f"module 'fivehand' has no attribute {name!r}")

__version__ = "0.1.0"

__all__ = [
    "Contact",
    "GraspForceResult",
    "IKResult",
    "LinkPoint",
    "NotWithinJointLimits",
    "ObjectError",
    "Scene",
    "TipKinematics",
    "build_grasp_force_qp",
    "compute_workspace",
    "force_closure",
    "grasp_matrix",
    "grasp_quality",
    "hand_jacobian",
    "make_object",
    "point_jacobian",
    "solve_grasp_force_qp",
    "solve_ik",
    "FINGERS",
    "FINGER_JOINTS",
    "FingerDH",
    "FivehandError",
    "HB_RANGE",
    "HL_RANGE",
    "Hand",
    "HandParameters",
    "InvalidParameter",
    "JOINTS",
    "ModelError",
    "RATIO_RANGE",
    "RenderError",
    "UnknownName",
    "dh_matrix",
    "finger_dh",
    "hand_dh",
    "hand_from_urdf",
    "load_hand",
    "render_urdf",
    "segment_lengths",
    "tip_frame",
    "urdf_string",
]

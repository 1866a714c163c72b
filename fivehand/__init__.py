"""fivehand: design and analyse a parameterised anthropomorphic 5-finger, 25-DoF hand.

Quick start::

    import fivehand
    hand = fivehand.load_hand(hl=0.19, hb=0.09)      # Pinocchio models inside
    urdf = fivehand.urdf_string(hl=0.19, hb=0.09, side="left")

Sub-packages: :mod:`fivehand.kinematics` (FK, Jacobians, IK, workspace),
:mod:`fivehand.grasp` (contacts, force closure, quality, grasp-force QPs),
:mod:`fivehand.compliance` (grasp stiffness, quasi-static response, manipulability),
:mod:`fivehand.objects` (objects to grasp, coal geometry),
:mod:`fivehand.document` (file formats: the grasp document :class:`Grasp`),
:mod:`fivehand.synthesis` and :mod:`fivehand.synthesis.batch` (grasp synthesis),
:mod:`fivehand.design` (design studies over hand sizes),
:mod:`fivehand.viewer` (meshcat), :mod:`fivehand.export` (MJCF, SRDF,
meshes) and :mod:`fivehand.sim` (the MuJoCo hold test). Their main names are re-exported here and
imported on first use.
"""

from . import hand
from ._util.atomic import OutputError
from ._util.errors import (
    FivehandError,
    InvalidParameter,
    MissingDependency,
    ModelError,
    NotWithinJointLimits,
    ObjectError,
    RenderError,
    UnknownName,
)
from ._util.lazy import attach

# the hand package's names, re-exported (listed in __all__ through hand.__all__)
from .hand import FINGER_JOINTS as FINGER_JOINTS
from .hand import FINGERS as FINGERS
from .hand import HB_RANGE as HB_RANGE
from .hand import HL_RANGE as HL_RANGE
from .hand import JOINTS as JOINTS
from .hand import RATIO_RANGE as RATIO_RANGE
from .hand import FingerDH as FingerDH
from .hand import Hand as Hand
from .hand import HandParameters as HandParameters
from .hand import dh_matrix as dh_matrix
from .hand import finger_dh as finger_dh
from .hand import hand_dh as hand_dh
from .hand import hand_from_urdf as hand_from_urdf
from .hand import load_hand as load_hand
from .hand import render_urdf as render_urdf
from .hand import segment_lengths as segment_lengths
from .hand import tip_frame as tip_frame
from .hand import urdf_string as urdf_string

#: Names re-exported from sub-packages, imported on first use so that
#: ``import fivehand`` (and every CLI call) stays light: scipy, proxsuite,
#: trimesh and meshcat load only when a feature needs them.
_LAZY: dict[str, str] = {
    **dict.fromkeys(
        (
            "Contact",
            "GraspForceResult",
            "build_grasp_force_qp",
            "force_closure",
            "grasp_matrix",
            "grasp_quality",
            "solve_grasp_force_qp",
        ),
        "grasp",
    ),
    **dict.fromkeys(
        ("IKResult", "LinkPoint", "TipKinematics", "compute_workspace", "hand_jacobian", "point_jacobian", "solve_ik"),
        "kinematics",
    ),
    **dict.fromkeys(("Grasp", "GraspContact"), "document"),
    "analyze_compliance": "compliance",
    "make_object": "objects",
    **dict.fromkeys(("build_mjcf", "mjcf_string", "srdf_string"), "export"),
    "synthesize": "synthesis",
    "SynthesisJob": "synthesis",
    **dict.fromkeys(("load_sweep", "run_design"), "design"),
    "Scene": "viewer",
    "hold_test": "sim",
}


__getattr__, __dir__ = attach(__name__, _LAZY)


__version__ = "0.1.0"

__all__ = [
    *hand.__all__,
    "Contact",
    "Grasp",
    "GraspContact",
    "GraspForceResult",
    "IKResult",
    "LinkPoint",
    "NotWithinJointLimits",
    "ObjectError",
    "OutputError",
    "Scene",
    "TipKinematics",
    "analyze_compliance",
    "build_grasp_force_qp",
    "build_mjcf",
    "compute_workspace",
    "force_closure",
    "grasp_matrix",
    "grasp_quality",
    "hand_jacobian",
    "hold_test",
    "make_object",
    "mjcf_string",
    "point_jacobian",
    "solve_grasp_force_qp",
    "solve_ik",
    "srdf_string",
    "synthesize",
    "SynthesisJob",
    "load_sweep",
    "run_design",
    "FivehandError",
    "InvalidParameter",
    "MissingDependency",
    "ModelError",
    "RenderError",
    "UnknownName",
]

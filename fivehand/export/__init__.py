"""The hand for other tools: MJCF (MuJoCo), SRDF (MoveIt, Pinocchio), meshes (STL/GLB/OBJ).

* :mod:`.mjcf`: :func:`build_mjcf`, :func:`mjcf_string`, :func:`scene_string`;
* :mod:`.srdf`: :func:`srdf_string`, the disabled self-collision pairs;
* :mod:`.mesh`: :func:`hand_mesh`, :func:`export_mesh` (trimesh).

Every exporter reads the same hand: the URDF rendered for a
:class:`~fivehand.HandParameters` and the pair rules of
:mod:`fivehand.hand.self_collision`. Names are imported on first use (trimesh,
MuJoCo are never needed to write XML).
"""

from __future__ import annotations

from .._util.lazy import attach

_LAZY = {
    **dict.fromkeys(
        (
            "MjcfOptions",
            "build_mjcf",
            "mjcf_string",
            "scene_string",
            "qpos_joint_names",
            "joint_qpos_index",
            "actuator_index",
            "COUPLINGS",
        ),
        "mjcf",
    ),
    **dict.fromkeys(("srdf_string", "build_srdf"), "srdf"),
    **dict.fromkeys(("hand_mesh", "export_mesh", "MESH_FORMATS"), "mesh"),
}

__all__ = sorted(_LAZY)


__getattr__, __dir__ = attach(__name__, _LAZY)

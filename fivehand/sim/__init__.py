"""MuJoCo hold test of grasp documents (the optional extra ``pip install fivehand[sim]``).

``hold_test(grasp) -> HoldResult``: the grasp's hand fixed in the world, its
servos squeezing, the object free and pulled with its weight along +-x, +-y,
+-z for 2 s each; a direction holds when the object moves < 2 cm and turns
< 15 deg. Modules: :mod:`.physics` (the MuJoCo settings), :mod:`.object_body`
(the object as a free body), :mod:`.pieces` (a non-convex mesh as convex
pieces of its surface), :mod:`.scene` (the compiled model, driven by the
document's execution plan, :mod:`fivehand.execution`), :mod:`.protocol` (the hold test),
:mod:`.result` (the typed outcome), :mod:`.replay` (an HTML replay),
:mod:`.design_metric` (``hold_rate`` for design sweeps).

Importing this package does not import MuJoCo; the first simulation does, and
says ``pip install fivehand[sim]`` when it is missing.
"""

from __future__ import annotations

from .._util.lazy import attach

_LAZY: dict[str, str] = {
    **dict.fromkeys(
        (
            "HoldProtocol",
            "hold_test",
            "hold_test_gravity_first",
            "hold_along_gravity",
            "pose_change",
            "STANDARD_GRAVITY",
        ),
        "protocol",
    ),
    **dict.fromkeys(("AXES", "AXIS_LABELS", "DirectionHold", "HoldResult", "Thresholds", "Trajectory"), "result"),
    **dict.fromkeys(("HoldScene", "build_scene"), "scene"),
    **dict.fromkeys(("PhysicsSettings",), "physics"),
    **dict.fromkeys(("MassProperties", "object_inertia", "object_geoms"), "object_body"),
    **dict.fromkeys(("ConvexPiece", "surface_pieces", "SHELL_DEPTH"), "pieces"),
    **dict.fromkeys(("replay_scene",), "replay"),
    "mujoco_module": "engine",
}


__getattr__, __dir__ = attach(__name__, _LAZY)


__all__ = sorted(_LAZY)

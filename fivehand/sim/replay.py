"""An HTML replay of a hold test: the hand and the object moving, in the project's meshcat viewer.

:func:`replay_scene` draws the grasp's hand and object (:class:`fivehand.viewer.Scene`)
and adds a meshcat animation of a recorded :class:`~.result.Trajectory`: the
six runs one after the other (close, release, pull, until the run ends), at
the recording's frame rate, so the page plays in simulated time. Without a
trajectory it shows the document's state. ``Scene.save_html`` writes one
self-contained page (no network needed); meshcat's own animation controls
replay it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

import numpy as np

from .result import HoldResult

if TYPE_CHECKING:
    from ..document.grasp import Grasp
    from ..hand import Hand
    from ..objects import RigidObject
    from ..viewer import Scene

#: Frames per second of simulated time kept for a replay.
REPLAY_FPS = 25.0


def replay_scene(grasp: Grasp, result: HoldResult | None = None) -> Scene:
    """The :class:`fivehand.viewer.Scene` of ``grasp`` (a :class:`fivehand.Grasp`), animated.

    Animated with ``result.trajectory`` when there is one (``hold_test(..., record_fps=REPLAY_FPS)``).
    """
    import meshcat.animation

    from ..viewer import Scene

    hand = cast("Hand", grasp.load_hand())  # a simulated grasp has a hand and an object
    scene = Scene()
    viz = scene.show_hand(hand, grasp.q)
    # the object hangs under a node whose transform carries its motion from the document's pose
    scene.show_object(cast("RigidObject", grasp.rigid_object), grasp.pose, name="moving/object")
    trajectory = None if result is None else result.trajectory
    if trajectory is None or len(trajectory) == 0:
        return scene
    fps = _frame_rate(trajectory.times)
    anim = meshcat.animation.Animation(default_framerate=fps)
    inverse0 = np.linalg.inv(grasp.pose)
    viewer = viz.viewer
    try:
        for i, (q, T) in enumerate(zip(trajectory.hand_q, trajectory.object_pose, strict=False)):
            with anim.at_frame(scene.vis, i) as frame:
                viz.viewer = frame  # Pinocchio's display() sets the transforms of frame's nodes
                viz.display(q)
                frame["fivehand/moving"].set_transform(T @ inverse0)
    finally:
        viz.viewer = viewer
    scene.vis.set_animation(anim, play=True, repetitions=1)
    return scene


def _frame_rate(times: np.ndarray) -> float:
    """Frames per second of the recording (its median frame interval), REPLAY_FPS if unknown."""
    steps = np.diff(times)
    steps = steps[steps > 0]
    return float(1.0 / np.median(steps)) if len(steps) else REPLAY_FPS

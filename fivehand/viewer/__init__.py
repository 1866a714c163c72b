"""3-D views of the hand with meshcat: scripts, notebooks, HTML files, a server.

>>> from fivehand import load_hand
>>> from fivehand.viewer import Scene
>>> from fivehand.hand.poses import pose_q
>>> hand = load_hand()
>>> scene = Scene()
>>> _ = scene.show_hand(hand, pose_q(hand, "fist"))
>>> scene.save_html("fist.html")  # doctest: +SKIP
"""

from .camera import VIEWS as CAMERA_VIEWS
from .camera import CameraPose
from .ellipsoids import EllipsoidMarker, compliance_ellipsoid, show_compliance
from .scene import FINGER_COLORS, Scene
from .window import OfflineWindow, ServerError, offline_visualizer, serve, start_bridge

__all__ = [
    "CAMERA_VIEWS",
    "CameraPose",
    "EllipsoidMarker",
    "FINGER_COLORS",
    "OfflineWindow",
    "Scene",
    "ServerError",
    "compliance_ellipsoid",
    "offline_visualizer",
    "serve",
    "show_compliance",
    "start_bridge",
]

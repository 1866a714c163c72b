"""A meshcat scene of the hand, an object, contacts, forces, cones and clouds.

:class:`Scene` draws into a ``meshcat.Visualizer``: by default an offline one
(:func:`~fivehand.viewer.window.offline_visualizer`) that needs no server, so
the same code exports a self-contained HTML page, shows inline in Jupyter, or
is served by :func:`~fivehand.viewer.window.serve`. Pass a live
``meshcat.Visualizer()`` instead to draw into a running ``meshcat-server``.

All coordinates are in the hand's wrist frame [m]. Everything lives under the
node ``/meshcat/fivehand``. The camera frames the bounding box of everything
drawn, from a named view (``Scene(camera="iso")``, :meth:`Scene.set_camera`;
the views are in :mod:`.camera` and docs/conventions.md): each ``show_*``
re-aims it by turning and shifting that node so that meshcat's camera, which
orbits the origin, looks at the box's centre from far enough to see it whole.
:meth:`Scene.look_at` aims it by hand instead.
"""

from __future__ import annotations

import html
import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, cast

import meshcat
import meshcat.geometry as mg
import meshcat.transformations as tf
import numpy as np
import numpy.typing as npt
from pinocchio.visualize import MeshcatVisualizer

from .._util.errors import InvalidParameter, UnknownName
from .._util.validation import choice, positive_number
from ..hand.names import FINGERS
from . import camera as cam
from . import markers
from .window import offline_visualizer

if TYPE_CHECKING:
    import pinocchio as pin

    from ..document.grasp import Grasp
    from ..hand import Hand
    from ..objects import RigidObject
    from ..objects.mesh import MeshObject
    from ..objects.prism import TriangularPrism
    from ..objects.pyramid import Pyramid

#: Colours (0xRRGGBB) of the workspace clouds, per finger.
FINGER_COLORS: Mapping[str, int] = {
    "thumb": 0xD62728,
    "index": 0x1F77B4,
    "middle": 0x2CA02C,
    "ring": 0xFF7F0E,
    "little": 0x9467BD,
}
CONTACT_COLOR = 0xE41A1C
FORCE_COLOR = 0x1B9E77
CONE_COLOR = 0x377EB8
OBJECT_COLOR = 0x8DA0CB
COLLISION_COLOR = (0.55, 0.7, 0.9, 1.0)

#: Camera offset from its target for :meth:`Scene.look_at`, wrist frame [m]: below, on the ulnar side.
DEFAULT_EYE = (0.02, -0.16, -0.15)
#: meshcat's camera node (its position is in three.js coordinates, y up).
CAMERA_NODE = "/Cameras/default/rotated/<object>"


def _rgb(color: int) -> np.ndarray:
    return np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255]) / 255.0


class Scene:
    """A meshcat scene; every ``show_*`` method (re)draws one named layer.

    Args:
        visualizer: Where to draw; default an offline (server-less) one.
        plain: White background, no grid or axes (what reports want).
        camera: The view the camera frames the scene from: ``front``, ``side``,
            ``top`` or ``iso`` (see :mod:`.camera`).

    Attributes:
        camera: The current :class:`~.camera.CameraPose` (None before anything is drawn).
    """

    def __init__(
        self, visualizer: meshcat.Visualizer | None = None, *, plain: bool = True, camera: str = cam.DEFAULT_VIEW
    ) -> None:
        self.vis = offline_visualizer() if visualizer is None else visualizer
        self.root = self.vis["fivehand"]
        self.hand_viz: MeshcatVisualizer | None = None
        self.plain = plain
        self.view = choice("camera", camera, cam.VIEWS)
        self.camera: cam.CameraPose | None = None
        self._auto = True
        self._left = False
        self._extents: dict[str, np.ndarray] = {}  # layer -> (2, 3) [lo, hi]
        if plain:
            self.vis["/Grid"].set_property("visible", False)
            self.vis["/Axes"].set_property("visible", False)
            self.vis["/Background"].set_property("top_color", [1.0, 1.0, 1.0])
            self.vis["/Background"].set_property("bottom_color", [1.0, 1.0, 1.0])

    # -- camera ---------------------------------------------------------------
    def set_camera(self, view: str | None = None) -> cam.CameraPose | None:
        """Frame everything drawn from ``view`` (default: the current view), now and after each ``show_*``.

        Undoes :meth:`look_at`. Returns the new pose (None while the scene is empty).
        """
        if view is not None:
            self.view = choice("camera", view, cam.VIEWS)
        self._auto = True
        self._frame()
        return self.camera

    def look_at(self, target: npt.ArrayLike, eye_offset: npt.ArrayLike = DEFAULT_EYE) -> None:
        """Orbit the camera round ``target`` (3,) from ``eye_offset`` (3,) [m], wrist frame, z up.

        Fixes the camera: later ``show_*`` calls no longer re-frame it (:meth:`set_camera` does).
        """
        target = markers.points_array("target", target, 1)[0]
        eye = markers.points_array("eye_offset", eye_offset, 1)[0]
        if np.linalg.norm(eye) < 1e-6:
            raise InvalidParameter("eye_offset", eye.tolist(), "a non-zero offset [m]")
        self._auto = False
        self._aim(cam.orbit(target, eye))

    def bounds(self) -> np.ndarray | None:
        """The axis-aligned box (2, 3) [lo, hi] [m], wrist frame, of everything drawn; None if nothing."""
        if not self._extents:
            return None
        boxes = np.array(list(self._extents.values()))
        return np.array([boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)])

    def _drawn(self, layer: str, points: npt.ArrayLike) -> None:
        """Record the extent of ``layer`` (points (N, 3) [m]; none: the layer is empty) and re-frame."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        if len(points):
            self._extents[layer] = np.array([points.min(axis=0), points.max(axis=0)])
        else:
            self._extents.pop(layer, None)
        if self._auto:
            self._frame()

    def _frame(self) -> None:
        box = self.bounds()
        if box is not None:
            self._aim(cam.frame_box(box[0], box[1], self.view, self._left))

    def _aim(self, pose: cam.CameraPose) -> None:
        self.camera = pose
        T = pose.scene_transform()
        self.root.set_transform(T)
        if not self.plain:  # the grid and axes show the wrist frame, turned with the drawing
            self.vis["/Grid"].set_transform(T)
            self.vis["/Axes"].set_transform(T)
        node = self.vis[CAMERA_NODE]
        # The camera sits on the scene's +x axis; three.js coordinates (y up) are (x, z, -y).
        node.set_property("position", [float(pose.distance), 0.0, 0.0])
        node.set_property("fov", cam.FIELD_OF_VIEW_DEG)

    # -- hand -----------------------------------------------------------------
    def show_hand(self, hand: Hand, q: np.ndarray | None = None, geometry: str = "visual") -> MeshcatVisualizer:
        """Draw ``hand`` at ``q`` (25,) [rad] (default neutral), and aim the camera at it.

        Args:
            hand: The :class:`fivehand.Hand` to draw.
            q: Its configuration (25,) [rad], Pinocchio's order; default neutral.
            geometry: ``"visual"`` or ``"collision"`` (drawn light blue).

        Returns:
            Pinocchio's ``MeshcatVisualizer``; ``.display(q)`` moves the hand.
        """
        geometry = choice("geometry", geometry, ("visual", "collision"))
        q = hand.q_neutral() if q is None else hand.check_configuration(q)
        geom = hand.visual_model if geometry == "visual" else hand.collision_model
        color = None if geometry == "visual" else list(COLLISION_COLOR)
        self.root["hand"].delete()
        viz = MeshcatVisualizer(hand.model, None, geom)
        viz.initViewer(viewer=self.vis)
        viz.loadViewerModel(rootNodeName="fivehand/hand", visual_color=color)
        viz.display(q)
        self.hand_viz = viz
        self._left = hand.params.side == "left"
        self._drawn("hand", _geometry_corners(hand, geom, q))
        return viz

    # -- object ---------------------------------------------------------------
    def show_object(
        self,
        obj: RigidObject | Mapping[str, Any],
        pose: npt.ArrayLike | None = None,
        opacity: float = 0.6,
        name: str = "object",
    ) -> None:
        """Draw an object at ``pose`` (4, 4), object frame -> wrist frame (default identity).

        Args:
            obj: A :class:`fivehand.objects.RigidObject`, or its spec dict (the one
                object schema, :mod:`fivehand.document.object`: the dicts job files use).
                Boxes, spheres and cylinders are drawn as primitives; pyramids,
                prisms and meshes as their exact triangles.
            pose: The (4, 4) transform, object frame -> wrist frame; default identity.
            opacity: Of the object, in [0, 1].
            name: The layer under the scene's root (redrawn on each call).
        """
        from ..document.object import build_object, object_spec
        from ..document.pose import pose_dict
        from ..objects import Box, Cylinder, RigidObject, Sphere

        if not isinstance(obj, RigidObject):
            obj = build_object(object_spec(obj))
        T = np.eye(4) if pose is None else np.asarray(pose, dtype=float)
        pose_dict(T)  # refuses a non-rigid pose, naming it
        material = mg.MeshPhongMaterial(color=OBJECT_COLOR, transparent=opacity < 1, opacity=opacity)
        intrinsic = np.eye(4)
        if isinstance(obj, Box):
            geom = mg.Box([float(s) for s in obj.size])
        elif isinstance(obj, Sphere):
            geom = mg.Sphere(obj.radius)
        elif isinstance(obj, Cylinder):
            geom = mg.Cylinder(obj.height, obj.radius)
            intrinsic = tf.rotation_matrix(np.pi / 2, [1, 0, 0])  # meshcat y axis -> object z
        else:  # pyramid, prism, mesh: their own triangles, in the object frame
            tri = cast("MeshObject | Pyramid | TriangularPrism", obj)  # the objects drawn as triangles
            geom = mg.TriangularMeshGeometry(np.asarray(tri.vertices, dtype=float), np.asarray(tri.faces))
        node = self.root[name]
        node.set_object(geom, material)
        node.set_transform(T @ intrinsic)
        self._drawn(name, _object_corners(obj, T))

    # -- contacts, forces, cones ------------------------------------------------
    def show_contacts(self, points: npt.ArrayLike, radius: float = 0.004, name: str = "contacts") -> None:
        """Draw a red sphere of ``radius`` [m] at each contact point, ``points`` (N, 3) [m]."""
        points = markers.points_array("contact points", points)
        radius = positive_number("radius", radius, "m")
        layer = self.root[name]
        layer.delete()
        material = mg.MeshPhongMaterial(color=CONTACT_COLOR)
        for i, p in enumerate(points):
            layer[str(i)].set_object(mg.Sphere(radius), material)
            layer[str(i)].set_transform(tf.translation_matrix(p))
        self._drawn(name, np.concatenate([points - radius, points + radius]))

    def show_forces(
        self,
        points: npt.ArrayLike,
        forces: npt.ArrayLike,
        scale: float = 0.01,
        radius: float = 0.0015,
        name: str = "forces",
    ) -> None:
        """Draw each force as an arrow ending at its contact point.

        Args:
            points: Contact points (N, 3) [m].
            forces: Forces the fingers apply (N, 3) [N]; zero forces draw nothing.
            scale: Arrow length per newton [m/N].
            radius: Shaft radius [m].
            name: The layer under the scene's root (redrawn on each call).
        """
        points = markers.points_array("contact points", points)
        forces = markers.points_array("forces", forces, len(points))
        scale = positive_number("scale", scale, "m/N")
        layer = self.root[name]
        layer.delete()
        material = mg.MeshPhongMaterial(color=FORCE_COLOR)
        drawn = np.abs(forces).sum(axis=1) * scale >= 1e-9
        for i, (p, f) in enumerate(zip(points, forces, strict=False)):
            if np.linalg.norm(f) * scale < 1e-9:
                continue
            for part, seg in zip(("shaft", "head"), markers.arrow(p, scale * f, radius), strict=False):
                self._segment(layer[f"{i}/{part}"], seg, material)
        self._drawn(name, np.concatenate([points[drawn], points[drawn] - scale * forces[drawn]]))

    def show_friction_cones(
        self,
        points: npt.ArrayLike,
        normals: npt.ArrayLike,
        mu: npt.ArrayLike,
        height: float = 0.02,
        name: str = "cones",
    ) -> None:
        """Draw a translucent friction cone at each contact (see :mod:`.markers`).

        Args:
            points: Contact points (N, 3) [m].
            normals: Contact normals into the object (N, 3).
            mu: Friction coefficient, one for all or one per contact (N,).
            height: Cone height [m].
            name: The layer under the scene's root (redrawn on each call).
        """
        points = markers.points_array("contact points", points)
        normals = markers.points_array("normals", normals, len(points))
        mus = np.broadcast_to(np.asarray(mu, dtype=float), (len(points),))
        layer = self.root[name]
        layer.delete()
        material = mg.MeshPhongMaterial(color=CONE_COLOR, transparent=True, opacity=0.35)
        for i, (p, n, m) in enumerate(zip(points, normals, mus, strict=False)):
            self._segment(layer[str(i)], markers.friction_cone(p, n, m, height), material)
        units = normals / np.linalg.norm(normals, axis=1, keepdims=True)
        rims = (points - height * units)[:, None, :] + (height * mus)[:, None, None] * np.vstack(
            [np.eye(3), -np.eye(3)]
        )
        self._drawn(name, np.concatenate([points, rims.reshape(-1, 3)]))

    @staticmethod
    def _segment(node: meshcat.Visualizer, seg: markers.Segment, material: mg.Material) -> None:
        node.set_object(mg.Cylinder(seg.length, radiusTop=seg.radius_top, radiusBottom=seg.radius_bottom), material)
        node.set_transform(seg.transform)

    def show_grasp(self, grasp: Grasp, force_scale: float = 0.01, *, forces: bool = True, cones: bool = True) -> None:
        """Draw a :class:`fivehand.Grasp` 's object at its pose, contacts, forces and friction cones.

        The hand is drawn by :meth:`show_hand` (``grasp.load_hand()`` at ``grasp.q``).

        Args:
            grasp: The grasp document to draw (spatial).
            force_scale: Arrow length per newton [m/N].
            forces: Draw the force arrows (when the grasp has forces).
            cones: Draw the friction cones; they can hide the object.
        """
        if grasp.planar:
            raise InvalidParameter("planar", True, "a spatial grasp (the viewer draws 3-D scenes)")
        if grasp.object is not None:
            self.show_object(cast("RigidObject", grasp.rigid_object), grasp.pose)  # grasp.object is given
        if not grasp.contacts:
            return
        points = np.array([c.position for c in grasp.contacts])
        self.show_contacts(points)
        if forces and any(c.force is not None for c in grasp.contacts):
            arrows = [np.zeros(3) if c.force is None else c.force for c in grasp.contacts]
            self.show_forces(points, arrows, force_scale)
        if cones:
            self.show_friction_cones(
                points,
                [c.normal for c in grasp.contacts],
                [grasp.mu if c.mu is None else c.mu for c in grasp.contacts],  # type: ignore[arg-type]  # a missing mu raises
            )

    # -- workspace ---------------------------------------------------------------
    def show_workspace(self, clouds: Mapping[str, np.ndarray], size: float = 0.003, name: str = "workspace") -> None:
        """Draw fingertip clouds ``{finger: (N, 3)}`` [m], one colour per finger.

        ``size`` is the point size [m]; colours are :data:`FINGER_COLORS`.
        """
        size = positive_number("size", size, "m")
        layer = self.root[name]
        layer.delete()
        drawn = []
        for finger, pts in clouds.items():
            if finger not in FINGERS:
                raise UnknownName("finger", finger, FINGERS)
            pts = markers.points_array(f"workspace[{finger}]", pts)
            color = np.tile(_rgb(FINGER_COLORS[finger])[:, None], (1, len(pts)))
            layer[finger].set_object(mg.PointCloud(pts.T.astype(np.float32), color.astype(np.float32), size=size))
            drawn.append(pts)
        self._drawn(name, np.concatenate(drawn) if drawn else [])

    # -- output ----------------------------------------------------------------
    def static_html(self) -> str:
        """The scene as one self-contained HTML page (meshcat's ``static_html``)."""
        return self.vis.static_html()

    def save_html(self, path: str | os.PathLike, force: bool = False) -> None:
        """Write :meth:`static_html` to ``path`` atomically (``force``: also replace a symbolic link)."""
        from .._util.atomic import write_text_atomic

        write_text_atomic(path, self.static_html(), force)

    def iframe(self, height: int = 480) -> str:
        """HTML of an ``<iframe srcdoc>`` holding the page, ``height`` [px]."""
        return (
            f'<iframe srcdoc="{html.escape(self.static_html(), quote=True)}" '
            f'style="width: 100%; height: {int(height)}px; border: none"></iframe>'
        )

    def display(self, height: int = 480) -> SceneView:
        """The scene inline in a notebook: the cell's value, or ``IPython.display.display(...)`` it.

        Jupyter shows the interactive page (``text/html``); the output carries
        ``{"fivehand_scene": {"height": height}}`` in its metadata, so that a
        notebook's stored copy can replace it by a picture (``notebooks/execute.py``).
        """
        return SceneView(self.iframe(height), int(height))

    def _repr_html_(self) -> str:
        return self.iframe()


def _geometry_corners(hand: Hand, geom: pin.GeometryModel, q: np.ndarray) -> np.ndarray:
    """Corners (8 G, 3) [m], wrist frame, of the local bounding boxes of ``geom``'s objects at ``q``."""
    import pinocchio as pin

    data, gdata = hand.model.createData(), geom.createData()
    pin.updateGeometryPlacements(hand.model, data, geom, gdata, q)
    out = []
    for k, g in enumerate(geom.geometryObjects):
        g.geometry.computeLocalAABB()
        box = g.geometry.aabb_local
        M = gdata.oMg[k]
        out.append(cam.box_corners(box.min_, box.max_) @ M.rotation.T + M.translation)
    return np.concatenate(out) if out else np.zeros((0, 3))


def _object_corners(obj: RigidObject, pose: np.ndarray) -> np.ndarray:
    """Points (N, 3) [m], wrist frame, whose box bounds ``obj`` (a RigidObject) drawn at ``pose``."""
    from ..objects import Box, Cylinder, Sphere

    if isinstance(obj, Box):
        half = np.asarray(obj.size, dtype=float) / 2
        local = cam.box_corners(-half, half)
    elif isinstance(obj, Sphere):
        local = cam.box_corners(-np.full(3, obj.radius), np.full(3, obj.radius))
    elif isinstance(obj, Cylinder):
        r, h = obj.radius, obj.height
        local = cam.box_corners([-r, -r, -h / 2], [r, r, h / 2])
    else:
        local = np.asarray(cast("MeshObject | Pyramid | TriangularPrism", obj).vertices, dtype=float)
    return local @ pose[:3, :3].T + pose[:3, 3]


class SceneView:
    """What :meth:`Scene.display` returns: an interactive view for IPython's display machinery.

    Attributes:
        html: ``<div><iframe srcdoc=...></div>``, the self-contained page inline.
        height: The view's height [px].
    """

    #: Output metadata key marking a fivehand scene.
    METADATA_KEY = "fivehand_scene"

    def __init__(self, html: str, height: int) -> None:
        self.html, self.height = html, height

    def _repr_mimebundle_(
        self, include: object = None, exclude: object = None
    ) -> tuple[dict[str, str], dict[str, dict[str, int]]]:
        data = {
            "text/html": f"<div>{self.html}</div>",  # bare iframes make IPython warn
            "text/plain": "<fivehand 3-D scene: interactive in Jupyter>",
        }
        return data, {self.METADATA_KEY: {"height": self.height}}

    def _repr_html_(self) -> str:
        return f"<div>{self.html}</div>"

"""The viewer's camera frames what is drawn, from the named views, and the grasp layers can be left out.

Read back from meshcat's own scene tree (the transform of ``/meshcat/fivehand`` and the
camera's position and field of view, as the browser receives them) and checked against
forward kinematics: every joint centre and fingertip of the hand projects inside a 4:3 frame,
spread over a good part of it, and each view puts the side it names toward the camera.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import pinocchio as pin
import pytest
import umsgpack
from meshcat.servers.tree import find_node

from fivehand._util.errors import InvalidParameter
from fivehand.hand.poses import pose_q
from fivehand.viewer import Scene
from fivehand.viewer.camera import VIEWS

BOX = {"type": "box", "size": [0.05, 0.04, 0.06], "mass": 0.1}
BOX_POSE = np.array([[1.0, 0, 0, 0.12], [0, 1, 0, 0], [0, 0, 1, -0.05], [0, 0, 0, 1]])


def tree_node(scene: Scene, *path: str):
    return find_node(scene.vis.window.tree, list(path))


def scene_transform(scene: Scene) -> np.ndarray:
    return np.array(umsgpack.unpackb(tree_node(scene, "meshcat", "fivehand").transform)["matrix"]).reshape(4, 4).T


def camera_properties(scene: Scene) -> dict:
    node = tree_node(scene, "Cameras", "default", "rotated", "<object>")
    return {d["property"]: d["value"] for d in map(umsgpack.unpackb, node.properties)}


def hand_points(hand, q) -> np.ndarray:
    """Every joint centre and fingertip [m], wrist frame, by forward kinematics."""
    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, q)
    joints = [data.oMi[j].translation for j in range(1, hand.model.njoints)]
    return np.array(joints + [data.oMf[i].translation for i in hand.tip_frame_ids.values()])


def project(scene: Scene, points: np.ndarray, aspect: float = 4 / 3) -> np.ndarray:
    """Normalised screen coordinates (N, 2), [-1, 1] across a frame, as three.js would draw them."""
    props = camera_properties(scene)
    a, b, c = props["position"]  # three.js coordinates (y up) of the camera: meshcat (a, -c, b)
    eye = np.array([a, -c, b])
    assert np.allclose(eye[1:], 0) and eye[0] > 0  # on the scene's +x axis, looking at the origin
    T = scene_transform(scene)
    s = points @ T[:3, :3].T + T[:3, 3]
    depth = eye[0] - s[:, 0]
    assert np.all(depth > 0.01)  # in front of the camera, beyond its near plane
    t = math.tan(math.radians(props["fov"]) / 2)
    return np.column_stack([s[:, 1] / (depth * t * aspect), s[:, 2] / (depth * t)])


@pytest.mark.parametrize("view", VIEWS)
@pytest.mark.parametrize("pose", ["open", "fist"])
def test_each_view_frames_the_whole_hand_and_fills_the_frame(right_hand, view, pose):
    q = pose_q(right_hand, pose)
    scene = Scene(camera=view)
    scene.show_hand(right_hand, q)
    uv = project(scene, hand_points(right_hand, q))
    assert np.abs(uv).max() <= 1.0, "part of the hand is out of the frame"
    spread = np.ptp(uv, axis=0).max() / 2  # the larger share of width or height
    assert spread > 0.4, f"the hand fills only {spread:.0%} of the frame"
    lo, hi = scene.bounds()
    T = scene_transform(scene)
    np.testing.assert_allclose(T[:3, :3] @ ((lo + hi) / 2) + T[:3, 3], 0, atol=1e-12)  # box centre at the origin


def test_the_default_view_spreads_the_open_hand_over_a_third_of_the_width(right_hand):
    scene = Scene()
    scene.show_hand(right_hand, pose_q(right_hand, "open"))
    assert scene.view == "iso"
    u = project(scene, hand_points(right_hand, pose_q(right_hand, "open")))[:, 0]
    assert np.ptp(u) / 2 > 0.4  # joint centres alone; the drawn capsules reach further
    assert abs(u.min() + u.max()) / 2 < 0.2  # centred, not in a corner


@pytest.mark.parametrize("hand_side", ["right", "left"])
def test_views_turn_the_named_side_toward_the_camera(right_hand, left_hand, hand_side):
    hand = right_hand if hand_side == "right" else left_hand
    q = pose_q(hand, "open")
    tips = hand.tip_positions(q)
    data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, data, q)
    toward = {}
    for view in VIEWS:
        scene = Scene(camera=view)
        scene.show_hand(hand, q)
        T = scene_transform(scene)
        toward[view] = lambda p, T=T: float(T[0, :3] @ p + T[0, 3])  # height toward the camera
        up = lambda p, T=T: float(T[2, :3] @ p + T[2, 3])  # noqa: E731
        if view in ("front", "top"):
            assert up(tips["middle"]) > up(np.zeros(3)) + 0.15  # fingers up the screen
        if view == "side":  # the back of the hand up: the palm's centre sits below its back
            assert up(np.array([0.1, 0.0, 0.01])) > up(np.array([0.1, 0.0, -0.01]))
    palm, back = np.array([0.1, 0.0, -0.02]), np.array([0.1, 0.0, 0.02])
    assert toward["front"](palm) > toward["front"](back)
    assert toward["top"](back) > toward["top"](palm)
    assert toward["side"](tips["thumb"]) > toward["side"](tips["little"]) + 0.05  # thumb side, either hand
    assert toward["iso"](palm) > toward["iso"](back) and toward["iso"](tips["little"]) > toward["iso"](tips["index"])


def test_the_camera_frames_hand_and_object_together(right_hand):
    scene = Scene()
    scene.show_hand(right_hand, pose_q(right_hand, "power"))
    only_hand = scene.camera.distance
    far = BOX_POSE.copy()
    far[:3, 3] = [0.35, 0.0, -0.1]
    scene.show_object(BOX, far)
    lo, hi = scene.bounds()
    corners = np.array(
        [[0.35 + sx * 0.025, sy * 0.02, -0.1 + sz * 0.03] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    )
    assert np.all(corners >= lo - 1e-12) and np.all(corners <= hi + 1e-12)
    assert scene.camera.distance > only_hand
    assert np.abs(project(scene, np.vstack([corners, hand_points(right_hand, pose_q(right_hand, "power"))]))).max() <= 1


def test_look_at_fixes_the_camera_until_set_camera(right_hand):
    scene = Scene()
    scene.show_hand(right_hand)
    scene.look_at([0.1, 0.0, 0.0], eye_offset=(0.0, -0.3, 0.0))
    fixed = scene_transform(scene)
    np.testing.assert_allclose(fixed[:3, :3] @ [0, -1, 0], [1, 0, 0], atol=1e-12)  # eye on -y
    assert camera_properties(scene)["position"] == pytest.approx([0.3, 0, 0])
    scene.show_object(BOX, BOX_POSE)
    np.testing.assert_array_equal(scene_transform(scene), fixed)
    pose = scene.set_camera("front")
    assert pose is scene.camera and not np.allclose(scene_transform(scene), fixed)
    with pytest.raises(InvalidParameter, match="camera"):
        scene.set_camera("diagonal")
    with pytest.raises(InvalidParameter, match="camera"):
        Scene(camera="below")
    with pytest.raises(InvalidParameter, match="eye_offset"):
        scene.look_at([0, 0, 0], eye_offset=(0, 0, 0))


def test_the_grid_and_axes_turn_with_the_hand_when_shown(right_hand):
    scene = Scene(plain=False, camera="front")
    scene.show_hand(right_hand)
    T = scene_transform(scene)
    for path in ("Grid", "Axes"):
        M = np.array(umsgpack.unpackb(tree_node(scene, path).transform)["matrix"]).reshape(4, 4).T
        np.testing.assert_allclose(M, T)


def test_the_camera_properties_are_replayed_once(right_hand):
    scene = Scene()
    for pose in ("open", "fist", "power"):
        scene.show_hand(right_hand, pose_q(right_hand, pose))
    names = [
        umsgpack.unpackb(p)["property"]
        for p in tree_node(scene, "Cameras", "default", "rotated", "<object>").properties
    ]
    assert sorted(names) == ["fov", "position"]


# -- leaving out forces and cones ----------------------------------------------------------
def _grasp_file(tmp_path):
    import json

    path = tmp_path / "g.json"
    path.write_text(
        json.dumps(
            {
                "format": "fivehand-grasp/1",
                "hand": {"hl": 0.19, "hb": 0.09},
                "q": {},
                "mu": 0.5,
                "object": BOX,
                "object_pose": {"position": [0.12, 0.0, -0.05], "quaternion_xyzw": [0, 0, 0, 1]},
                "contacts": [
                    {"position": [0.12, 0, -0.02], "normal": [0, 0, -1], "force": [0, 0, -2]},
                    {"position": [0.12, 0.02, -0.05], "normal": [0, -1, 0], "force": [0, -1, 0]},
                ],
            }
        )
    )
    return path


@pytest.mark.parametrize(
    "flags, forces, cones",
    [
        ([], True, True),
        (["--no-cones"], True, False),
        (["--no-forces"], False, True),
        (["--no-cones", "--no-forces"], False, False),
    ],
)
def test_view_flags_leave_out_cones_and_forces(tmp_path, flags, forces, cones):
    from fivehand.cli import view_cmd

    parser = argparse.ArgumentParser()
    view_cmd.register(parser.add_subparsers())
    args = parser.parse_args(["view", "--grasp", str(_grasp_file(tmp_path)), "--camera", "side", *flags])
    scene = view_cmd.build_scene(args)
    root = tree_node(scene, "meshcat", "fivehand")
    assert ("forces" in root and len(root["forces"]) == 2) == forces
    assert ("cones" in root and len(root["cones"]) == 2) == cones
    assert "object" in root and len(root["contacts"]) == 2 and scene.view == "side"
